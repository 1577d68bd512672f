// Tests of io/vtk_xml: .vtp structure and values parsed back from the XML and the base64 inline
// blocks, the bubble and trace builders, .pvd series and atomic behaviour. VTK's own
// readers check the same files in tests/io/read_with_vtk.py (ctest io.vtk_readers).
#include "io/vtk_xml.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "flow/recording.h"
#include "flow/simulation.h"
#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "io/atomic_file.h"
#include "tests/support/base64.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

class VtkXmlTest : public bubbles::testing::TempDirTest {};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

using Attributes = std::map<std::string, std::string>;

Attributes attributes_of(const std::string& body) {
  Attributes a;
  static const std::regex attr(R"re((\w+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), attr); it != std::sregex_iterator();
       ++it) {
    a[(*it)[1]] = (*it)[2];
  }
  return a;
}

struct ParsedArray {
  std::string section;  // PointData, CellData, Points, Verts, Lines, Strips, Polys
  Attributes attrs;
  std::vector<double> reals;
  std::vector<std::int64_t> integers;
  std::size_t values() const { return reals.size() + integers.size(); }
};

struct ParsedVtp {
  Attributes root, piece, point_data;
  std::vector<ParsedArray> arrays;
  const ParsedArray& find(const std::string& section, const std::string& name) const {
    for (const auto& a : arrays) {
      if (a.section == section && a.attrs.count("Name") && a.attrs.at("Name") == name) return a;
    }
    throw std::runtime_error("no array " + section + "/" + name);
  }
};

template <typename T>
T read_raw(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}

// A reader for exactly what to_vtp writes: the elements by regular expression, each DataArray's
// inline base64 block (a UInt64 byte count, then exactly that many bytes of values).
ParsedVtp parse_vtp(const std::string& text) {
  ParsedVtp p;
  EXPECT_EQ(text.find("AppendedData"), std::string::npos);
  static const std::regex tag(R"re(<(\w+)([^>]*)>)re");
  std::string section;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), tag); it != std::sregex_iterator();
       ++it) {
    const std::string name = (*it)[1];
    const Attributes a = attributes_of((*it)[2]);
    if (name == "VTKFile") p.root = a;
    if (name == "Piece") p.piece = a;
    if (name == "PointData") p.point_data = a;
    if (name == "PointData" || name == "CellData" || name == "Points" || name == "Verts" ||
        name == "Lines" || name == "Strips" || name == "Polys") {
      section = name;
    }
    if (name == "DataArray") {
      ParsedArray arr;
      arr.section = section;
      arr.attrs = a;
      EXPECT_EQ(a.at("format"), "binary");
      const std::size_t start = static_cast<std::size_t>(it->position(0) + it->length(0));
      const std::size_t end = text.find("</DataArray>", start);
      bool well_formed = false;
      const std::string bytes_text =
          bubbles::testing::decode_base64(text.substr(start, end - start), &well_formed);
      EXPECT_TRUE(well_formed) << "array " << a.at("Name");
      const auto bytes = read_raw<std::uint64_t>(bytes_text, 0);
      const std::string& type = a.at("type");
      const std::size_t size = (type == "Float32" || type == "Int32") ? 4 : 8;
      EXPECT_EQ(bytes % size, 0u);
      EXPECT_EQ(bytes_text.size(), 8 + bytes) << "block size of " << type;
      for (std::size_t i = 0; i < bytes / size && 8 + (i + 1) * size <= bytes_text.size(); ++i) {
        const std::size_t q = 8 + i * size;
        if (type == "Float32") arr.reals.push_back(read_raw<float>(bytes_text, q));
        if (type == "Float64") arr.reals.push_back(read_raw<double>(bytes_text, q));
        if (type == "Int32") arr.integers.push_back(read_raw<std::int32_t>(bytes_text, q));
        if (type == "Int64") arr.integers.push_back(read_raw<std::int64_t>(bytes_text, q));
      }
      p.arrays.push_back(std::move(arr));
    }
  }
  EXPECT_EQ(text.compare(text.size() - 11, 11, "</VTKFile>\n"), 0);
  return p;
}

