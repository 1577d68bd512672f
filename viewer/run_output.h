#pragma once
// A run's output directory shown without re-simulating: the steps `bubbles run` wrote
// (bubbles.pvd and its bubbles_NNNNN files, docs/architecture.md), each step's bubbles read back
// from its binary or ASCII PLY (positions, normals, bubble_id and the per-bubble scalars), as
// frames for the renderer. No OpenGL here.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "viewer/frame.h"

namespace bubbles::viewer {

/// One written step.
struct OutputStep {
  int step = 0;     ///< the simulation step (from the file name bubbles_NNNNN)
  double time = 0;  ///< from the .pvd (0 when the directory has no .pvd)
  std::string ply;  ///< the step's PLY file
};

/// The steps of a run's output, in step order.
struct RunOutput {
  std::string directory;
  std::vector<OutputStep> steps;
  /// The point array the run coloured its vertices by (the scene's colour.array): the active
  /// scalars (`<PointData Scalars="...">`) of the first step's .vtp, which `bubbles run` sets
  /// only then (io/series_writer.cpp). Empty when the run coloured by a bubble scalar or wrote no
  /// .vtp (then `--array NAME` names it).
  std::string colour_array;
  /// The index of simulation step `step` in `steps`; throws InvalidInput naming the last step
  /// written when it is past the end, and the steps written around it when it was not written.
  std::size_t index_of(int step) const;
};

/// True when `path` is a directory holding bubbles.pvd or bubbles_NNNNN.ply files, or a .pvd
/// file: what open_run_output reads (a scene file is neither).
bool is_run_output(const std::string& path);

/// The steps of the run output at `path` (a directory, or its .pvd): the .pvd's entries (their
/// .vtp names with .ply instead) when there is one, else every bubbles_NNNNN.ply. Throws IoError
/// naming the path when it has no steps, or naming the .pvd entry whose PLY is missing (a run
/// whose scene wrote no "ply" format).
RunOutput open_run_output(const std::string& path);

/// The bubbles of one written step as read back from its PLY: the mesh with its per-vertex
/// bubble_id, and per bubble its id, volume, relative volume (V/V0) and speed; optionally one
/// point array's value at every vertex.
struct OutputBubbles {
  std::vector<Vec3> positions, normals;  ///< normals empty when the file has none
  std::vector<geometry::Tri> triangles;
  std::vector<std::int64_t> vertex_bubble;    ///< bubble id of each vertex
  std::vector<flow::RecordedBubble> bubbles;  ///< ascending id; cell = the surface's bounds
  std::string vertex_array;                   ///< the point array read (empty: none)
  std::vector<double> vertex_values;          ///< its value at each vertex (NaN: no data there)
};

/// Reads a PLY written by `bubbles run` (binary little- or big-endian, or ASCII) that has vertex
/// properties x, y, z, bubble_id and the per-bubble `volume`, `relative_volume`, `speed` (other
/// properties are skipped). With `array` (a point array written per vertex by a run whose scene
/// named it, docs/scenes.md colour.array and output.point_arrays), also that array's values:
/// the vertex property of that name, else of its PLY name (io::ply_property_name, as the run
/// wrote it). Throws IoError naming the file and what is wrong (not a PLY, a property missing -
/// for `array` listing the vertex properties the file has -, truncated, an index out of range, a
/// face that is not a triangle).
OutputBubbles read_output_bubbles(const std::string& ply, const std::string& array = "");

/// The active scalars of a .vtp file (the `Scalars` attribute of its PointData), or "" when it
/// has none. Reads the file's head only. Throws IoError when it cannot be read.
std::string vtp_active_scalars(const std::string& vtp);

/// The finite min and max of the values that colour `bubbles` under `options` (its vertex
/// values with options.colour_array, else its bubbles' scalar): {INFINITY, -INFINITY} when there
/// is none. InvalidInput as output_frame.
std::pair<double, double> output_values(const OutputBubbles& bubbles, const FrameOptions& options);
/// output_values over every step: the extremes of them all.
std::pair<double, double> output_values_of(const std::vector<OutputBubbles>& steps,
                                           const FrameOptions& options);
/// The colour range rule (flow::colour_range) on observed ends under `options`.
flow::ColourRange output_colour_range(double lo, double hi, const FrameOptions& options);

/// The colour range rule over every written step (FrameOptions' NaN ends from all of them): of
/// the bubbles' scalar, or with options.colour_array of the steps' vertex values.
flow::ColourRange output_range(const std::vector<OutputBubbles>& steps,
                               const FrameOptions& options);

/// A frame of one written step: its bubbles coloured by `options.scalar` on `range` (one colour
/// per bubble, as in the files), or with options.colour_array each vertex by its value
/// (InvalidInput when `bubbles` were read without that array), normals from the file (else
/// area-weighted), no cell edges or traces (the files hold the surfaces, not the cells); `domain`
/// and `obstacles` as in FrameBuilder::build.
void output_frame(const OutputStep& step, const OutputBubbles& bubbles, const FrameOptions& options,
                  const flow::ColourRange& range, const Box& domain,
                  const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
                  Frame& out);

}  // namespace bubbles::viewer
