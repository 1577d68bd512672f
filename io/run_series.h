#pragma once
// The one loop from a scene's simulation to its files (docs/architecture.md, "One path"): step,
// record when traces are asked for, write every output.every steps, the last step and the step a
// population dies out, then the traces. `bubbles run` and the Python module's run_scene(output=)
// both run it; they differ only in how they report progress and stop.
#include <cstddef>
#include <functional>
#include <memory>

#include "flow/point_arrays.h"
#include "flow/simulation.h"
#include "io/run_directory.h"
#include "io/scene.h"

namespace bubbles::io {

/// What a caller sees of a run in progress. Every member may be empty.
struct RunHooks {
  /// Asked before each step and again before its files are written: true stops the run there
  /// (the files written so far stay complete; no traces are written).
  std::function<bool()> stop;
  /// After step `step` (0 for the initial population) with `alive` bubbles.
  std::function<void(int step, std::size_t alive)> progress;
};

/// How a run ended.
struct RunResult {
  int steps_done = 0;          ///< the simulation's step index at the end
  bool extinct = false;        ///< no bubble was left (the run stopped at that step)
  bool stopped = false;        ///< RunHooks::stop ended it
  std::size_t unfairable = 0;  ///< bubbles that lost their valid surface at some step
  /// Spline reference counts at the last output step (output.spline_reference; 0 when stopped).
  int spline_outside = 0, spline_vertices = 0;
};

/// Runs `sim` (built from `scene`, at step 0) for scene.steps steps into `dir`: the files of
/// io::SeriesWriter with `arrays` (the scene objects' point arrays, or null). Throws what
/// SeriesWriter and Simulation::step throw (IoError naming the file, InvalidInput); the files
/// written before a throw are complete. Not thread-safe (one run per directory and simulation).
RunResult run_series(flow::Simulation& sim, RunDirectory& dir, const Scene& scene,
                     std::shared_ptr<const flow::PointArrays> arrays, const RunHooks& hooks = {});

}  // namespace bubbles::io