// 5 points, 1 polyline (3 points), 2 triangles, 1 strip (4 points) and arrays of every type.
PolyData mixed_poly_data() {
  PolyData d;
  d.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.1, 0.2, 0.3)};
  d.lines = {{0, 4, 2}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.strips = {{0, 1, 3, 2}};
  d.point_data.push_back(real_array("f32", {0.5, -1.25, 2, 3.75, 1e-3}, 1, VtkType::float32));
  d.point_data.push_back(vector_array("velocity", d.points, VtkType::float64));
  d.point_data.push_back(
      integer_array("i32", {-7, 0, 7, 2147483647, -2147483647 - 1}, 1, VtkType::int32));
  d.point_data.push_back(integer_array(
      "i64", {(std::int64_t{1} << 40) + 3, -1, 0, 1, std::numeric_limits<std::int64_t>::max()}));
  d.cell_data.push_back(integer_array("cell_kind", {1, 2, 2, 3}, 1, VtkType::int32));
  d.cell_data.push_back(real_array("cell_value", {0.1, 0.2, 0.3, std::nan("")}));
  d.active_scalars = "f32";
  d.active_normals = "velocity";
  return d;
}

TEST(VtkXml, HeaderCountsAndValuesRoundTripExactly) {
  const PolyData d = mixed_poly_data();
  const ParsedVtp p = parse_vtp(to_vtp(d));
  EXPECT_EQ(p.root.at("type"), "PolyData");
  EXPECT_EQ(p.root.at("version"), "1.0");
  EXPECT_EQ(p.root.at("header_type"), "UInt64");
  EXPECT_EQ(p.root.at("byte_order"), "LittleEndian");  // x86-64 / arm64 hosts
  EXPECT_EQ(p.piece.at("NumberOfPoints"), "5");
  EXPECT_EQ(p.piece.at("NumberOfVerts"), "0");
  EXPECT_EQ(p.piece.at("NumberOfLines"), "1");
  EXPECT_EQ(p.piece.at("NumberOfPolys"), "2");
  EXPECT_EQ(p.piece.at("NumberOfStrips"), "1");
  EXPECT_EQ(p.point_data.at("Scalars"), "f32");
  EXPECT_EQ(p.point_data.at("Normals"), "velocity");

  const ParsedArray& pts = p.find("Points", "Points");
  EXPECT_EQ(pts.attrs.at("type"), "Float64");
  EXPECT_EQ(pts.attrs.at("NumberOfComponents"), "3");
  ASSERT_EQ(pts.reals.size(), 15u);
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(pts.reals[3 * i + k], d.points[i][k]);
  }
  EXPECT_EQ(p.find("PointData", "f32").reals,
            (std::vector<double>{0.5, -1.25, 2, 3.75, static_cast<float>(1e-3)}));
  EXPECT_EQ(p.find("PointData", "velocity").reals, pts.reals);
  EXPECT_EQ(p.find("PointData", "i32").integers, d.point_data[2].integers);
  EXPECT_EQ(p.find("PointData", "i64").integers, d.point_data[3].integers);
  EXPECT_EQ(p.find("CellData", "cell_kind").integers, (std::vector<std::int64_t>{1, 2, 2, 3}));
  const auto& cv = p.find("CellData", "cell_value").reals;
  ASSERT_EQ(cv.size(), 4u);
  EXPECT_EQ(cv[2], 0.3);
  EXPECT_TRUE(std::isnan(cv[3]));

  using I = std::vector<std::int64_t>;
  EXPECT_EQ(p.find("Lines", "connectivity").integers, (I{0, 4, 2}));
  EXPECT_EQ(p.find("Lines", "offsets").integers, (I{3}));
  EXPECT_EQ(p.find("Polys", "connectivity").integers, (I{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(p.find("Polys", "offsets").integers, (I{3, 6}));
  EXPECT_EQ(p.find("Strips", "connectivity").integers, (I{0, 1, 3, 2}));
  EXPECT_EQ(p.find("Strips", "offsets").integers, (I{4}));
  EXPECT_TRUE(p.find("Verts", "connectivity").integers.empty());
  EXPECT_EQ(p.find("Polys", "offsets").attrs.at("type"), "Int64");
}

TEST(VtkXml, Float32PointsAreRoundedToFloat) {
  PolyData d;
  d.points = {Vec3(0.1, 0.2, 0.3), Vec3(1.0 / 3, 2, 3)};
  d.lines = {{0, 1}};
  VtpOptions o;
  o.points = VtkType::float32;
  const ParsedVtp p = parse_vtp(to_vtp(d, o));
  const ParsedArray& pts = p.find("Points", "Points");
  EXPECT_EQ(pts.attrs.at("type"), "Float32");
  ASSERT_EQ(pts.reals.size(), 6u);
  EXPECT_EQ(pts.reals[0], static_cast<float>(0.1));
  EXPECT_NE(pts.reals[0], 0.1);
  EXPECT_EQ(pts.reals[3], static_cast<float>(1.0 / 3));
}

TEST(VtkXml, EmptyPolyDataIsAValidFile) {
  const ParsedVtp p = parse_vtp(to_vtp(PolyData{}));
  EXPECT_EQ(p.piece.at("NumberOfPoints"), "0");
  EXPECT_EQ(p.arrays.size(), 9u);  // points + 4 x (connectivity, offsets)
}

TEST(VtkXml, ArrayNamesAreEscaped) {
  PolyData d;
  d.points = {Vec3(0, 0, 0)};
  d.point_data.push_back(real_array("a<b & \"c\"", {1}));
  const std::string text = to_vtp(d);
  EXPECT_NE(text.find("Name=\"a&lt;b &amp; &quot;c&quot;\""), std::string::npos);
}

TEST(VtkXml, BadPolyDataIsInvalidInputNamingTheProblem) {
  const auto expect_invalid = [](PolyData d, const std::string& needle, const VtpOptions& o = {}) {
    try {
      to_vtp(d, o);
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  PolyData d = mixed_poly_data();
  d.triangles[1][2] = 5;
  expect_invalid(d, "triangle 1 refers to point 5 of 5");
  d = mixed_poly_data();
  d.lines[0] = {1};
  expect_invalid(d, "line 0 has 1 points");
  d = mixed_poly_data();
  d.strips[0] = {0, 1};
  expect_invalid(d, "strip 0 has 2 points");
  d = mixed_poly_data();
  d.points[3].y() = std::numeric_limits<double>::infinity();
  expect_invalid(d, "point 3 is not finite");
  d = mixed_poly_data();
  d.point_data[0].reals.pop_back();
  expect_invalid(d, "point-data array 'f32' has 4 values; expected 5 points x 1 components");
  d = mixed_poly_data();
  d.cell_data[0].integers.push_back(1);
  expect_invalid(d, "cell-data array 'cell_kind' has 5 values; expected 4 cells");
  d = mixed_poly_data();
  d.point_data[1].name = "f32";
  expect_invalid(d, "two point-data arrays are named 'f32'");
  d = mixed_poly_data();
  d.point_data[2].integers[0] = std::int64_t{1} << 31;
  expect_invalid(d, "'i32' (Int32): value 0 = 2147483648 is out of range");
  d = mixed_poly_data();
  d.point_data[0].name.clear();
  expect_invalid(d, "empty name");
  d = mixed_poly_data();
  d.point_data[0].components = 0;
  expect_invalid(d, "has 0 components");
  d = mixed_poly_data();
  d.point_data[0].integers = {1, 2, 3, 4, 5};
  expect_invalid(d, "of type Float32 has values in `integers`");
  d = mixed_poly_data();
  d.active_normals = "f32";
  expect_invalid(d, "active normals 'f32' has 1 components");
  d = mixed_poly_data();
  d.active_scalars = "nope";
  expect_invalid(d, "active scalars 'nope' is no point array");
  VtpOptions o;
  o.points = VtkType::int32;
  expect_invalid(mixed_poly_data(), "points type Int32", o);
  EXPECT_THROW(real_array("x", {1}, 1, VtkType::int64), InvalidInput);
  EXPECT_THROW(integer_array("x", {1}, 1, VtkType::float32), InvalidInput);
}

TEST_F(VtkXmlTest, WriteIsAtomicAndLeavesNoTemporary) {
  const std::string path = file("a.vtp");
  write_vtp(path, mixed_poly_data());
  EXPECT_EQ(entries(), (std::set<std::string>{"a.vtp"}));
  EXPECT_EQ(slurp(path), to_vtp(mixed_poly_data()));
  // Invalid data: nothing is touched.
  PolyData bad = mixed_poly_data();
  bad.triangles[0][0] = -1;
  EXPECT_THROW(write_vtp(file("b.vtp"), bad), InvalidInput);
  EXPECT_THROW(write_vtp(path, bad), InvalidInput);
  EXPECT_EQ(entries(), (std::set<std::string>{"a.vtp"}));
  EXPECT_EQ(slurp(path), to_vtp(mixed_poly_data()));
  // Replacing the file.
  PolyData other;
  other.points = {Vec3(1, 2, 3)};
  write_vtp(path, other);
  EXPECT_EQ(slurp(path), to_vtp(other));
  EXPECT_EQ(entries(), (std::set<std::string>{"a.vtp"}));
  // A missing folder is an IoError naming the path, leaving nothing.
  const std::string missing = file("no/such/dir/c.vtp");
  try {
    write_vtp(missing, other);
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), (std::set<std::string>{"a.vtp"}));
}

// A unit-cube bubble of depth 1, unfaired: its points lie exactly on the cube's faces.
geometry::Surface cube_bubble(const Vec3& origin) {
  geometry::HexCell cell;
  const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int i = 0; i < 8; ++i) cell.corners[i] = origin + Vec3(uvw[i][0], uvw[i][1], uvw[i][2]);
  geometry::Surface s;
  s.depth = 1;
  s.positions = geometry::refined_control_positions(cell, 1);
  return s;
}

TEST(BubblePolyData, SpreadsPerBubbleValuesAndComputesNormals) {
  const auto& topo = geometry::surface_topology(1);
  const int nv = geometry::vertex_count(1), nt = geometry::triangle_count(1);
  const geometry::Surface a = cube_bubble(Vec3(0, 0, 0));
  const geometry::Surface b = cube_bubble(Vec3(5, 0, 0));
  BubblePolyDataBuilder builder;
  builder.add(topo, a.positions, {42, 1.0, 1.0, 0.5});  // a seed: parent -1, no erosions
  builder.add(topo, b.positions,
              {(std::int64_t{1} << 40) + 1, 2.0, 0.75, std::nan(""), 0.5, 42, 3});
  const PolyData& d = builder.poly_data();
  ASSERT_EQ(builder.bubbles(), 2u);
  ASSERT_EQ(d.points.size(), 2u * nv);
  ASSERT_EQ(d.triangles.size(), 2u * nt);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(d.triangles[t][k], topo.finest().triangles[t][k]);
      EXPECT_EQ(d.triangles[nt + t][k], topo.finest().triangles[t][k] + nv);
    }
  }
  const ParsedVtp p = parse_vtp(to_vtp(d));
  EXPECT_EQ(p.point_data.at("Normals"), "Normals");
  const auto& id = p.find("PointData", "bubble_id");
  EXPECT_EQ(id.attrs.at("type"), "Int64");
  const auto& parent = p.find("PointData", "parent_id");
  EXPECT_EQ(parent.attrs.at("type"), "Int64");
  const auto& erosions = p.find("PointData", "erosions");
  EXPECT_EQ(erosions.attrs.at("type"), "Int32");
  const auto& surface_volume = p.find("PointData", "surface_volume").reals;
  const auto& vol = p.find("PointData", "volume").reals;
  const auto& rel = p.find("PointData", "relative_volume").reals;
  const auto& speed = p.find("PointData", "speed").reals;
  const auto& normals = p.find("PointData", "Normals");
  EXPECT_EQ(normals.attrs.at("type"), "Float32");
  EXPECT_EQ(normals.attrs.at("NumberOfComponents"), "3");
  ASSERT_EQ(id.integers.size(), 2u * nv);
  for (int v = 0; v < 2 * nv; ++v) {
    const bool first = v < nv;
    EXPECT_EQ(id.integers[v], first ? 42 : (std::int64_t{1} << 40) + 1);
    EXPECT_EQ(parent.integers[v], first ? -1 : 42);
    EXPECT_EQ(erosions.integers[v], first ? 0 : 3);
    EXPECT_EQ(surface_volume[v], first ? 0.0 : 0.5);
    EXPECT_EQ(vol[v], first ? 1.0 : 2.0);
    EXPECT_EQ(rel[v], first ? 1.0 : 0.75);
    if (first) {
      EXPECT_EQ(speed[v], 0.5);
    } else {
      EXPECT_TRUE(std::isnan(speed[v]));
    }
  }
  // Vertices inside a hex face (not on the skeleton) lie on a flat face: their normal is the
  // face's outward axis exactly (to float rounding); every normal is a unit vector.
  const Vec3 kFaceNormal[6] = {Vec3(-1, 0, 0), Vec3(1, 0, 0),  Vec3(0, -1, 0),
                               Vec3(0, 1, 0),  Vec3(0, 0, -1), Vec3(0, 0, 1)};
  int checked = 0;
  for (int v = 0; v < 2 * nv; ++v) {
    const Vec3 n(normals.reals[3 * v], normals.reals[3 * v + 1], normals.reals[3 * v + 2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);
    const auto& info = topo.vertices[v % nv];
    if (!geometry::on_skeleton(info.cls)) {
      EXPECT_NEAR((n - kFaceNormal[info.hex_face]).norm(), 0.0, 1e-7) << v;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * (nv - 8 - 12 * 3));  // depth 1: 8 corners, 3 vertices per hex edge
}

TEST(BubblePolyData, ALiveAndARecordedBubbleGiveTheSameValues) {
  flow::Bubble live;
  live.id = 7;
  live.parent = 3;
  live.erosions = 2;
  live.volume = 0.25;
  live.initial_volume = 0.5;
  live.speed = 1.5;
  flow::RecordedBubble recorded;
  recorded.id = live.id;
  recorded.parent = live.parent;
  recorded.erosions = live.erosions;
  recorded.volume = live.volume;
  recorded.initial_volume = live.initial_volume;
  recorded.speed = live.speed;
  for (const BubbleValues& v : {bubble_values(live, 0.125), bubble_values(recorded, 0.125)}) {
    EXPECT_EQ(v.id, 7);
    EXPECT_EQ(v.parent, 3);
    EXPECT_EQ(v.erosions, 2);
    EXPECT_EQ(v.volume, 0.25);
    EXPECT_EQ(v.relative_volume, 0.5);
    EXPECT_EQ(v.speed, 1.5);
    EXPECT_EQ(v.surface_volume, 0.125);
  }
}

TEST(BubblePolyData, ClearReusesMemoryAndBadInputLeavesItUnchanged) {
  const auto& topo = geometry::surface_topology(1);
  const geometry::Surface a = cube_bubble(Vec3(0, 0, 0));
  BubblePolyDataBuilder builder;
  builder.reserve(3, a.positions.size(), geometry::triangle_count(1));
  for (int i = 0; i < 3; ++i) builder.add(topo, a.positions, {i, 1, 1, 1});
  const Vec3* points = builder.poly_data().points.data();
  // The 8 bubble arrays: bubble_id, parent_id, erosions, volume, relative_volume, speed,
  // surface_volume, Normals.
  ASSERT_EQ(builder.poly_data().point_data.size(), 8u);
  ASSERT_EQ(builder.poly_data().point_data[7].name, "Normals");
  ASSERT_EQ(builder.poly_data().point_data[1].name, "parent_id");
  const double* normals = builder.poly_data().point_data[7].reals.data();
  const std::int64_t* parents = builder.poly_data().point_data[1].integers.data();
  builder.clear();
  EXPECT_EQ(builder.bubbles(), 0u);
  EXPECT_TRUE(builder.poly_data().points.empty());
  EXPECT_EQ(builder.poly_data().point_data.size(), 8u);
  for (int i = 0; i < 3; ++i) builder.add(topo, a.positions, {i, 1, 1, 1});
  EXPECT_EQ(builder.poly_data().points.data(), points);  // no reallocation
  EXPECT_EQ(builder.poly_data().point_data[7].reals.data(), normals);
  EXPECT_EQ(builder.poly_data().point_data[1].integers.data(), parents);

  std::vector<Vec3> wrong(a.positions.begin(), a.positions.end() - 1);
  EXPECT_THROW(builder.add(topo, wrong, {9, 1, 1, 1}), InvalidInput);
  std::vector<Vec3> nan = a.positions;
  nan[7].x() = std::nan("");
  EXPECT_THROW(builder.add(topo, nan, {9, 1, 1, 1}), InvalidInput);
  EXPECT_EQ(builder.bubbles(), 3u);
  EXPECT_EQ(builder.poly_data().points.size(), 3 * a.positions.size());
  EXPECT_EQ(builder.poly_data().point_data[0].integers.size(), 3 * a.positions.size());
  EXPECT_NO_THROW(to_vtp(builder.poly_data()));
}

flow::BubbleHistory straight_history(int steps) {
  flow::BubbleHistory h;
  const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int s = 0; s < steps; ++s) {
    std::array<Vec3, 8> c;
    std::array<double, 8> sp;
    for (int i = 0; i < 8; ++i) {
      c[i] = Vec3(uvw[i][0] + 0.5 * s, uvw[i][1], uvw[i][2]);
      sp[i] = i + 0.5 * s;
    }
    h.corners_per_step.push_back(c);
    h.speed.push_back(sp);
    h.time.push_back(0.25 * s);
    h.relative_volume.push_back(1.0 + 0.1 * s);
  }
  return h;
}

TEST(TracesPolyData, StreamlinesBecomeLinesWithScalars) {
  const auto lines = flow::streamlines(straight_history(4));
  const PolyData d = traces_poly_data(lines);
  ASSERT_EQ(d.lines.size(), 8u);
  ASSERT_EQ(d.points.size(), 32u);
  EXPECT_EQ(d.lines[3], (std::vector<int>{12, 13, 14, 15}));
  const ParsedVtp p = parse_vtp(to_vtp(d));
  EXPECT_EQ(p.piece.at("NumberOfLines"), "8");
  const auto& time = p.find("PointData", "time").reals;
  const auto& speed = p.find("PointData", "speed").reals;
  const auto& corner = p.find("PointData", "corner").integers;
  for (int c = 0; c < 8; ++c) {
    for (int s = 0; s < 4; ++s) {
      EXPECT_EQ(time[4 * c + s], 0.25 * s);
      EXPECT_EQ(speed[4 * c + s], c + 0.5 * s);
      EXPECT_EQ(corner[4 * c + s], c);
    }
  }
  EXPECT_EQ(p.find("CellData", "corner").integers,
            (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  auto broken = lines;
  broken[2].time.pop_back();
  EXPECT_THROW(traces_poly_data(broken), InvalidInput);
}

TEST(TracesPolyData, RibbonBecomesTriangles) {
  const flow::TraceMesh ribbon = flow::stream_ribbon(straight_history(5), 0, 1);
  const PolyData d = traces_poly_data(ribbon);
  EXPECT_EQ(d.triangles.size(), 8u);
  EXPECT_EQ(d.points.size(), 10u);
  const ParsedVtp p = parse_vtp(to_vtp(d));
  EXPECT_EQ(p.piece.at("NumberOfPolys"), "8");
  EXPECT_EQ(p.find("PointData", "relative_volume").reals, ribbon.relative_volume);
}

TEST(TracesPolyData, ManyBubblesPiecesInOneWithTheirIdsAndKinds) {
  const flow::BubbleHistory h = straight_history(4);
  const PolyData lines = traces_poly_data(flow::streamlines(h));
  const PolyData ribbon = traces_poly_data(flow::stream_ribbon(h, 0, 1));
  TracesPolyDataBuilder b;
  b.add(5, TraceKind::streamline, lines);
  b.add(std::int64_t{1} << 40, TraceKind::ribbon, ribbon);
  const PolyData& d = b.poly_data();
  ASSERT_EQ(d.points.size(), lines.points.size() + ribbon.points.size());
  ASSERT_EQ(d.lines.size(), 8u);
  ASSERT_EQ(d.triangles.size(), ribbon.triangles.size());
  EXPECT_EQ(d.lines[3], lines.lines[3]);
  const int first = static_cast<int>(lines.points.size());
  for (std::size_t t = 0; t < d.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d.triangles[t][k], ribbon.triangles[t][k] + first);
  const ParsedVtp p = parse_vtp(to_vtp(d));
  const auto& id = p.find("PointData", "bubble_id");
  const auto& kind = p.find("PointData", "trace");
  const auto& corner = p.find("PointData", "corner");
  EXPECT_EQ(id.attrs.at("type"), "Int64");
  EXPECT_EQ(kind.attrs.at("type"), "Int32");
  EXPECT_EQ(corner.attrs.at("type"), "Int32");
  const auto& time = p.find("PointData", "time").reals;
  const auto& rel = p.find("PointData", "relative_volume").reals;
  for (std::size_t v = 0; v < d.points.size(); ++v) {
    const bool line = static_cast<int>(v) < first;
    EXPECT_EQ(id.integers[v], line ? 5 : std::int64_t{1} << 40);
    EXPECT_EQ(kind.integers[v], line ? 0 : 1);
    EXPECT_EQ(corner.integers[v], line ? lines.point_data[3].integers[v] : -1);
    const PolyData& from = line ? lines : ribbon;
    const std::size_t w = line ? v : v - first;
    EXPECT_EQ(time[v], from.point_data[0].reals[w]);
    EXPECT_EQ(rel[v], from.point_data[2].reals[w]);
  }
  EXPECT_TRUE(d.cell_data.empty());
  EXPECT_THROW(p.find("CellData", "corner"), std::runtime_error);
  EXPECT_EQ(d.active_scalars, "speed");

  // A piece without its scalars, or with a cell outside it, leaves the builder unchanged.
  PolyData bad = ribbon;
  bad.point_data.pop_back();
  EXPECT_THROW(b.add(6, TraceKind::tube, bad), InvalidInput);
  bad = ribbon;
  bad.triangles[0][1] = static_cast<int>(bad.points.size());
  EXPECT_THROW(b.add(6, TraceKind::tube, bad), InvalidInput);
  EXPECT_EQ(b.poly_data().points.size(), d.points.size());
  EXPECT_EQ(b.poly_data().point_data[0].integers.size(), d.points.size());
}

TEST_F(VtkXmlTest, PvdListsEntriesExactlyAndEscapesNames) {
  PolyData d;
  d.points = {Vec3(0, 0, 0)};
  write_vtp(file("s & 0.vtp"), d);
  write_vtp(file("s1.vtp"), d);
  PvdSeries series(file("run.pvd"));
  EXPECT_TRUE(read_pvd(file("run.pvd")).empty());
  series.add(0.1 + 0.2, "s & 0.vtp");
  series.add(1e-300, "s1.vtp", 2);
  const auto back = read_pvd(file("run.pvd"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].time, 0.1 + 0.2);  // 17 significant digits
  EXPECT_EQ(back[0].file, "s & 0.vtp");
  EXPECT_EQ(back[0].part, 0);
  EXPECT_EQ(back[1].time, 1e-300);
  EXPECT_EQ(back[1].part, 2);
  EXPECT_NE(slurp(file("run.pvd")).find("file=\"s &amp; 0.vtp\""), std::string::npos);
  EXPECT_EQ(entries(), (std::set<std::string>{"run.pvd", "s & 0.vtp", "s1.vtp"}));
}

TEST_F(VtkXmlTest, PvdSeriesRefusesMissingFilesAndStaysUnchanged) {
  PvdSeries series(file("run.pvd"));
  PolyData d;
  d.points = {Vec3(0, 0, 0)};
  write_vtp(file("a.vtp"), d);
  series.add(0, "a.vtp");
  const std::string before = slurp(file("run.pvd"));
  EXPECT_THROW(series.add(1, "b.vtp"), IoError);
  EXPECT_THROW(series.add(std::nan(""), "a.vtp"), InvalidInput);
  EXPECT_THROW(series.add(1, ""), InvalidInput);
  EXPECT_EQ(series.entries().size(), 1u);
  EXPECT_EQ(slurp(file("run.pvd")), before);
  // An absolute path is accepted as it is.
  series.add(2, file("a.vtp"));
  EXPECT_EQ(read_pvd(file("run.pvd")).back().file, file("a.vtp"));
}

// An interrupted run: steps are written .vtp first, then added; when step 2 cannot be
// written, the .pvd lists exactly the complete steps 0 and 1, and no temporary is left.
TEST_F(VtkXmlTest, InterruptedSeriesListsExactlyTheWrittenSteps) {
  const auto& topo = geometry::surface_topology(1);
  const geometry::Surface a = cube_bubble(Vec3(0, 0, 0));
  PvdSeries series(file("run.pvd"));
  BubblePolyDataBuilder builder;
  int written = 0;
  try {
    for (int step = 0; step < 4; ++step) {
      builder.clear();
      for (int b = 0; b <= step; ++b) builder.add(topo, a.positions, {b, 1, 1, 0});
      // Step 2 goes to a missing folder: the write throws as an interrupted write would.
      const std::string name =
          step == 2 ? "missing/step2.vtp" : "step" + std::to_string(step) + ".vtp";
      write_vtp(file(name), builder.poly_data());
      series.add(0.5 * step, name);
      ++written;
    }
  } catch (const IoError&) {
  }
  EXPECT_EQ(written, 2);
  const auto listed = read_pvd(file("run.pvd"));
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(entries(), (std::set<std::string>{"run.pvd", "step0.vtp", "step1.vtp"}));
  for (std::size_t s = 0; s < listed.size(); ++s) {
    EXPECT_EQ(listed[s].time, 0.5 * s);
    const ParsedVtp p = parse_vtp(slurp(file(listed[s].file)));
    EXPECT_EQ(std::stoul(p.piece.at("NumberOfPoints")), (s + 1) * a.positions.size());
  }
}

TEST_F(VtkXmlTest, ReadPvdErrorsNameTheFile) {
  EXPECT_THROW(read_pvd(file("none.pvd")), IoError);
  write_file_atomically(file("poly.pvd"), to_vtp(PolyData{}));
  try {
    read_pvd(file("poly.pvd"));
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("poly.pvd"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not 'Collection'"), std::string::npos) << e.what();
  }
  write_file_atomically(file("bad.pvd"),
                        "<VTKFile type=\"Collection\"><Collection>"
                        "<DataSet timestep=\"x1\" file=\"a.vtp\"/></Collection></VTKFile>");
  try {
    read_pvd(file("bad.pvd"));
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad timestep (expected a finite number"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bubbles::io
