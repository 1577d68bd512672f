#pragma once
// The files of a run (docs/architecture.md, "One path"): per output step the bubbles as PLY / OFF
// (io/mesh_io.h) and .vtp listed in bubbles.pvd (io/vtk_xml.h), summary.csv and events.jsonl
// (grown in place, time linear in the run), the spline reference of Fig. 1-2, and at the end the
// traces. Every file goes through the run's RunDirectory, so the manifest lists it before it
// exists and the next run removes it. `bubbles run` and the Python module's run_scene(output=)
// write through this one writer, by io/run_series.h's loop; the ParaView filter hands its
// bubbles to ParaView, whose writers write them.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flow/point_arrays.h"
#include "flow/recording.h"
#include "flow/simulation.h"
#include "geometry/surface.h"
#include "io/atomic_file.h"
#include "io/point_arrays.h"
#include "io/run_directory.h"
#include "io/scene.h"
#include "io/vtk_xml.h"

namespace bubbles::io {

/// `<stem>_<step>.<ext>` with the step zero-padded to `digits` (at least 5).
std::string step_file_name(const std::string& stem, int step, const std::string& ext, int digits);
/// Digits of the zero padding that every step of a run of `steps` steps fits (at least 5).
int step_digits(int steps);
/// One life-cycle event as the JSON object of events.jsonl (one line, with its newline).
std::string event_json(const flow::Simulation& sim, const flow::Event& e);

/// What write_step() saw that the caller may want to report.
struct StepReport {
  int surface_warnings = 0;  ///< live bubbles without a valid surface (status must_break)
  std::vector<std::int64_t> newly_unfairable;  ///< of those, bubbles for the first time
};

/// Writes one run's files. Stateful: the series' .pvd, the summary and the events so far.
/// Not thread-safe.
class SeriesWriter {
 public:
  /// Starts the series in `dir` for `scene` (its output, surface and colour sections) of
  /// `total_steps` steps: creates summary.csv, events.jsonl and (with .vtp output) bubbles.pvd.
  /// `arrays` are the field's point arrays (flow::SceneObjects::point_arrays) that colour.array
  /// and output.point_arrays name: each step's surfaces carry them per vertex, interpolated there
  /// (io/point_arrays.h). Throws IoError naming the file, and InvalidInput when the scene asks
  /// for a point array `arrays` lacks (naming the key and the arrays there are).
  SeriesWriter(RunDirectory& dir, const Scene& scene, int total_steps,
               std::shared_ptr<const flow::PointArrays> arrays = nullptr);
  /// Builds the live bubbles' surfaces and writes the step's files, then appends the summary
  /// row and the new events: the life-cycle events, then a "surface_warning" line for each
  /// bubble whose surface could not be built for the first time (StepReport::newly_unfairable).
  /// Throws IoError (naming the file and the reason) or InvalidInput (a non-finite position); a
  /// step whose bubble files cannot all be written leaves none of them (those already written are
  /// removed) and is not added to the .pvd.
  StepReport write_step(const flow::Simulation& sim);
  /// The corner traces the scene asks for (streamlines, ribbons, tubes) of every bubble of
  /// `sim`, from the steps `recording` holds (flow/recording.h). Throws like write_step.
  void write_traces(const flow::Simulation& sim, const flow::Recording& recording);
  /// Spline reference counts at the last output step (output.spline_reference).
  int spline_outside() const { return spline_outside_; }
  int spline_vertices() const { return spline_vertices_; }

 private:
  void fit_for_float32(const flow::Simulation& sim, int step);
  void write_spline(const flow::Simulation& sim, int step);
  void write_logs(const flow::Simulation& sim, const StepReport& report);
  std::string step_file(const char* stem, int step, const char* ext);

  RunDirectory& dir_;
  const Scene& scene_;
  int digits_;
  // Before the files below, so that a scene asking for arrays there are not creates none.
  std::shared_ptr<const flow::PointArrays> arrays_;
  PointArraySelection selection_;
  std::optional<PvdSeries> pvd_;
  GrowingFile summary_, events_;
  std::size_t events_written_ = 0;
  std::vector<geometry::Surface> surfaces_;
  geometry::SurfaceWorkspace float32_work_;  ///< rebuilding bubbles for float32 files
  std::vector<double> surface_volumes_;      ///< of surfaces_, this step
  BubblePolyDataBuilder vtp_;
  std::vector<std::uint8_t> warned_;
  std::vector<std::vector<double>> vertex_values_;  ///< per written array, this step's vertices
  std::optional<GrowingFile> spline_csv_;
  int spline_outside_ = 0, spline_vertices_ = 0;
};

}  // namespace bubbles::io
