#pragma once
// The interactive window: GLFW, OpenGL 3.3 core and Dear ImGui over the shared renderer.
// Mouse: left drag orbits, right drag (or shift + left) pans, the wheel zooms, a left click
// without drag picks a bubble. Keys as in script.h. Steps are computed by a background worker
// (playback.h); the window keeps drawing while it works.
#include <optional>
#include <string>

#include "viewer/camera.h"
#include "viewer/renderer.h"
#include "viewer/scene.h"

namespace bubbles::viewer {

struct WindowOptions {
  int width = 1280, height = 800;
  int step = 0;  ///< shown first
  /// az, el, dist (dist <= 0: fitted); unset: the default view fitted to the scene.
  std::optional<std::array<double, 3>> camera;
  std::string script;  ///< scripted input (script.h); empty: interactive
  RenderOptions render;
  int samples = 4;
};

/// Opens the window on `scene` and runs until it is closed (or the script ends). Returns 0, or 2
/// when the script failed (a screenshot could not be written, a sync timed out after 300 s); the
/// reason goes to stderr. Throws Error when no window or 3.3 context can be created (no display).
int run_window(ViewerScene scene, const WindowOptions& options);

}  // namespace bubbles::viewer
