#include "geometry/topology.h"
#include "geometry/openmesh_mesh.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"

using namespace bubbles::geometry;

class TopologyDepth : public ::testing::TestWithParam<int> {};

TEST_P(TopologyDepth, CountsAndEulerCharacteristic) {
  const int d = GetParam();
  const SurfaceTopology& t = surface_topology(d);
  const TopologyLevel& f = t.finest();
  EXPECT_EQ(static_cast<int>(f.triangles.size()), 48 * (1 << (2 * d)));
  EXPECT_EQ(f.n_vertices, vertex_count(d));
  EXPECT_EQ(static_cast<int>(f.triangles.size()), triangle_count(d));
  const int chi =
      f.n_vertices - static_cast<int>(f.edges.size()) + static_cast<int>(f.triangles.size());
  EXPECT_EQ(chi, 2);
  // Closed 2-manifold: every directed edge appears once, its reverse once.
  std::set<std::pair<int, int>> directed;
  for (const Tri& tri : f.triangles) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(directed.insert({tri[k], tri[(k + 1) % 3]}).second);
    }
  }
  for (const auto& [a, b] : directed) EXPECT_TRUE(directed.count({b, a})) << a << " " << b;
  EXPECT_EQ(static_cast<int>(t.vertices.size()), f.n_vertices);
}

TEST_P(TopologyDepth, OutwardOrientedOnTheCube) {
  // The refined control mesh of the unit cube encloses volume +1 (outward orientation).
  const int d = GetParam();
  const auto p = refined_control_positions(unit_cube(), d);
  double six_v = 0;
  for (const Tri& t : surface_topology(d).finest().triangles) {
    six_v += p[t[0]].dot(p[t[1]].cross(p[t[2]]));
  }
  EXPECT_NEAR(six_v / 6, 1.0, 1e-12);
}

TEST_P(TopologyDepth, ClassesFollowTheCellSkeleton) {
  // On the unit cube: corners are corners; edge points lie on a hex edge (two coordinates in
  // {0,1}); face points lie inside a face (exactly one coordinate in {0,1}).
  const int d = GetParam();
  const SurfaceTopology& t = surface_topology(d);
  const auto p = refined_control_positions(unit_cube(), d);
  std::map<VertexClass, int> count;
  for (int v = 0; v < t.finest().n_vertices; ++v) {
    int on = 0;
    for (int k = 0; k < 3; ++k) on += (p[v][k] == 0.0 || p[v][k] == 1.0);
    const VertexClass c = t.vertices[v].cls;
    ++count[c];
    if (c == VertexClass::corner) {
      EXPECT_EQ(on, 3);
    }
    if (c == VertexClass::edge) {
      EXPECT_EQ(on, 2) << v;
    }
    if (c == VertexClass::face || c == VertexClass::face_centre) {
      EXPECT_EQ(on, 1) << v;
    }
  }
  const int n = 1 << d;  // segments per hex edge half: 2^d per half edge
  EXPECT_EQ(count[VertexClass::corner], 8);
  EXPECT_EQ(count[VertexClass::face_centre], 6);
  EXPECT_EQ(count[VertexClass::edge], 12 * (2 * n - 1));
}

TEST_P(TopologyDepth, TextureChartsFollowFaces) {
  // Each triangle's texture coordinates lie in the atlas tile of its hex face, and within the
  // tile they are the face's bilinear coordinates (checked on the unit cube).
  const int d = GetParam();
  const SurfaceTopology& t = surface_topology(d);
  const TopologyLevel& f = t.finest();
  const auto p = refined_control_positions(unit_cube(), d);
  for (std::size_t i = 0; i < f.triangles.size(); ++i) {
    const int face = f.control_triangle[i] / 8;
    const Vec2 origin((face % 3) / 3.0, (face / 3) / 2.0);
    for (int k = 0; k < 3; ++k) {
      const Vec2 local = (f.tex_coords[i][k] - origin).cwiseQuotient(Vec2(1 / 3.0, 0.5));
      ASSERT_GE(local.x(), -1e-12);
      ASSERT_LE(local.x(), 1 + 1e-12);
      ASSERT_GE(local.y(), -1e-12);
      ASSERT_LE(local.y(), 1 + 1e-12);
      // Bilinear map of the face's corners at (u, v) reproduces the vertex (faces are planar).
      const auto& fc = kHexFaces[face];
      const HexCell cube = unit_cube();
      const double u = local.x(), w = local.y();
      const Vec3 q = (1 - u) * (1 - w) * cube.corners[fc[0]] + u * (1 - w) * cube.corners[fc[1]] +
                     u * w * cube.corners[fc[2]] + (1 - u) * w * cube.corners[fc[3]];
      ASSERT_LT((q - p[f.triangles[i][k]]).norm(), 1e-12);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Depths, TopologyDepth, ::testing::Values(0, 1, 2, 3));

TEST(Topology, SharedPerDepthAndNested) {
  EXPECT_EQ(&surface_topology(2), &surface_topology(2));
  const SurfaceTopology& t = surface_topology(3);
  for (int l = 0; l < 3; ++l) {
    // Vertices of level l keep their index at level l+1; the new ones are the edge children.
    EXPECT_EQ(t.levels[l + 1].n_vertices,
              t.levels[l].n_vertices + static_cast<int>(t.levels[l].edges.size()));
    for (std::size_t e = 0; e < t.levels[l].edges.size(); ++e) {
      const VertexInfo& vi = t.vertices[t.levels[l].n_vertices + e];
      EXPECT_EQ(vi.birth_level, l + 1);
      EXPECT_EQ(vi.parent[0], t.levels[l].edges[e][0]);
      EXPECT_EQ(vi.parent[1], t.levels[l].edges[e][1]);
    }
  }
}

TEST(Topology, DepthOutOfRangeIsAClearError) {
  EXPECT_THROW(surface_topology(-1), bubbles::InvalidInput);
  try {
    surface_topology(kMaxDepth + 1);
    FAIL();
  } catch (const bubbles::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos);
  }
}

TEST(Topology, OpenMeshMeshCarriesClassesAndTexCoords) {
  const SurfaceTopology& t = surface_topology(1);
  const auto p = refined_control_positions(unit_cube(), 1);
  TriMesh m = to_openmesh(t, 1, p);
  EXPECT_EQ(m.n_vertices(), 98u);
  EXPECT_EQ(m.n_faces(), 192u);
  EXPECT_TRUE(m.is_trimesh());
  OpenMesh::VPropHandleT<int> cls;
  ASSERT_TRUE(m.get_property_handle(cls, kVertexClassProperty));
  int corners = 0;
  for (auto v : m.vertices())
    corners += m.property(cls, v) == static_cast<int>(VertexClass::corner);
  EXPECT_EQ(corners, 8);
  // Halfedges of one vertex in different faces of the hex carry different charts.
  std::set<std::pair<double, double>> uvs;
  for (auto h : m.vih_range(m.vertex_handle(0))) {
    const auto uv = m.texcoord2D(h);
    uvs.insert({uv[0], uv[1]});
  }
  EXPECT_EQ(uvs.size(), 3u);  // a corner touches three faces
}
