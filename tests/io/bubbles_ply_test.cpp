// Tests of io::write_bubbles: many bubbles in one PLY with per-vertex bubble id and scalar
// properties, read back with a PLY parser of our own (header, binary little-endian and ASCII
// bodies) and with OpenMesh's reader; VTK's vtkPLYReader reads the same kind of file in
// tests/io/read_with_vtk.py.
//
// clang-format off
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
// clang-format on

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "io/mesh_io.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

class BubblesPlyTest : public bubbles::testing::TempDirTest {};

struct PlyProperty {
  std::string type, name;
};
struct PlyFile {
  std::string format;
  std::vector<PlyProperty> vertex_props;
  std::size_t n_vertices = 0, n_faces = 0;
  std::string face_property;                  // the face list line
  std::vector<std::vector<double>> vertices;  // values per vertex, in property order
  std::vector<std::vector<int>> faces;
  bool has_texcoords = false;              // a `list uchar float texcoord` face property
  std::vector<std::vector<float>> face_uv;  // per face, when has_texcoords
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < vertex_props.size(); ++i) {
      if (vertex_props[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
};

template <typename T>
T get(std::istream& in) {
  T v;
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  return v;
}

double read_value(std::istream& in, const std::string& type, bool binary) {
  if (!binary) {  // strtod, unlike operator>>, reads the "nan" OpenMesh writes for NaN
    std::string token;
    in >> token;
    return std::strtod(token.c_str(), nullptr);
  }
  if (type == "float" || type == "float32") return get<float>(in);
  if (type == "double" || type == "float64") return get<double>(in);
  if (type == "int" || type == "int32") return get<std::int32_t>(in);
  if (type == "uchar" || type == "uint8") return get<std::uint8_t>(in);
  ADD_FAILURE() << "unexpected PLY type " << type;
  return 0;
}

// A reader for the standard PLY subset write_bubbles produces (vertex then face element).
PlyFile parse_ply(const std::string& path) {
  PlyFile ply;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  std::string element;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") ls >> ply.format;
    if (word == "element") {
      std::size_t n;
      ls >> element >> n;
      (element == "vertex" ? ply.n_vertices : ply.n_faces) = n;
    }
    if (word == "property" && element == "vertex") {
      PlyProperty p;
      ls >> p.type >> p.name;
      ply.vertex_props.push_back(p);
    }
    if (word == "property" && element == "face") {
      if (line.find("texcoord") != std::string::npos) {
        ply.has_texcoords = line == "property list uchar float texcoord";
      } else {
        ply.face_property = line;
      }
    }
  }
  const bool binary = ply.format == "binary_little_endian";
  for (std::size_t v = 0; v < ply.n_vertices; ++v) {
    std::vector<double> values;
    for (const auto& p : ply.vertex_props) values.push_back(read_value(in, p.type, binary));
    ply.vertices.push_back(values);
  }
  for (std::size_t f = 0; f < ply.n_faces; ++f) {
    const int n = static_cast<int>(read_value(in, "uchar", binary));
    std::vector<int> face;
    for (int k = 0; k < n; ++k) face.push_back(static_cast<int>(read_value(in, "int", binary)));
    ply.faces.push_back(face);
    if (ply.has_texcoords) {
      const int m = static_cast<int>(read_value(in, "uchar", binary));
      std::vector<float> uv;
      for (int k = 0; k < m; ++k) uv.push_back(static_cast<float>(read_value(in, "float", binary)));
      ply.face_uv.push_back(uv);
    }
  }
  EXPECT_TRUE(in.good()) << path << " is truncated";
  if (binary) {
    EXPECT_EQ(in.peek(), std::char_traits<char>::eof()) << path << " has extra bytes";
  }
  return ply;
}

std::vector<Vec3> cube_positions(const Vec3& origin, int depth) {
  geometry::HexCell cell;
  const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int i = 0; i < 8; ++i) cell.corners[i] = origin + Vec3(uvw[i][0], uvw[i][1], uvw[i][2]);
  return geometry::refined_control_positions(cell, depth);
}

// Three bubbles at x = 0, 5 and 10: two of depth 1 and one of depth 0 (the control mesh).
struct Fixture {
  std::vector<Vec3> a = cube_positions(Vec3(0, 0, 0), 1);
  std::vector<Vec3> b = cube_positions(Vec3(5, 0.25, 0), 1);
  std::vector<Vec3> c = cube_positions(Vec3(10, 0, -0.5), 0);
  BubbleMeshes meshes() const {
    BubbleMeshes m;
    m.positions = {&a, &b, &c};
    m.ids = {7, 1234567, -3};
    m.scalars = {{"volume", {1.0, 2.0, 3.5}}, {"speed", {0.5, std::nan(""), 0.1}}};
    m.colour_by = "volume";
    return m;
  }
  // Bubble of a position by its x (the cubes are 5 apart).
  static int bubble_of(double x) { return static_cast<int>(std::floor(x / 5 + 0.1)); }
};

ExportOptions colour_options() {
  ExportOptions o;
  o.scalar_min = 1.0;
  o.scalar_max = 3.5;
  o.colour_map = "viridis";
  return o;
}

