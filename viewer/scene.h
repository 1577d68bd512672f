#pragma once
// What the viewer shows and re-runs: a built scene (field, options, obstacles and named seed
// cells) with display defaults. The CLI builds one from a scene file (apps/view_scene.h); tests
// build one in code. The viewer owns its copy, so seeds and options can be edited and the run
// restarted.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flow/recording.h"
#include "flow/scene_objects.h"
#include "flow/simulation.h"
#include "geometry/surface.h"
#include "viewer/frame.h"
#include "viewer/run_output.h"

namespace bubbles::viewer {

/// A scene as the viewer shows it: the built scene (flow/scene_objects.h, the same objects that
/// `bubbles run` simulates) with display defaults. The viewer edits its own copy's seeds and
/// options and restarts the run.
struct ViewerScene {
  std::string name = "scene";
  flow::SceneObjects objects;  ///< field (required), obstacles, seeds, steps, options
  FrameOptions display;        ///< colour scalar, map, range, traces
  bool texture = false;  ///< the checker texture on at start (or'ed into RenderOptions::texture)
  /// The box drawn as the domain; when unset, the field's bounds if they are finite.
  std::optional<flow::Bounds> domain;
  /// Optional: writes the (edited) scene back to a file; the window's "Save" calls it.
  std::function<void(const ViewerScene& scene, const std::string& path)> save;
  std::string save_path;  ///< where "Save" writes (empty: the button is hidden)
  /// Set when the scene is a run's output shown without simulating (viewer/run_output.h): its
  /// written steps, read back; steps 0..size-1 of the window are they, in order, and
  /// `objects` only supplies walls, obstacles and the domain (its field may be null).
  std::shared_ptr<const std::vector<OutputBubbles>> output_steps;
  std::shared_ptr<const RunOutput> output;
};

/// Yields the scene to show; called again by the window's "Reload".
using SceneLoader = std::function<ViewerScene()>;

/// The domain box to draw (scene.domain, else the field's finite bounds), or an empty Box.
Box domain_box(const ViewerScene& scene);

/// The grid walls of the scene's field (flow::extract_wall_mesh of a grid or multi-block field)
/// as a flat-shaded kWallColour mesh, or null when the field is not a grid or has no walls.
std::shared_ptr<const Mesh> wall_mesh(const ViewerScene& scene);

/// A run kept step by step: the simulation (flow::make_simulation of the scene's objects) and
/// the recording of every step reached, so that any earlier step can be shown again and traces
/// drawn up to it without re-simulating. Throws what flow::make_simulation throws.
class Run {
 public:
  explicit Run(const ViewerScene& scene);
  /// Steps the simulation until recorded step `step` exists.
  void advance_to(int step);
  int steps_done() const { return recording_.size() - 1; }
  const flow::Recording& recording() const { return recording_; }
  const flow::Simulation& simulation() const { return *sim_; }

 private:
  std::unique_ptr<flow::Simulation> sim_;
  flow::Recording recording_;
};

}  // namespace bubbles::viewer
