#pragma once
// What the viewer shows and re-runs: a field, simulation options, obstacles and named seed cells,
// with display defaults. The CLI builds one from a scene file (io/scene); tests build one in
// code. The viewer owns its copy, so seeds and options can be edited and the run restarted.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flow/simulation.h"
#include "geometry/surface.h"
#include "viewer/frame.h"

namespace bubbles::viewer {

struct SeedSpec {
  std::string name;
  geometry::HexCell cell;
};

struct ViewerScene {
  std::string name = "scene";
  std::shared_ptr<const flow::VectorField> field;  ///< required
  flow::SimulationOptions simulation;
  std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles;
  std::vector<SeedSpec> seeds;  ///< all added at step 0, in order
  int steps = 100;              ///< the run's length: --frames renders 0..steps, the slider's end
  geometry::SurfaceOptions surface;  ///< depth and fairing of the drawn bubbles
  FrameOptions display;              ///< colour scalar, map, range, traces
  bool texture = false;  ///< the checker texture on at start (or'ed into RenderOptions::texture)
  /// The box drawn as the domain; when unset, the field's bounds if they are finite.
  std::optional<flow::Bounds> domain;
  /// Optional: writes the (edited) scene back to a file; the window's "Save" calls it.
  std::function<void(const ViewerScene& scene, const std::string& path)> save;
  std::string save_path;  ///< where "Save" writes (empty: the button is hidden)
};

/// Yields the scene to show; called again by the window's "Reload".
using SceneLoader = std::function<ViewerScene()>;

/// A fresh simulation of the scene at step 0: obstacles added, then the seeds in order. Throws
/// InvalidInput when the scene has no field or a seed is rejected (the message names the seed).
std::unique_ptr<flow::Simulation> make_simulation(const ViewerScene& scene);

/// The domain box to draw (scene.domain, else the field's finite bounds), or an empty Box.
Box domain_box(const ViewerScene& scene);

/// A run kept step by step: the simulation and the snapshot of every step reached, so that any
/// earlier step can be shown again and traces drawn up to it without re-simulating.
class Run {
 public:
  explicit Run(const ViewerScene& scene);
  /// Steps the simulation until snapshot `step` exists.
  void advance_to(int step);
  int steps_done() const { return static_cast<int>(snapshots_.size()) - 1; }
  const Snapshot& snapshot(int step) const { return snapshots_.at(step); }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  const flow::Simulation& simulation() const { return *sim_; }

 private:
  std::unique_ptr<flow::Simulation> sim_;
  std::vector<Snapshot> snapshots_;
};

}  // namespace bubbles::viewer
