// Tests of io/mesh_io: OFF / PLY round trips of a bubble topology, atomic writes, error paths.
#include "io/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;
using geometry::SurfaceTopology;

// A unique, empty directory per test, removed afterwards.
class MeshIoTest : public bubbles::testing::TempDirTest {};

// Positions of a depth-`depth` bubble topology: the control mesh of the unit cube refined by
// edge midpoints (VertexInfo::parent), then pushed onto a sphere so that the coordinates are
// not dyadic (a float round trip is then not trivially exact).
std::vector<Vec3> bubble_positions(const SurfaceTopology& topo) {
  std::array<Vec3, 8> corners;
  const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int i = 0; i < 8; ++i) corners[i] = Vec3(uvw[i][0], uvw[i][1], uvw[i][2]);
  std::vector<Vec3> p(topo.finest().n_vertices);
  geometry::control_positions(corners, p.data());
  for (int v = geometry::kControlVertices; v < static_cast<int>(p.size()); ++v) {
    const auto& parent = topo.vertices[v].parent;
    p[v] = 0.5 * (p[parent[0]] + p[parent[1]]);
  }
  const Vec3 centre(0.5, 0.5, 0.5);
  for (Vec3& x : p) {
    const Vec3 d = x - centre;
    x = centre + Vec3(0.1, -0.2, 0.3) + (0.7 + 0.05 * d.x()) * d.normalized();
  }
  return p;
}

// Number of distinct (vertex, texture coordinate) pairs of a level: the vertex count of a file
// written with texture coordinates.
std::size_t distinct_corners(const geometry::TopologyLevel& level) {
  std::set<std::tuple<int, double, double>> corners;
  for (std::size_t t = 0; t < level.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      corners.emplace(level.triangles[t][k], level.tex_coords[t][k].x(),
                      level.tex_coords[t][k].y());
    }
  }
  return corners.size();
}

std::vector<double> test_scalar(int n) {
  std::vector<double> s(n);
  for (int v = 0; v < n; ++v) s[v] = -0.2 + 1.4 * v / (n - 1);  // exercises the clamping
  return s;
}

// The 8-bit colour the writer should store for scalar s.
std::array<int, 3> expected_colour(double s, const ExportOptions& o) {
  const Vec3 c = flow::colour_map((s - o.scalar_min) / (o.scalar_max - o.scalar_min), o.colour_map);
  return {static_cast<int>(std::lround(c.x() * 255)), static_cast<int>(std::lround(c.y() * 255)),
          static_cast<int>(std::lround(c.z() * 255))};
}

