#pragma once
// What the reader tests share (readers_test.cpp, vtk_legacy_test.cpp, plot3d_test.cpp): the
// bundled real data, the temp-file fixture and a byte-order-aware binary writer.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "io/structured_data.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml.h"
#include "io/vtk_xml_reader.h"
#include "tests/support/io_test_files.h"
#include "tests/support/plot3d_writer.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
// A named namespace, not an anonymous one: GoogleTest needs one ReadersTest class for the
// suite across the three test files.
namespace readers_test {

namespace fs = std::filesystem;
using Kind = StructuredBlock::Kind;

inline const std::string kData = std::string(BUBBLES_SOURCE_DIR) + "/data/real/";

// ---------------------------------------------------------------------------------------------
// Helpers

class ReadersTest : public bubbles::testing::TempDirTest {};

using bubbles::testing::io_error;
using bubbles::testing::slurp;

// Binary output in either byte order (the PLOT3D writer's, with float32 and float64 alone).
struct Binary : bubbles::testing::BinaryOut {
  void f32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    bytes(u, 4);
  }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    bytes(u, 8);
  }
};

}  // namespace readers_test
using namespace readers_test;
}  // namespace bubbles::io
