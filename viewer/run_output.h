#pragma once
// A run's output directory shown without re-simulating: the steps `bubbles run` wrote
// (bubbles.pvd and its bubbles_NNNNN files, docs/architecture.md), each step's bubbles read back
// from its binary or ASCII PLY (positions, normals, bubble_id and the per-bubble scalars), as
// frames for the renderer. No OpenGL here.
#include <cstdint>
#include <string>
#include <vector>

#include "viewer/frame.h"

namespace bubbles::viewer {

/// One written step.
struct OutputStep {
  int step = 0;       ///< the simulation step (from the file name bubbles_NNNNN)
  double time = 0;    ///< from the .pvd (0 when the directory has no .pvd)
  std::string ply;    ///< the step's PLY file
};

/// The steps of a run's output, in step order.
struct RunOutput {
  std::string directory;
  std::vector<OutputStep> steps;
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
/// bubble_id, and per bubble its id, volume, relative volume (V/V0) and speed.
struct OutputBubbles {
  std::vector<Vec3> positions, normals;  ///< normals empty when the file has none
  std::vector<geometry::Tri> triangles;
  std::vector<std::int64_t> vertex_bubble;  ///< bubble id of each vertex
  std::vector<flow::RecordedBubble> bubbles;  ///< ascending id; cell = the surface's bounds
};

/// Reads a PLY written by `bubbles run` (binary little- or big-endian, or ASCII) that has vertex
/// properties x, y, z, bubble_id and the per-bubble `volume`, `relative_volume`, `speed` (other
/// properties are skipped). Throws IoError naming the file and what is wrong (not a PLY, a
/// property missing, truncated, an index out of range, a face that is not a triangle).
OutputBubbles read_output_bubbles(const std::string& ply);

/// The colour range rule over every written step (FrameOptions' NaN ends from all of them).
flow::ColourRange output_range(const std::vector<OutputBubbles>& steps, const FrameOptions& options);

/// A frame of one written step: its bubbles coloured by `options.scalar` on `range` (one colour
/// per bubble, as in the files), normals from the file (else area-weighted), no cell edges or
/// traces (the files hold the surfaces, not the cells); `domain` and `obstacles` as in
/// FrameBuilder::build.
void output_frame(const OutputStep& step, const OutputBubbles& bubbles, const FrameOptions& options,
                  const flow::ColourRange& range, const Box& domain,
                  const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
                  Frame& out);

}  // namespace bubbles::viewer
