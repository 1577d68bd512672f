#pragma once
// A bubble level as an OpenMesh mesh, for callers who want OpenMesh's algorithms on a bubble.
// Kept out of geometry/topology.h so that OpenMesh reaches only the units that ask for it.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <vector>

#include "geometry/topology.h"

namespace bubbles::geometry {

/// Double-precision OpenMesh triangle mesh with halfedge texture coordinates and normals.
struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2d;
  VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Color);
  HalfedgeAttributes(OpenMesh::Attributes::TexCoord2D | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// Name of the per-vertex VertexClass property ("v:bubble_class", stored as int) that
/// `to_openmesh` attaches.
inline constexpr const char* kVertexClassProperty = "v:bubble_class";

/// Builds an OpenMesh mesh of level `level` of `topology` with the given positions (at least
/// levels[level].n_vertices of them): halfedge texture coordinates, vertex and face normals and
/// the vertex class property. Not for the hot path.
TriMesh to_openmesh(const SurfaceTopology& topology, int level, const std::vector<Vec3>& positions);

}  // namespace bubbles::geometry
