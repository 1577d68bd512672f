// Exact in the file, not only in memory: default bubbles (adaptive where they refine) of 1,000
// random cells of every kind (and of cells far from the origin and tiny ones) are written in
// every format, read back the way a client reads them (OpenMesh for PLY/OFF, the base64 arrays for
// VTP), and verified exactly against their cells. float64 files must hold the exact doubles; a
// float32 file is written only when its rounded positions verify, with the margin of
// geometry::float32_margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>

#include "geometry/float_margin.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "io/mesh_io.h"
#include "io/vtk_xml.h"
#include "tests/support/base64.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace g = bubbles::geometry;

#if defined(__SANITIZE_ADDRESS__)
constexpr int kCells = 100;  // the sanitizer build runs 10x slower; the normal build does 1,000
#else
constexpr int kCells = 1000;
#endif

// A kind of the random cells (geometry::CellKind) or a placement of them far out or tiny.
struct ExactCase {
  std::string name;
  g::CellKind kind;
  double scale = 1, offset = 0;  // corners scaled about their centroid, then moved by offset
};

g::HexCell placed(const ExactCase& c, std::uint64_t seed) {
  g::HexCell cell = g::random_cell(c.kind, seed);
  if (c.scale == 1 && c.offset == 0) return cell;
  g::Vec3 centre = g::Vec3::Zero();
  for (const g::Vec3& p : cell.corners) centre += p / 8.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  g::Vec3 dir(n(rng), n(rng), n(rng));
  dir.normalize();
  for (g::Vec3& p : cell.corners) p = (p - centre) * c.scale + dir * c.offset;
  return cell;
}

// The Points of a .vtp written by to_vtp, decoded from their base64 array.
std::vector<g::Vec3> vtp_points(const std::string& xml) {
  const std::size_t at = xml.find("Name=\"Points\"");
  const std::size_t open_end = xml.find('>', at), close = xml.find("</DataArray>", at);
  const std::string bytes =
      bubbles::testing::decode_base64(xml.substr(open_end + 1, close - open_end - 1));
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  std::vector<g::Vec3> out(n / 24);
  for (std::size_t i = 0; i < out.size(); ++i)
    std::memcpy(out[i].data(), bytes.data() + 8 + 24 * i, 24);
  return out;
}

class Exactness : public bubbles::testing::TempDirTest,
                  public ::testing::WithParamInterface<ExactCase> {};

TEST_P(Exactness, EveryWrittenBubbleVerifiesAsReadBack) {
  const ExactCase c = GetParam();
  const g::SurfaceOptions options;  // the defaults: adaptive subdivision at depth 2
  int faired = 0, adaptive = 0, must_break = 0, written = 0, float32_written = 0,
      float32_refused = 0;
  for (int i = 0; i < kCells; ++i) {
    const std::uint64_t seed = 7000003u * static_cast<std::uint64_t>(c.kind) + 104729u * i + 11;
    const g::HexCell cell = placed(c, seed);
    if (!g::check_cell(cell).ok()) continue;  // far / tiny placement keeps validity; counted below
    const g::Surface s = g::make_surface(cell, options);
    if (s.status != g::SurfaceStatus::ok) {
      ++must_break;  // no kernel point: the status says so and the run breaks such cells
      continue;
    }
    ++faired;
    adaptive += g::is_adaptive(s);
    const auto& tris = g::surface_triangles(s);
    ASSERT_TRUE(g::verify_surface(s.positions, tris, cell).valid()) << c.name << " cell " << i;
    for (const char* name : {"b.ply", "a.ply", "o.off"}) {
      ExportOptions eo;
      eo.binary = std::string(name) != "a.ply";
      const std::string path = file(name);
      write_surface(path, s, eo);
      const MeshData back = read_mesh(path);
      ASSERT_EQ(back.positions.size(), s.positions.size()) << c.name << " " << name;
      ASSERT_EQ(back.triangles, tris) << c.name << " " << name;
      for (std::size_t v = 0; v < s.positions.size(); ++v) {
        ASSERT_EQ(back.positions[v], s.positions[v])
            << c.name << " " << name << " cell " << i << " vertex " << v;
      }
      ++written;
    }
    BubblePolyDataBuilder vtp;
    vtp.add(tris, s.positions, BubbleValues{});
    ASSERT_EQ(vtp_points(to_vtp(vtp.poly_data())), s.positions) << c.name << " vtp cell " << i;
    ++written;

    // float32: the margin widened to float32's spacing; written only when it verifies rounded.
    const double margin = g::float32_margin(cell, s.kernel_point);
    if (margin > 0.1) {
      ++float32_refused;
      continue;
    }
    g::SurfaceOptions o32 = options;
    o32.containment_margin = std::max(options.containment_margin, margin);
    const g::Surface s32 = g::make_surface(cell, o32);
    const std::vector<g::Vec3> rounded = as_written(s32.positions, PositionPrecision::float32);
    if (s32.status != g::SurfaceStatus::ok ||
        !g::verify_surface(rounded, g::surface_triangles(s32), cell).valid()) {
      ++float32_refused;
      continue;
    }
    ExportOptions eo;
    eo.precision = PositionPrecision::float32;
    write_surface(file("f.ply"), s32, eo);
    const MeshData back = read_mesh(file("f.ply"));
    ASSERT_EQ(back.positions, rounded) << c.name << " float32 cell " << i;
    ASSERT_TRUE(g::verify_surface(back.positions, back.triangles, cell).valid())
        << c.name << " cell " << i;
    ++float32_written;
  }
  std::cout << "exactness " << c.name << ": " << kCells << " cells, " << faired << " faired ("
            << adaptive << " adaptive), " << must_break << " must_break, " << written
            << " float64 files verified, " << float32_written << " float32 files verified, "
            << float32_refused << " refused in float32\n";
  EXPECT_GE(faired, kCells * 9 / 10) << c.name;
  RecordProperty("faired", faired);
  RecordProperty("adaptive", adaptive);
  RecordProperty("float32_written", float32_written);
  RecordProperty("float32_refused", float32_refused);
}

std::vector<ExactCase> cases() {
  std::vector<ExactCase> out;
  for (const g::CellKind k : g::kCellKinds) {
    std::string name(g::to_string(k));
    for (char& ch : name) ch = ch == '-' ? '_' : ch;
    out.push_back({name, k});
  }
  out.push_back({"far_1e6_concave", g::CellKind::concave, 1, 1e6});
  out.push_back({"far_1e6_thin", g::CellKind::thin, 1, 1e6});
  out.push_back({"tiny_1e6_at_1_convex", g::CellKind::convex, 1e-6, 1});
  out.push_back({"tiny_1e6_at_1_needle", g::CellKind::needle, 1e-6, 1});
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllKinds, Exactness, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<ExactCase>& i) { return i.param.name; });

}  // namespace
}  // namespace bubbles::io
