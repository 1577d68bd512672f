#pragma once
// What one picture shows, as flat CPU arrays ready for OpenGL: the bubbles of one step in one
// vertex buffer (positions, normals, colour-mapped scalar, checker texture coordinates), the
// cells' edges (framed mode), obstacles, the domain box, traces and the colour bar's range.
// Built without OpenGL, so it is testable and the cost of building it can be measured apart.
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flow/colour.h"
#include "flow/point_arrays.h"
#include "flow/recording.h"
#include "geometry/surface.h"
#include "viewer/camera.h"

namespace bubbles::viewer {

/// The colour scalar (flow/colour.h): one enum for scenes, runs and the viewer.
using flow::ColourScalar;
using flow::parse_colour_scalar;
using flow::to_string;

/// Which surface stands for a bubble. `spline` is the bicubic B-spline (Catmull-Clark limit)
/// surface through the same 8 corners (geometry/spline_bubble.h), the paper's Fig. 1 reference:
/// it is not kept in the cell, so a concave cell shows it leaving the cell - its vertices outside
/// the cell (exact, geometry::verify_surface) are drawn in kOutsideColour, and framed mode draws
/// the cell's edges over it. It is sampled at spline depth `depth + 1` (48 * 4^depth triangles, as
/// many as the bubble), carries no texture chart (uv 0: the checker shows one colour) and is
/// built from scratch per bubble and frame: a reference display, not a hot path.
enum class SurfaceKind : std::uint8_t { bubble, spline };
const char* to_string(SurfaceKind k);
/// The colour of spline vertices outside their cell (pure red, as in the spline PLY files).
inline constexpr float kOutsideColour[3] = {1.0f, 0.0f, 0.0f};

struct FrameOptions {
  ColourScalar scalar = ColourScalar::relative_volume;
  std::string colour_map = "viridis";  ///< flow::colour_map name
  /// Colour range; a NaN end is taken from the bubbles of every recorded step of the recording
  /// (one range for the whole run, so that a colour means the same in every frame), or with
  /// `range_per_step` from the drawn step's bubbles only (flow::colour_range: a range of one
  /// value v is widened to v -/+ max(0.05 |v|, 1e-9), so v sits in the middle of the bar).
  double scalar_min = NAN, scalar_max = NAN;
  bool range_per_step = false;
  bool streamlines = false;  ///< corner paths of every drawn bubble up to the step
  bool ribbons = false;      ///< the ribbon of hex edge `ribbon_edge`
  bool tubes = false;        ///< the tube of hex face `tube_face`
  int ribbon_edge = 0;       ///< 0..11, geometry::kHexEdges
  int tube_face = 5;         ///< 0..5, geometry::kHexFaces
  int max_traced = 64;       ///< traces for at most this many bubbles (lowest ids)
  /// Multi-resolution: bubbles (by id) drawn at their own depth instead of the surface
  /// options' (0..geometry::kMaxDepth; each costs 48 * 4^d triangles).
  std::map<std::int64_t, int> bubble_depth;
  SurfaceKind surface_kind = SurfaceKind::bubble;  ///< the surface drawn for each bubble
  /// Colour each vertex by this point array of the field's dataset instead of its bubble's
  /// `scalar` (docs/scenes.md, colour.array): the array of `point_arrays` named so, interpolated
  /// at the drawn surfaces' vertices (flow::PointArrays::sample_surfaces), a NaN value (no data
  /// there) mid grey as flow::colour_of gives. Range as for `scalar` (scalar_min, scalar_max,
  /// range_per_step) over the vertex values: by default of every recorded step's surfaces, built
  /// as the drawn ones are; the bar's title is the name. Traces keep `scalar` and their own
  /// range. Empty (the default): colour by `scalar`.
  std::string colour_array;
  /// The field's point arrays (flow::SceneObjects::point_arrays) that `colour_array` names.
  std::shared_ptr<const flow::PointArrays> point_arrays;
};

/// Interleaved mesh vertex (44 bytes).
struct MeshVertex {
  float position[3];
  float normal[3];
  float colour[3];
  float uv[2];
};
struct LineVertex {
  float position[3];
  float colour[3];
};

struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles
  void clear() {
    vertices.clear();
    indices.clear();
  }
};
/// GL_LINES: vertices 2i and 2i + 1 are one segment.
struct Lines {
  std::vector<LineVertex> vertices;
};

