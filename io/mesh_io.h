#pragma once
// Mesh export (OFF and PLY, ASCII or binary: the project's own writers, io/mesh_write.cpp) and
// import (OFF, PLY, OBJ and STL through OpenMesh IO, io/mesh_io.cpp); many bubbles in one PLY
// with per-vertex bubble id and scalar properties. Writes are atomic (io/atomic_file.h).
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/surface.h"
#include "geometry/topology.h"
#include "geometry/types.h"

namespace bubbles::io {

using geometry::Tri;
using geometry::Vec2;
using geometry::Vec3;


/// How positions are stored in a written file.
enum class PositionPrecision : std::uint8_t {
  float64,  ///< PLY `double`, OFF with 17 significant digits: the file holds the exact doubles
  float32,  ///< PLY `float`, OFF with 9 digits: half the size, each coordinate rounded to float
};

struct ExportOptions {
  bool binary = true;   ///< PLY only; OFF is always ASCII
  bool normals = true;  ///< per-vertex normals (PLY only: `float nx ny nz`)
  /// Texture coordinates of the atlas (write_surface / write_bubbles, PLY only), per face corner
  /// as `property list uchar float texcoord` (6 values per triangle, MeshLab's wedge texture
  /// coordinates): one vertex per surface point, so the file is closed and indexed exactly like
  /// the topology. OFF has per-vertex coordinates only and gets none.
  bool tex_coords = true;
  /// float64 by default. A float32 file verifies as contained only when the surface kept a
  /// margin above float32's spacing of its coordinates (geometry::fit_for_float32 rebuilds it
  /// with geometry::float32_margin); check what will be written with as_written().
  PositionPrecision precision = PositionPrecision::float64;
  std::vector<double> scalar;  ///< optional per-vertex scalar, written as colour through the map
  double scalar_min = 0, scalar_max = 1;
  std::string colour_map = "viridis";
};

/// The positions as a file of `precision` stores them (a copy; rounded to float for float32), so
/// that a caller can verify exactly what a reader will get. Thread-safe.
std::vector<Vec3> as_written(const std::vector<Vec3>& positions, PositionPrecision precision);

/// Writes the level of the bubble topology whose vertex count equals positions.size() (the
/// finest for a Surface) to `path` (.off or .ply): one vertex per topology vertex, positions in
/// options.precision, normals as float.
/// Throws IoError naming the file on failure (never leaving a partial or temporary file) and
/// InvalidInput for bad arguments (no matching level, non-finite positions, bad scalar).
void write_surface(const std::string& path, const geometry::SurfaceTopology& topology,
                   const std::vector<Vec3>& positions, const ExportOptions& options = {});

/// Writes a bubble surface, uniform (as the overload above with its depth's topology) or adaptive
/// (its own triangles and texture coordinates), with the same options and errors.
void write_surface(const std::string& path, const geometry::Surface& surface,
                   const ExportOptions& options = {});

/// Writes an arbitrary triangle mesh (no texture coordinates), vertices and triangles as given
/// (a non-manifold mesh is written as it is).
void write_mesh(const std::string& path, const std::vector<Vec3>& positions,
                const std::vector<Tri>& triangles, const ExportOptions& options = {});

/// A per-bubble scalar for write_bubbles: values[b] belongs to bubble b.
struct BubbleScalar {
  std::string name;  ///< PLY property name: a letter or '_', then letters, digits or '_'
  std::vector<double> values;
};

/// A per-vertex scalar for write_bubbles (a point array interpolated at the vertices,
/// flow/point_arrays.h): one value per vertex of all bubbles in order, bubble b's vertices after
/// bubble b-1's; NaN allowed (no data there).
struct VertexScalar {
  std::string name;  ///< PLY property name, as BubbleScalar::name
  std::vector<double> values;
};

/// Many bubble surfaces for one PLY file (MeshLab), every vertex tagged with its bubble.
struct BubbleMeshes {
  /// Positions of each bubble (not null), each indexed like a level of the topology (the
  /// finest for a geometry::Surface); bubbles may be at different levels.
  std::vector<const std::vector<Vec3>*> positions;
  /// Empty, or one entry per bubble: its own triangles and texture coordinates (an adaptive
  /// geometry::Surface: surface_triangles, surface_tex_coords; both non-null), or null for the
  /// topology level its positions match.
  std::vector<const std::vector<Tri>*> triangles;
  std::vector<const std::vector<std::array<Vec2, 3>>*> tex_coords;
  /// One id per bubble, written as the PLY vertex property `int bubble_id` (so within int32).
  std::vector<std::int64_t> ids;
  /// Written as PLY vertex properties `float <name>`, each vertex taking its bubble's value
  /// (NaN allowed, e.g. a speed with no valid sample).
  std::vector<BubbleScalar> scalars;
  /// Written as PLY vertex properties `float <name>` after `scalars`, each vertex its own value.
  std::vector<VertexScalar> vertex_scalars;
  /// Name of the scalar (per bubble or per vertex) that colours the vertices through the
  /// options' colour map and range; a bubble scalar must then not be NaN, a NaN vertex value is
  /// mid grey (flow::colour_of: no data); empty: no colours.
  std::string colour_by;
};

/// Writes all bubbles to one mesh file: .ply with the standard vertex properties MeshLab reads
/// (x y z, nx ny nz, red green blue) and then `int bubble_id` and one `float` per scalar and per
/// vertex scalar; faces
/// as `list uchar int vertex_indices` and, with tex_coords, `list uchar float texcoord`.
/// Bubble b's vertices follow bubble b-1's; every bubble is one closed surface. .off gets the
/// same mesh without the bubble properties (OFF cannot hold them). options.scalar must be empty (use colour_by). Atomic;
/// throws IoError naming the file on failure and InvalidInput for bad arguments (sizes, null
/// positions, no matching level, bad or duplicate or reserved property names, ids outside
/// int32, an unknown colour_by).
void write_bubbles(const std::string& path, const geometry::SurfaceTopology& topology,
                   const BubbleMeshes& bubbles, const ExportOptions& options = {});

struct MeshData {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  std::vector<Vec3> colours;  ///< empty if the file had none, else RGB in [0,1]
  std::vector<Vec3> normals;  ///< empty if the file had none
};
/// Reads OFF, PLY, OBJ or STL. The triangles index the file's vertices also where the mesh is
/// non-manifold (OpenMesh's reader gives such faces copies of their vertices; they are mapped
/// back), so a caller can see and name non-manifold edges and vertices. Throws IoError naming the
/// file when it cannot be read, is not a mesh, is empty or has non-triangle faces.
MeshData read_mesh(const std::string& path);

}  // namespace bubbles::io