TEST_F(BubblesPlyTest, WeldedFileKeepsTheOrderIdsScalarsAndColours) {
  const auto& topo = geometry::surface_topology(1);
  const Fixture fx;
  ExportOptions o = colour_options();
  o.tex_coords = false;
  write_bubbles(file("b.ply"), topo, fx.meshes(), o);
  EXPECT_EQ(entries(), (std::set<std::string>{"b.ply"}));
  const PlyFile ply = parse_ply(file("b.ply"));
  EXPECT_EQ(ply.format, "binary_little_endian");
  std::vector<std::string> names;
  for (const auto& p : ply.vertex_props) names.push_back(p.type + " " + p.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"double x", "double y", "double z", "float nx", "float ny",
                                      "float nz", "uchar red", "uchar green", "uchar blue",
                                      "int bubble_id", "float volume", "float speed"}));
  EXPECT_EQ(ply.face_property, "property list uchar int vertex_indices");
  const std::size_t na = fx.a.size(), nb = fx.b.size(), nc = fx.c.size();
  ASSERT_EQ(ply.n_vertices, na + nb + nc);
  ASSERT_EQ(ply.n_faces, 2u * geometry::triangle_count(1) + geometry::triangle_count(0));
  const std::vector<const std::vector<Vec3>*> pos = {&fx.a, &fx.b, &fx.c};
  const std::int64_t ids[3] = {7, 1234567, -3};
  const double volume[3] = {1.0, 2.0, 3.5}, speed[3] = {0.5, std::nan(""), 0.1};
  const int id = ply.column("bubble_id"), vol = ply.column("volume"), sp = ply.column("speed");
  std::size_t v = 0;
  for (int b = 0; b < 3; ++b) {
    const Vec3 rgb = flow::colour_map((volume[b] - 1.0) / 2.5, "viridis");
    for (const Vec3& p : *pos[b]) {
      const auto& row = ply.vertices[v++];
      for (int k = 0; k < 3; ++k) EXPECT_EQ(row[k], static_cast<float>(p[k]));
      EXPECT_EQ(row[id], ids[b]);
      EXPECT_EQ(row[vol], static_cast<float>(volume[b]));
      if (std::isnan(speed[b])) {
        EXPECT_TRUE(std::isnan(row[sp]));
      } else {
        EXPECT_EQ(row[sp], static_cast<float>(speed[b]));
      }
      for (int k = 0; k < 3; ++k) EXPECT_EQ(row[6 + k], std::lround(rgb[k] * 255.0));
    }
  }
  // Faces never mix bubbles, and bubble 1's faces are the topology's, offset by bubble 0.
  for (const auto& f : ply.faces) {
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(ply.vertices[f[0]][id], ply.vertices[f[1]][id]);
    EXPECT_EQ(ply.vertices[f[0]][id], ply.vertices[f[2]][id]);
  }
  const auto& tris = topo.finest().triangles;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(ply.faces[tris.size() + t][k], tris[t][k] + static_cast<int>(na));
    }
  }
}

TEST_F(BubblesPlyTest, TextureCoordinatesArePerFaceCornerAndEachBubbleStaysClosed) {
  const auto& topo = geometry::surface_topology(1);
  const Fixture fx;
  for (const bool binary : {true, false}) {
    ExportOptions o = colour_options();
    o.binary = binary;
    const std::string path = file(binary ? "b.ply" : "a.ply");
    write_bubbles(path, topo, fx.meshes(), o);
    const PlyFile ply = parse_ply(path);
    EXPECT_EQ(ply.format, binary ? "binary_little_endian" : "ascii");
    EXPECT_LT(ply.column("s"), 0);  // no per-vertex coordinates: no seam copies
    ASSERT_TRUE(ply.has_texcoords);
    ASSERT_EQ(ply.n_vertices, fx.a.size() + fx.b.size() + fx.c.size());
    ASSERT_EQ(ply.face_uv.size(), ply.n_faces);
    // Bubble by bubble, the faces' corner coordinates are the atlas of its topology level.
    std::size_t t = 0;
    for (const auto* level : {&topo.levels[1], &topo.levels[1], &topo.levels[0]}) {
      for (std::size_t k = 0; k < level->triangles.size(); ++k, ++t) {
        ASSERT_EQ(ply.face_uv[t].size(), 6u);
        for (int c = 0; c < 3; ++c) {
          EXPECT_EQ(ply.face_uv[t][2 * c], static_cast<float>(level->tex_coords[k][c].x()));
          EXPECT_EQ(ply.face_uv[t][2 * c + 1], static_cast<float>(level->tex_coords[k][c].y()));
        }
      }
    }
    const int id = ply.column("bubble_id"), vol = ply.column("volume");
    const std::int64_t ids[3] = {7, 1234567, -3};
    const double volume[3] = {1.0, 2.0, 3.5};
    std::set<int> seen;
    for (const auto& row : ply.vertices) {
      const int b = Fixture::bubble_of(row[0]);
      ASSERT_GE(b, 0);
      ASSERT_LT(b, 3);
      EXPECT_EQ(row[id], ids[b]);
      EXPECT_EQ(row[vol], static_cast<float>(volume[b]));
      seen.insert(b);
    }
    EXPECT_EQ(seen.size(), 3u);
    for (const auto& f : ply.faces) {
      EXPECT_EQ(ply.vertices[f[0]][id], ply.vertices[f[1]][id]);
      EXPECT_EQ(ply.vertices[f[0]][id], ply.vertices[f[2]][id]);
    }
    // read_mesh opens it (standard properties only).
    const MeshData data = read_mesh(path);
    EXPECT_EQ(data.positions.size(), ply.n_vertices);
    EXPECT_EQ(data.triangles.size(), ply.n_faces);
    EXPECT_EQ(data.colours.size(), ply.n_vertices);
    // ... and reads every position right, also after rows with NaN scalars.
    const int x = ply.column("x");
    ASSERT_GE(x, 0);
    for (std::size_t v = 0; v < ply.n_vertices; ++v) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(data.positions[v][k], ply.vertices[v][x + k]) << v;
      }
    }
  }
}

