#pragma once
// Internal to viewer/window*.cpp: the state of the interactive window, shared by the event loop
// and its callbacks (viewer/window.cpp) and the Dear ImGui panels (viewer/window_panels.cpp).
// Everything here runs on the window's (the UI) thread only; the background worker is reached
// through Playback.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "viewer/camera.h"
#include "viewer/frame.h"
#include "viewer/playback.h"
#include "viewer/renderer.h"
#include "viewer/scene.h"
#include "viewer/script.h"

namespace bubbles::viewer::window_detail {

using Clock = std::chrono::steady_clock;

struct Viewer {
  ViewerScene scene;  // as edited (seeds, options); re-run with restart
  std::vector<flow::SeedCell> original_seeds;
  std::unique_ptr<Playback> playback;
  std::unique_ptr<Renderer> renderer;
  std::shared_ptr<const Published> shown;  // the frame on screen
  Camera camera, home_camera;
  double aspect = 4.0 / 3.0;    // of the window, for refitting
  bool fixed_distance = false;  // --camera gave a distance: refits keep it
  Box drawn_bounds;             // domain, obstacles, walls and seeds: the near and far planes
  RenderOptions render;
  geometry::SurfaceOptions surface;
  FrameOptions display;
  int requested = 0;
  bool playing = false;
  float steps_per_second = 10;
  double play_clock = 0;
  std::int64_t picked = -1;
  int selected_seed = 0;
  int selected_corner = 0;
  bool quit = false;
  // Mouse.
  bool left = false, right = false, moved = false;
  double press_x = 0, press_y = 0, last_x = 0, last_y = 0;
  // Script.
  std::vector<ScriptCommand> script;
  std::size_t script_pos = 0;
  int script_wait = 0;
  Clock::time_point sync_start;
  bool syncing = false;
  std::string pending_screenshot;
  int script_error = 0;
  bool scripted = false;

  int last_step() const { return std::max(scene.objects.steps, shown ? shown->steps_done : 0); }

  void go_to(int step) {
    requested = std::clamp(step, 0, std::max(step, 0));
    playback->request_step(requested);
  }
  void redisplay() { playback->request_display(surface, display); }
  void rerun() {
    picked = -1;
    playback->restart(scene, requested);
  }
  // Back to the view that frames every cell of the steps computed so far (the seeds at first),
  // from the home camera's angles.
  void reset_camera() {
    if (shown && !shown->run_bounds.empty()) {
      Camera c = frame_box(shown->run_bounds, aspect, home_camera.azimuth, home_camera.elevation,
                           home_camera.fov);
      if (fixed_distance) c.distance = home_camera.distance;
      Box drawn = drawn_bounds;
      drawn.add(shown->run_bounds);
      hold_in_depth(c, drawn);
      home_camera = c;
    }
    camera = home_camera;
  }

  // One key, by name (the GLFW callback and the script share this). Throws InvalidInput for a
  // key that is not bound.
  void key(const std::string& k) {
    if (k == "n" || k == "right") {
      go_to(requested + 1);
    } else if (k == "b" || k == "left") {
      go_to(requested - 1);
    } else if (k == "p" || k == "space") {
      playing = !playing;
      play_clock = 0;
    } else if (k == "home") {
      go_to(0);
    } else if (k == "end") {
      go_to(scene.objects.steps);
    } else if (k == "r") {
      reset_camera();
    } else if (k == "t") {
      render.texture = !render.texture;
    } else if (k == "f") {
      render.framed = !render.framed;
    } else if (k == "o") {
      render.obstacles = !render.obstacles;
    } else if (k == "l") {
      display.streamlines = !display.streamlines;
      redisplay();
    } else if (k == "c") {
      // The next bubble scalar (from a point array: the first).
      display.scalar = display.colour_array.empty()
                           ? static_cast<ColourScalar>((static_cast<int>(display.scalar) + 1) % 3)
                           : ColourScalar::volume;
      display.colour_array.clear();
      redisplay();
    } else if (k == "+" || k == "plus") {
      surface.depth = std::min(surface.depth + 1, 5);
      redisplay();
    } else if (k == "-" || k == "minus") {
      surface.depth = std::max(surface.depth - 1, 0);
      redisplay();
    } else if (k == "s") {
      pending_screenshot = screenshot_name();  // taken after the next 3D draw
    } else if (k == "q" || k == "escape") {
      quit = true;
    } else {
      throw InvalidInput("key '" + k + "' is not bound (see bubbles view --help)");
    }
  }

  // "bubbles-<scene>-step<N>.png" in the working directory, "-1", "-2", ... added so that no
  // earlier screenshot is replaced.
  std::string screenshot_name() const {
    std::string name = scene.name;
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '-';
    const std::string stem =
        "bubbles-" + name + "-step" + std::to_string(shown ? shown->frame.step : 0);
    for (int i = 0;; ++i) {
      const std::string path = stem + (i ? "-" + std::to_string(i) : std::string()) + ".png";
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) return path;
    }
  }

  // A click at window pixel (x, y): pick the front bubble.
  void pick(double x, double y, int width, int height) {
    if (!shown) return;
    Vec3 o, d;
    pixel_ray(camera, width, height, x, y, o, d);
    const int b = pick_bubble(shown->frame, o, d);
    picked = b < 0 ? -1 : shown->frame.drawn_bubbles[static_cast<std::size_t>(b)].id;
  }
};

/// Draws the panels (Playback, Display, Seeds and run, Bubble and events) and the colour bar's
/// labels into the current ImGui frame; edits go straight to `v`'s state and requests. Needs an
/// ImGui frame begun (ImGui::NewFrame); throws nothing of its own. viewer/window_panels.cpp.
void panels(Viewer& v, int fb_width, int fb_height);

}  // namespace bubbles::viewer::window_detail