struct Frame {
  int step = 0;
  double time = 0;
  int depth = 0;
  SurfaceKind surface_kind = SurfaceKind::bubble;  ///< what `bubbles` holds
  /// All bubbles in one buffer; bubble b's triangles are indices [first_index[b],
  /// first_index[b+1]).
  Mesh bubbles;
  std::vector<flow::RecordedBubble> drawn_bubbles;  ///< in buffer order
  std::vector<std::uint32_t> first_index;           ///< drawn_bubbles.size() + 1 entries
  /// Ids whose surface is the unfaired control mesh (flow/bubble_surface.h: not star-shaped,
  /// degenerate or inverted); they are drawn all the same.
  std::vector<std::int64_t> must_break;
  /// Spline display: ids whose spline has a vertex outside the cell, and how many in all.
  std::vector<std::int64_t> leaves_cell;
  int vertices_outside = 0;
  Lines cell_edges;  ///< the 12 hex edges of every bubble
  Lines domain;      ///< the domain box's 12 edges
  Lines streamlines;
  Mesh obstacles;  ///< grey, flat-shaded per triangle
  /// The field's grid walls (wall_mesh in viewer/scene.h), shared between frames: they do not
  /// change over a run. Null when the field has none; not set by FrameBuilder::build.
  std::shared_ptr<const Mesh> walls;
  Mesh ribbons, tubes;
  ColourScalar scalar = ColourScalar::relative_volume;
  /// The point array that coloured the vertices (FrameOptions::colour_array; the bar's title),
  /// or empty: `scalar` coloured each bubble.
  std::string colour_array;
  std::string colour_map = "viridis";
  double scalar_min = 0, scalar_max = 1;  ///< the colour bar's range
  /// Traces are coloured on their own range: the values along the traces drawn (the same rule).
  bool has_traces = false;
  double trace_min = 0, trace_max = 1;
  Box bounds;         ///< of everything FrameBuilder built (not the walls)
  Box bubble_bounds;  ///< of the drawn bubbles' cells only
};

/// A flat-shaded mesh of one colour (obstacles, grid walls): every triangle its own 3 vertices
/// with the triangle's normal; triangles of zero area are left out.
Mesh flat_mesh(const std::vector<Vec3>& positions, const std::vector<geometry::Tri>& triangles,
               const Vec3& colour);
/// The grey of obstacles and the (warmer) grey of grid walls.
inline const Vec3 kObstacleColour(0.62, 0.62, 0.62);
inline const Vec3 kWallColour(0.72, 0.68, 0.62);

/// The colour of `value` on the frame's bar (flow::colour_map over [scalar_min, scalar_max]).
Vec3 frame_colour(const Frame& frame, double value);
/// The scalar of a bubble that FrameOptions::scalar names.
double bubble_scalar(const flow::RecordedBubble& b, ColourScalar s);

/// Builds frames; keeps per-thread surface workspaces, the per-depth vertex layout, the sampled
/// vertex values and the point-array ranges between calls, so that a warm builder allocates only
/// to grow. Not thread-safe: one builder per thread.
class FrameBuilder {
 public:
  FrameBuilder();
  ~FrameBuilder();
  FrameBuilder(const FrameBuilder&) = delete;
  FrameBuilder& operator=(const FrameBuilder&) = delete;

  /// The frame of recorded step `step` of `recording` (InvalidInput when it has no such step;
  /// the earlier steps feed the traces, and with options.colour_array the run's range). With
  /// options.colour_array, InvalidInput when options.point_arrays is null or lacks the array
  /// (naming it and the arrays there are); the run's range is kept per recorded step (keyed by
  /// the step's bubbles, the arrays and the surface options), so each step's surfaces are built
  /// and sampled for it once, not per frame. Surfaces are built with `surface` (its observer is
  /// ignored) in parallel over bubbles
  /// - or, with options.surface_kind == spline, the spline bubbles of depth surface.depth + 1;
  /// `obstacles` and `domain` are added as they are. Deterministic: same inputs, same arrays.
  void build(const flow::Recording& recording, int step,
             const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
             const Box& domain, const geometry::SurfaceOptions& surface,
             const FrameOptions& options, Frame& out);

  /// The surfaces of the last build, in Frame::drawn_bubbles order (for benchmarks); empty after a
  /// spline build.
  const std::vector<geometry::Surface>& surfaces() const;
  /// Only the vertex-buffer part of build(): bubble vertices, indices and cell edges of
  /// `bubbles` from surfaces already built (surfaces()[i] for bubbles[i]) - measured apart.
  /// Colours come from out's colour fields: each bubble's scalar, or with `vertex_values` (one
  /// value per surface vertex, surface after surface, as PointArrays::sample_surfaces gives)
  /// each vertex's value. InvalidInput when there are fewer surfaces or values than needed.
  void fill_bubbles(const std::vector<flow::RecordedBubble>& bubbles, int depth,
                    const std::vector<geometry::Surface>& surfaces, Frame& out,
                    const std::vector<double>* vertex_values = nullptr);

 private:
  // FrameOptions::colour_array: samples the drawn surfaces, sets out's range, returns the values.
  const std::vector<double>& colour_by_array(const flow::Recording& recording, int step,
                                             const geometry::SurfaceOptions& surface,
                                             const FrameOptions& options, Frame& out);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The drawn bubble hit first by the ray (origin, unit direction): its index in
/// frame.drawn_bubbles, or -1 when the ray misses every bubble triangle. `distance` (optional)
/// receives the ray parameter of the hit.
int pick_bubble(const Frame& frame, const Vec3& origin, const Vec3& direction,
                double* distance = nullptr);

/// The bounds of every recorded step's cells (for a camera that stays put over a whole run).
Box recording_bounds(const flow::Recording& recording);

}  // namespace bubbles::viewer
