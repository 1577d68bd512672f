#pragma once
// The connectivity of a bubble surface: the 48-triangle control mesh of paper section 2 and its
// uniform 1-to-4 refinements. It depends only on the depth, so it is built once per depth
// (`surface_topology`) and shared by every bubble; a bubble is then a flat array of positions
// indexed like this topology.
//
// Control mesh numbering (level 0, 26 vertices):
//   0-7    the hex corners (VTK order, see hex_cell.h)
//   8-19   hex edge midpoints, in kHexEdges order
//   20-25  face centres, in kHexFaces order
// Control triangles: face f has triangles 8f..8f+7, fanned around its centre
//   (c, q0, m01), (c, m01, q1), (c, q1, m12), (c, m12, q2), ... outward-oriented.
//
// Refinement: level l+1 keeps the vertices of level l at the same indices and appends one
// vertex per edge of level l (index V_l + edge index). Triangle t = (a, b, c) of level l with
// edge vertices ab, bc, ca has children 4t..4t+3 = (a,ab,ca), (ab,b,bc), (ca,bc,c), (bc,ca,ab),
// the same child order as OpenSubdiv's Far::TopologyRefiner for triangles.
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/types.h"

namespace bubbles::geometry {

/// Deepest supported refinement: 48 * 4^6 = 196,608 triangles, 98,306 vertices. Deeper is
/// rejected with InvalidInput (memory grows 4x a level and the paper uses depth 2).
inline constexpr int kMaxDepth = 6;
inline constexpr int kControlVertices = 26;
inline constexpr int kControlTriangles = 48;
inline constexpr int kControlEdges = 72;

enum class VertexClass : std::uint8_t {
  corner,       ///< a hex corner (skeleton)
  edge,         ///< on a hex edge, not a corner (skeleton)
  face_centre,  ///< one of the 6 control face centres
  face,         ///< inside a hex face (not on the skeleton, not a face centre)
};
inline bool on_skeleton(VertexClass c) {
  return c == VertexClass::corner || c == VertexClass::edge;
}

/// Where a vertex was born on the control mesh: a control vertex, a control edge or the
/// interior of a control triangle. Refined vertices never leave their birth element's cone
/// during fairing (see docs/fairing.md), so this is what containment is built on.
enum class HomeKind : std::uint8_t { vertex, edge, triangle };

struct VertexInfo {
  VertexClass cls;
  HomeKind home_kind;
  std::int8_t birth_level;  ///< 0 for control vertices
  std::int8_t hex_face;     ///< 0-5 for face and face_centre vertices, -1 on the skeleton
  std::int8_t hex_edge;     ///< 0-11 for edge vertices, -1 otherwise
  std::int16_t home;        ///< control vertex (0-25), control edge (0-71) or triangle (0-47)
  std::int32_t parent[2];   ///< endpoints of the parent edge at level birth_level-1; -1, -1 at 0
};

/// One level of the refinement hierarchy.
struct TopologyLevel {
  int n_vertices = 0;
  std::vector<Tri> triangles;                   ///< outward-oriented
  std::vector<std::array<int, 2>> edges;        ///< OpenMesh edge order of this level's mesh
  std::vector<std::array<Vec2, 3>> tex_coords;  ///< per triangle corner (= per halfedge)
  std::vector<int> control_triangle;            ///< control triangle each triangle lies in
  // Compressed adjacency (offsets has n_vertices + 1 entries).
  std::vector<int> ring_offsets, ring;          ///< 1-ring neighbours, in cyclic order
  std::vector<int> face_offsets, vertex_faces;  ///< incident triangles of each vertex
};

struct SurfaceTopology {
  int depth = 0;
  std::vector<TopologyLevel> levels;  ///< levels[0] is the control mesh, levels[depth] the finest
  std::vector<VertexInfo> vertices;   ///< for every vertex of the finest level
  /// Control edges (level 0 edges) as vertex pairs; index = level-0 edge index.
  const std::vector<std::array<int, 2>>& control_edges() const { return levels[0].edges; }
  const TopologyLevel& finest() const { return levels[depth]; }
};

/// The shared topology of depth `depth` (0..kMaxDepth), built on first use, thread-safe.
/// Throws InvalidInput for a depth outside 0..kMaxDepth.
const SurfaceTopology& surface_topology(int depth);

/// Vertex and triangle counts of depth d: 2 + 24 * 4^d and 48 * 4^d.
inline int vertex_count(int depth) {
  return 2 + 24 * (1 << (2 * depth));
}
inline int triangle_count(int depth) {
  return 48 * (1 << (2 * depth));
}

/// Positions of the 26 control vertices of a cell: corners, edge midpoints, face centres.
void control_positions(const std::array<Vec3, 8>& corners, Vec3* out26);

}  // namespace bubbles::geometry
