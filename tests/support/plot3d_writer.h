#pragma once
// A test-side writer of PLOT3D grid and Q files in every variant of io/plot3d.h (byte order,
// precision, record markers, multi-block, IBLANK), shared by the reader tests
// (tests/io/plot3d_test.cpp) and the tests that need a PLOT3D file.
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/plot3d.h"

namespace bubbles::testing {

/// One block as written: dims, positions (i fastest), iblank (written only when the format has
/// it), the Q header (fsmach, alpha, re, time) and Q per point (density, momentum, energy).
struct Plot3dBlockData {
  std::array<int, 3> dims{};
  std::vector<geometry::Vec3> xyz;
  std::vector<int> iblank;
  std::array<double, 4> params{};
  std::vector<std::array<double, 5>> q;
};

/// Binary output in either byte order.
struct BinaryOut {
  bool big = true;
  std::string s;
  void bytes(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) {
      const int shift = 8 * (big ? n - 1 - k : k);
      s.push_back(static_cast<char>((v >> shift) & 0xff));
    }
  }
  void i32(std::int32_t v) { bytes(static_cast<std::uint32_t>(v), 4); }
  void real(double v, bool f64) {
    if (f64) {
      std::uint64_t u;
      std::memcpy(&u, &v, 8);
      bytes(u, 8);
    } else {
      const float f = static_cast<float>(v);
      std::uint32_t u;
      std::memcpy(&u, &f, 4);
      bytes(u, 4);
    }
  }
};

/// Records with or without Fortran markers.
struct RecordOut {
  BinaryOut out;
  bool markers = false;
  std::size_t mark = 0;
  void begin() {
    if (!markers) return;
    mark = out.s.size();
    out.i32(0);
  }
  void end() {
    if (!markers) return;
    const auto length = static_cast<std::int32_t>(out.s.size() - mark - 4);
    BinaryOut m{out.big, {}};
    m.i32(length);
    out.s.replace(mark, 4, m.s);
    out.i32(length);
  }
};

/// The header both files share: the block count (multi-block only), then every block's dims.
inline RecordOut plot3d_header(const std::vector<Plot3dBlockData>& blocks,
                               const io::Plot3dFormat& f) {
  RecordOut w{{f.big_endian, {}}, f.record_markers};
  if (f.multi_block) {
    w.begin();
    w.out.i32(static_cast<int>(blocks.size()));
    w.end();
  }
  w.begin();
  for (const auto& b : blocks)
    for (int d : b.dims) w.out.i32(d);
  w.end();
  return w;
}

/// The bytes of the grid file.
inline std::string plot3d_grid_bytes(const std::vector<Plot3dBlockData>& blocks,
                                     const io::Plot3dFormat& f) {
  RecordOut w = plot3d_header(blocks, f);
  for (const auto& b : blocks) {
    w.begin();
    for (int a = 0; a < 3; ++a)
      for (const auto& p : b.xyz) w.out.real(p[a], f.float64);
    if (f.iblank)
      for (int i : b.iblank) w.out.i32(i);
    w.end();
  }
  return w.out.s;
}

/// The bytes of the Q (solution) file.
inline std::string plot3d_q_bytes(const std::vector<Plot3dBlockData>& blocks,
                                  const io::Plot3dFormat& f) {
  RecordOut w = plot3d_header(blocks, f);
  for (const auto& b : blocks) {
    w.begin();
    for (double v : b.params) w.out.real(v, f.float64);
    w.end();
    w.begin();
    for (int a = 0; a < 5; ++a)
      for (const auto& q : b.q) w.out.real(q[static_cast<std::size_t>(a)], f.float64);
    w.end();
  }
  return w.out.s;
}

}  // namespace bubbles::testing