// Without texture coordinates (OpenMesh's PLY reader misreads face lists other than the indices,
// io/ply_read.cpp), OpenMesh, a client of its own, reads the custom properties by name.
TEST_F(BubblesPlyTest, OpenMeshReadsTheCustomPropertiesBackByName) {
  const auto& topo = geometry::surface_topology(1);
  const Fixture fx;
  ExportOptions o = colour_options();
  o.tex_coords = false;
  write_bubbles(file("b.ply"), topo, fx.meshes(), o);
  OpenMesh::TriMesh_ArrayKernelT<> mesh;
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Custom;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file("b.ply"), opt));
  OpenMesh::VPropHandleT<int> id;
  OpenMesh::VPropHandleT<float> volume;
  ASSERT_TRUE(mesh.get_property_handle(id, "bubble_id"));
  ASSERT_TRUE(mesh.get_property_handle(volume, "volume"));
  const std::int64_t ids[3] = {7, 1234567, -3};
  const double vols[3] = {1.0, 2.0, 3.5};
  for (auto v : mesh.vertices()) {
    const int b = Fixture::bubble_of(mesh.point(v)[0]);
    EXPECT_EQ(mesh.property(id, v), ids[b]);
    EXPECT_EQ(mesh.property(volume, v), static_cast<float>(vols[b]));
  }
}

TEST_F(BubblesPlyTest, OffGetsTheMeshWithoutBubbleProperties) {
  const auto& topo = geometry::surface_topology(1);
  const Fixture fx;
  ExportOptions o = colour_options();
  o.tex_coords = false;
  write_bubbles(file("b.off"), topo, fx.meshes(), o);
  const MeshData data = read_mesh(file("b.off"));
  EXPECT_EQ(data.positions.size(), fx.a.size() + fx.b.size() + fx.c.size());
  EXPECT_EQ(data.triangles.size(), 2u * geometry::triangle_count(1) + geometry::triangle_count(0));
}

TEST_F(BubblesPlyTest, BadArgumentsAreInvalidInputAndWriteNothing) {
  const auto& topo = geometry::surface_topology(1);
  const Fixture fx;
  const auto expect_invalid = [&](const BubbleMeshes& m, const std::string& needle,
                                  const ExportOptions& o = colour_options()) {
    try {
      write_bubbles(file("x.ply"), topo, m, o);
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  BubbleMeshes m = fx.meshes();
  m.ids.pop_back();
  expect_invalid(m, "2 ids for 3 bubbles");
  m = fx.meshes();
  m.ids[1] = std::int64_t{1} << 31;
  expect_invalid(m, "id 2147483648 of bubble 1 does not fit");
  m = fx.meshes();
  m.scalars[0].name = "has space";
  expect_invalid(m, "'has space' is not a valid PLY property name");
  m = fx.meshes();
  m.scalars[1].name = "red";
  expect_invalid(m, "'red' clashes with a standard PLY property");
  m = fx.meshes();
  m.scalars[1].name = "volume";
  expect_invalid(m, "'volume' is given twice");
  m = fx.meshes();
  m.scalars[1].values.pop_back();
  expect_invalid(m, "'speed' has 2 values for 3 bubbles");
  m = fx.meshes();
  m.colour_by = "pressure";
  expect_invalid(m, "colour_by 'pressure' names no scalar");
  m = fx.meshes();
  m.colour_by = "speed";  // NaN cannot be coloured
  expect_invalid(m, "is NaN");
  m = fx.meshes();
  m.positions[2] = nullptr;
  expect_invalid(m, "positions of bubble 2 are null");
  m = fx.meshes();
  const std::vector<Vec3> odd(fx.a.begin(), fx.a.begin() + 30);
  m.positions[0] = &odd;
  expect_invalid(m, "bubble 0 has 30 positions");
  ExportOptions with_scalar = colour_options();
  with_scalar.scalar = {1.0};
  expect_invalid(fx.meshes(), "options.scalar must be empty", with_scalar);
  EXPECT_TRUE(entries().empty());
}

}  // namespace
}  // namespace bubbles::io
