#include "io/run_series.h"

#include "flow/recording.h"
#include "io/series_writer.h"

namespace bubbles::io {

RunResult run_series(flow::Simulation& sim, RunDirectory& dir, const Scene& scene,
                     std::shared_ptr<const flow::PointArrays> arrays, const RunHooks& hooks) {
  SeriesWriter writer(dir, scene, scene.steps, std::move(arrays));
  RunResult result;
  // Traces need every step's corners; nothing else does, so only a run with traces records.
  flow::Recording recording;
  const bool record = scene.output.traces();
  if (record) recording.record(sim);
  auto stop = [&] { return result.stopped = hooks.stop && hooks.stop(); };
  auto write_step = [&] { result.unfairable += writer.write_step(sim).newly_unfairable.size(); };
  write_step();
  if (hooks.progress) hooks.progress(0, sim.alive().size());
  result.extinct = sim.alive().empty();
  for (int s = 1; s <= scene.steps && !result.extinct; ++s) {
    if (stop()) break;
    sim.step();
    if (record) recording.record(sim);
    if (stop()) break;  // the step's files are not started: none is half-written
    result.extinct = sim.alive().empty();
    if (s % scene.output.every == 0 || s == scene.steps || result.extinct) write_step();
    if (hooks.progress) hooks.progress(s, sim.alive().size());
  }
  result.steps_done = sim.step_index();
  if (result.stopped) return result;
  writer.write_traces(sim, recording);
  result.spline_outside = writer.spline_outside();
  result.spline_vertices = writer.spline_vertices();
  return result;
}

}  // namespace bubbles::io