std::array<int, 3> to_bytes(const Vec3& c) {
  return {static_cast<int>(std::lround(c.x() * 255)), static_cast<int>(std::lround(c.y() * 255)),
          static_cast<int>(std::lround(c.z() * 255))};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string header_of(const std::string& path) {
  const std::string text = slurp(path);
  const auto end = text.find("end_header");
  return end == std::string::npos ? text.substr(0, text.find('\n')) : text.substr(0, end);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct Format {
  const char* name;
  const char* extension;
  bool binary;
};

class RoundTrip : public MeshIoTest, public ::testing::WithParamInterface<Format> {};

TEST_P(RoundTrip, DepthTwoBubbleKeepsPositionsConnectivityColoursAndNormals) {
  const SurfaceTopology& topo = geometry::surface_topology(2);
  const std::vector<Vec3> pos = bubble_positions(topo);
  ExportOptions o;
  o.binary = GetParam().binary;
  o.tex_coords = false;  // watertight, indexed like the topology
  o.scalar = test_scalar(static_cast<int>(pos.size()));
  o.colour_map = "coolwarm";
  const std::string path = file(std::string("bubble.") + GetParam().extension);
  write_surface(path, topo, pos, o);
  EXPECT_EQ(entries(), std::set<std::string>{fs::path(path).filename().string()});

  const MeshData m = read_mesh(path);
  ASSERT_EQ(m.positions.size(), pos.size());
  EXPECT_EQ(m.positions, pos);  // float64: the exact doubles
  ASSERT_EQ(m.triangles.size(), topo.finest().triangles.size());
  EXPECT_EQ(m.triangles, topo.finest().triangles);

  ASSERT_EQ(m.colours.size(), pos.size());
  for (std::size_t v = 0; v < pos.size(); ++v) {
    EXPECT_EQ(to_bytes(m.colours[v]), expected_colour(o.scalar[v], o)) << "vertex " << v;
  }
  if (std::string(GetParam().extension) == "off") {
    EXPECT_TRUE(m.normals.empty());  // OFF gets positions and colours only
    return;
  }
  ASSERT_EQ(m.normals.size(), pos.size());
  const Vec3 centre = Vec3(0.5, 0.5, 0.5) + Vec3(0.1, -0.2, 0.3);
  for (std::size_t v = 0; v < pos.size(); ++v) {
    EXPECT_NEAR(m.normals[v].norm(), 1.0, 1e-5) << "vertex " << v;
    EXPECT_GT(m.normals[v].dot((pos[v] - centre).normalized()), 0.9) << "vertex " << v;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip,
                         ::testing::Values(Format{"off", "off", false},
                                           Format{"ply_ascii", "ply", false},
                                           Format{"ply_binary", "ply", true}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_F(MeshIoTest, Float32FilesHoldTheRoundedPositions) {
  const SurfaceTopology& topo = geometry::surface_topology(1);
  const std::vector<Vec3> pos = bubble_positions(topo);
  const std::vector<Vec3> rounded = as_written(pos, PositionPrecision::float32);
  for (const auto& [name, binary] :
       {std::pair<const char*, bool>{"b.ply", true}, std::pair<const char*, bool>{"a.ply", false},
        std::pair<const char*, bool>{"a.off", false}}) {
    ExportOptions o;
    o.binary = binary;
    o.precision = PositionPrecision::float32;
    write_surface(file(name), topo, pos, o);
    if (std::string(name).find("ply") != std::string::npos) {
      EXPECT_NE(header_of(file(name)).find("property float x\n"), std::string::npos) << name;
    }
    const MeshData m = read_mesh(file(name));
    if (std::string(name) == "a.off") {
      // OFF has no types: its 9-digit decimals read back as the floats they stand for.
      for (std::size_t v = 0; v < pos.size(); ++v) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(static_cast<float>(m.positions[v][k]), rounded[v][k]);
      }
    } else {
      EXPECT_EQ(m.positions, rounded) << name;
    }
    EXPECT_NE(m.positions, pos) << name;  // the rounding is real for these positions
  }
}

TEST_F(MeshIoTest, Float64FilesHoldTheExactDoublesInEveryFormat) {
  const SurfaceTopology& topo = geometry::surface_topology(1);
  std::vector<Vec3> pos = bubble_positions(topo);
  for (Vec3& p : pos) p = p * (1.0 / 3.0) + Vec3::Constant(1e6 + 1.0 / 7.0);  // no short decimal
  for (const auto& [name, binary] :
       {std::pair<const char*, bool>{"b.ply", true}, std::pair<const char*, bool>{"a.ply", false},
        std::pair<const char*, bool>{"a.off", false}}) {
    ExportOptions o;
    o.binary = binary;
    write_surface(file(name), topo, pos, o);
    EXPECT_EQ(read_mesh(file(name)).positions, pos) << name;
  }
  EXPECT_NE(header_of(file("b.ply")).find("property double x\n"), std::string::npos);
}

// Texture coordinates go per face corner (MeshLab's wedge coordinates): one vertex per surface
// point, so the file is closed and indexed exactly like the topology; OFF gets none.
TEST_F(MeshIoTest, TextureCoordinatesArePerFaceCornerAndTheSurfaceStaysClosed) {
  const SurfaceTopology& topo = geometry::surface_topology(2);
  const auto& level = topo.finest();
  const std::vector<Vec3> pos = bubble_positions(topo);
  ASSERT_GT(distinct_corners(level), pos.size());  // the atlas does have seams
  for (const auto& [name, binary] :
       {std::pair<const char*, bool>{"t.ply", true}, std::pair<const char*, bool>{"ta.ply", false},
        std::pair<const char*, bool>{"t.off", false}}) {
    SCOPED_TRACE(name);
    ExportOptions o;
    o.binary = binary;
    o.scalar = test_scalar(static_cast<int>(pos.size()));
    write_surface(file(name), topo, pos, o);
    const std::string header = header_of(file(name));
    const bool ply = std::string(name).find(".ply") != std::string::npos;
    if (ply) {
      EXPECT_NE(header.find("property list uchar float texcoord\n"), std::string::npos) << header;
      EXPECT_EQ(header.find("property float s\n"), std::string::npos) << header;
    } else {
      EXPECT_EQ(header.rfind("COFF", 0), 0u) << header;
    }
    const MeshData m = read_mesh(file(name));
    EXPECT_EQ(m.positions, pos);
    EXPECT_EQ(m.triangles, level.triangles);
  }
  // The ASCII file's face lines carry the atlas coordinates of each corner, as floats.
  std::ifstream in(file("ta.ply"));
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
  }
  for (std::size_t v = 0; v < pos.size(); ++v) std::getline(in, line);
  for (std::size_t t = 0; t < level.triangles.size(); ++t) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream w(line);
    int n = 0, a = 0, b = 0, c = 0, k = 0;
    w >> n >> a >> b >> c >> k;
    ASSERT_EQ(n, 3);
    ASSERT_EQ(k, 6) << "triangle " << t;
    for (int corner = 0; corner < 3; ++corner) {
      float s = 0, u = 0;
      w >> s >> u;
      EXPECT_EQ(s, static_cast<float>(level.tex_coords[t][corner].x())) << "triangle " << t;
      EXPECT_EQ(u, static_cast<float>(level.tex_coords[t][corner].y())) << "triangle " << t;
    }
  }
}

TEST_F(MeshIoTest, WithoutScalarOrNormalsNoColoursOrNormalsAreWritten) {
  const std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<Tri> tris = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  ExportOptions o;
  o.normals = false;
  for (const char* name : {"tet.off", "tet.ply"}) {
    write_mesh(file(name), pos, tris, o);
    const MeshData m = read_mesh(file(name));
    EXPECT_EQ(m.positions, pos);
    EXPECT_EQ(m.triangles, tris);
    EXPECT_TRUE(m.colours.empty()) << name;
    EXPECT_TRUE(m.normals.empty()) << name;
  }
}

TEST_F(MeshIoTest, WriteMeshWritesNonManifoldInputAsGiven) {
  // Three triangles on one edge: written as they are, read back as they are.
  const std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  const std::vector<Tri> tris = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  write_mesh(file("nm.ply"), pos, tris);
  const MeshData m = read_mesh(file("nm.ply"));
  EXPECT_EQ(m.triangles, tris);
  EXPECT_EQ(m.positions, pos);
}

TEST_F(MeshIoTest, ReadMeshGivesTheFilesTrianglesWhereTheMeshIsNonManifold) {
  // Three triangles on the edge 0-1 in a 5-vertex OFF: OpenMesh's reader gives the third its own
  // copies of its vertices; read_mesh maps them back to the file's.
  write_text(file("nm.off"),
             "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  const MeshData m = read_mesh(file("nm.off"));
  ASSERT_EQ(m.positions.size(), 5u);
  const std::vector<Tri> expected = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  ASSERT_EQ(m.triangles.size(), 3u);
  for (int t = 0; t < 3; ++t) {
    // OpenMesh may start a face at another corner: compare up to rotation.
    Tri got = m.triangles[t];
    while (got[0] != expected[t][0]) got = {got[1], got[2], got[0]};
    EXPECT_EQ(got, expected[t]) << "triangle " << t;
  }
  EXPECT_EQ(m.positions[4], Vec3(0, 0, 1));
}

TEST_F(MeshIoTest, ReplacesAnExistingFileAndLeavesNoTemporary) {
  const SurfaceTopology& topo = geometry::surface_topology(0);
  const std::vector<Vec3> pos = bubble_positions(topo);
  const std::string path = file("x.ply");
  write_text(path, "old content");
  write_surface(path, topo, pos);
  EXPECT_EQ(read_mesh(path).positions, pos);  // one vertex per surface point, also textured
  EXPECT_EQ(entries(), std::set<std::string>{"x.ply"});
}

TEST_F(MeshIoTest, GarbageFileIsAnIoErrorNamingThePath) {
  for (const char* name : {"garbage.off", "garbage.ply", "garbage.stl"}) {
    const std::string path = file(name);
    write_text(path, "this is not a mesh\n\x01\x02 at all\n");
    try {
      read_mesh(path);
      ADD_FAILURE() << "no exception for " << name;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST_F(MeshIoTest, MissingFileIsAnIoErrorNamingThePath) {
  const std::string path = file("missing.ply");
  try {
    read_mesh(path);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

TEST_F(MeshIoTest, NonTriangleFaceIsAnIoErrorNamingTheFace) {
  const std::string path = file("quad.off");
  write_text(path, "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n3 0 1 4\n4 0 3 2 1\n");
  try {
    read_mesh(path);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("face 1 has 4 vertices"), std::string::npos) << what;
  }
}

// A file's text and what reading it must give: `triangles` triangles when `expected` is empty,
// else an IoError naming the file and containing `expected`.
struct ReadCase {
  std::string text, expected;
};

void expect_read_cases(const std::string& path, const std::vector<ReadCase>& cases,
                       std::size_t triangles) {
  for (const ReadCase& c : cases) {
    SCOPED_TRACE(c.text);
    write_text(path, c.text);
    if (c.expected.empty()) {
      EXPECT_EQ(read_mesh(path).triangles.size(), triangles);
      continue;
    }
    try {
      read_mesh(path);
      ADD_FAILURE() << "no exception";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    }
  }
}

// The ASCII PLY body is checked against its header before OpenMesh reads it (which loops forever
// on a list count that overflows its type and zeroes the rest of the mesh after a bad number).
TEST_F(MeshIoTest, AsciiPlyBodyErrorsNameTheLineAndTheEntry) {
  const std::string h =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = h + "0 0 0\n1 0 0\n0 1 0\n";
  expect_read_cases(
      file("body.ply"),
      {
          {vertices + "3 0 1 2\n", ""},  // the valid file
          {h + "0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n",
           "line 11: vertex 1 property z is not a finite float"},
          {h + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n",
           "line 11: vertex 1 property z is not a finite float"},
          {vertices + "256 0 1 2\n",
           "line 13: face 0 property vertex_indices count is not a uchar"},
          {vertices + "4 0 1 2 0\n", "line 13: face 0 has 4 vertices; only triangle meshes"},
          {vertices + "3 0 1 3\n", "line 13: face 0 has vertex index 3, not one of the 3"},
          {vertices + "3 0 1\n", "truncated: the file ends in face 0"},
          {h + "0 0 0\n1 0 0\n", "truncated: the file ends in vertex 2"},
      },
      1);
}

// ASCII OFF is checked the way OpenMesh's reader walks it: header line, then tokens.
TEST_F(MeshIoTest, AsciiOffErrorsNameTheLineAndTheProblem) {
  const std::string v = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string tet = v + "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string h = "OFF\n4 4 0\n";
  expect_read_cases(
      file("t.off"),
      {
          {h + tet, ""},
          // Extra values on a vertex line and a vertex over two lines read as OpenMesh reads them.
          {h + "0 0 0 255 0 0\n1 0\n0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", ""},
          {h + v + "3 0 2 1\n3 0 1 3 9 9\n3 0 3 2\n3 1 2 3\n",
           "line 8: face 1: values after its 3 vertex indices"},
          {"OFF 4 4 0\n" + tet, "line 1: an integer after the OFF header"},
          {"OFF  BINARY\n" + tet, "line 1: 'BINARY' after the OFF header must follow it"},
          {"OFF\n# a comment\n4 4 0\n" + tet, "line 2: bad OFF vertex and face counts"},
          {"OFF\n4 4\n" + tet, "line 11: truncated: 4 faces expected"},  // 0 read as edges
          {h + "0 0 0\n1 x 0\n0 1 0\n0 0 1\n",
           "line 4: vertex 1: expected a finite number, found a 1-character token"},
          {h + v + "3 0 2 1\n4294967295 0 1 3\n", "line 8: face 1 has 4294967295 vertices"},
          {h + v + "3 0 2 1\n3 0 1 4\n", "face 1 has a bad vertex"},
          {h + v + "3 0 2 1\n", "truncated: 4 faces expected"},
          {"NOFF\n1 0 0\n0 0 0 0 0\n", "truncated: 1 vertices expected"},  // 6 numbers with N
      },
      4);
}

// Binary OFF: little-endian int32 counts, float32 positions, int32 face counts and indices.
std::string binary_off(const std::vector<std::int32_t>& head, const std::vector<float>& xyz,
                       const std::vector<std::int32_t>& faces, const std::string& header = "OFF") {
  std::string b = header + " BINARY\n";
  const auto put = [&b](const void* p) { b.append(static_cast<const char*>(p), 4); };
  for (const std::int32_t i : head) put(&i);
  for (const float x : xyz) put(&x);
  for (const std::int32_t i : faces) put(&i);
  return b;
}

TEST_F(MeshIoTest, BinaryOffIsCheckedFaceByFace) {
  const std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::int32_t> faces = {3, 0, 2, 1, 3, 0, 1, 3, 3, 0, 3, 2, 3, 1, 2, 3};
  std::vector<std::int32_t> quad = faces, out_of_range = faces;
  quad[12] = 4;
  out_of_range[15] = 4;
  std::vector<float> nan_xyz = xyz;
  nan_xyz[4] = std::numeric_limits<float>::quiet_NaN();
  const std::vector<std::int32_t> head = {4, 4, 0};
  expect_read_cases(
      file("b.off"),
      {
          {binary_off(head, xyz, faces), ""},
          {binary_off(head, xyz, quad), "binary OFF: face 3 has 4 vertices"},
          {binary_off(head, xyz, out_of_range), "binary OFF: face 3 has a bad vertex index"},
          {binary_off(head, nan_xyz, faces), "binary OFF: vertex 1 is not finite"},
          {binary_off({4, 5, 0}, xyz, faces), "need more bytes than the file has"},
          {binary_off({4}, {}, {}), "binary OFF truncated in the counts"},
          {binary_off(head, xyz, faces, "NOFF"), "binary NOFF is not supported"},
      },
      4);
}

TEST_F(MeshIoTest, MeshWithoutFacesIsAnIoError) {
  const std::string path = file("points.off");
  write_text(path, "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  try {
    read_mesh(path);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
  }
}

TEST_F(MeshIoTest, ReadsObjAndStl) {
  write_text(file("t.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n");
  const MeshData obj = read_mesh(file("t.obj"));
  EXPECT_EQ(obj.positions.size(), 4u);
  EXPECT_EQ(obj.triangles, (std::vector<Tri>{{0, 2, 1}, {0, 1, 3}}));
  write_text(file("t.stl"),
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
             "endloop\nendfacet\nendsolid t\n");
  const MeshData stl = read_mesh(file("t.stl"));
  EXPECT_EQ(stl.positions.size(), 3u);
  EXPECT_EQ(stl.triangles.size(), 1u);
}

TEST_F(MeshIoTest, UnknownExtensionIsAnIoError) {
  const SurfaceTopology& topo = geometry::surface_topology(0);
  const std::vector<Vec3> pos = bubble_positions(topo);
  for (const char* name : {"x.vtk", "x", "x.ply.bak"}) {
    const std::string path = file(name);
    try {
      write_surface(path, topo, pos);
      ADD_FAILURE() << "no exception for " << name;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("extension"), std::string::npos) << e.what();
    }
  }
  write_text(file("y.vtk"), "# vtk DataFile Version 2.0\n");
  EXPECT_THROW(read_mesh(file("y.vtk")), IoError);
  EXPECT_TRUE(entries() == std::set<std::string>{"y.vtk"});
}

TEST_F(MeshIoTest, WritingIntoAMissingDirectoryIsAnIoErrorAndLeavesNothing) {
  const SurfaceTopology& topo = geometry::surface_topology(0);
  const std::vector<Vec3> pos = bubble_positions(topo);
  const std::string path = file("no/such/dir/x.off");
  try {
    write_surface(path, topo, pos);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(entries().empty());
}

TEST_F(MeshIoTest, FailedRenameRemovesTheTemporaryFile) {
  // The target is a non-empty directory: the temporary file is written, the rename fails.
  const SurfaceTopology& topo = geometry::surface_topology(0);
  const std::vector<Vec3> pos = bubble_positions(topo);
  const std::string path = file("target.ply");
  fs::create_directories(path);
  write_text(path + "/keep", "x");
  try {
    write_surface(path, topo, pos);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), std::set<std::string>{"target.ply"});
  EXPECT_TRUE(fs::is_directory(path));
}

TEST_F(MeshIoTest, BadArgumentsAreInvalidInputAndWriteNothing) {
  const SurfaceTopology& topo = geometry::surface_topology(1);
  std::vector<Vec3> pos = bubble_positions(topo);
  EXPECT_THROW(write_surface(file("a.ply"), topo, std::vector<Vec3>(pos.begin(), pos.end() - 1)),
               InvalidInput);
  ExportOptions o;
  o.scalar = {1.0, 2.0};
  EXPECT_THROW(write_surface(file("a.ply"), topo, pos, o), InvalidInput);
  o.scalar = test_scalar(static_cast<int>(pos.size()));
  o.colour_map = "jet";
  EXPECT_THROW(write_surface(file("a.ply"), topo, pos, o), InvalidInput);
  o.colour_map = "grey";
  o.scalar_max = o.scalar_min;
  EXPECT_THROW(write_surface(file("a.ply"), topo, pos, o), InvalidInput);
  pos[3].x() = std::nan("");
  EXPECT_THROW(write_surface(file("a.ply"), topo, pos), InvalidInput);
  EXPECT_THROW(write_mesh(file("b.ply"), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}),
               InvalidInput);
  EXPECT_TRUE(entries().empty());
}

TEST_F(MeshIoTest, LevelIsChosenByThePositionCount) {
  const SurfaceTopology& topo = geometry::surface_topology(2);
  const std::vector<Vec3> fine = bubble_positions(topo);
  const std::vector<Vec3> coarse(fine.begin(), fine.begin() + topo.levels[1].n_vertices);
  ExportOptions o;
  o.tex_coords = false;
  write_surface(file("l1.off"), topo, coarse, o);
  const MeshData m = read_mesh(file("l1.off"));
  EXPECT_EQ(m.triangles, topo.levels[1].triangles);
}

TEST_F(MeshIoTest, ConcurrentWritesAndReads) {
  const SurfaceTopology& topo = geometry::surface_topology(2);
  const std::vector<Vec3> pos = bubble_positions(topo);
  std::vector<std::thread> threads;
  std::vector<int> ok(8, 0);
  for (int i = 0; i < 8; ++i) {
    threads.emplace_back([&, i] {
      ExportOptions o;
      o.binary = i % 2 == 0;
      const std::string path = file("c" + std::to_string(i) + (i % 3 == 0 ? ".off" : ".ply"));
      for (int r = 0; r < 5; ++r) {
        write_surface(path, topo, pos, o);
        ok[i] += read_mesh(path).triangles.size() == topo.finest().triangles.size();
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok, std::vector<int>(8, 5));
  EXPECT_EQ(entries().size(), 8u);
}

}  // namespace
}  // namespace bubbles::io
