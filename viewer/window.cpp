// The interactive window. GLFW owns the window and input, Dear ImGui the panels (its GLFW and
// OpenGL 3 back ends come with Debian's libimgui-dev; the panels are drawn in
// viewer/window_panels.cpp), Renderer the 3D view. Here: the input callbacks, the script and the
// event loop.
#include "viewer/window.h"

#include <epoxy/gl.h>
// epoxy must come before GLFW, which then includes no GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "geometry/exceptions.h"
#include "viewer/overlay.h"
#include "viewer/playback.h"
#include "viewer/script.h"
#include "viewer/window_state.h"

namespace bubbles::viewer {
namespace {

using namespace window_detail;

Viewer* viewer_of(GLFWwindow* w) {
  return static_cast<Viewer*>(glfwGetWindowUserPointer(w));
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
  Viewer& v = *viewer_of(w);
  std::string name;
  switch (key) {
    case GLFW_KEY_RIGHT:
      name = "right";
      break;
    case GLFW_KEY_LEFT:
      name = "left";
      break;
    case GLFW_KEY_SPACE:
      name = "space";
      break;
    case GLFW_KEY_HOME:
      name = "home";
      break;
    case GLFW_KEY_END:
      name = "end";
      break;
    case GLFW_KEY_ESCAPE:
      name = "escape";
      break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      name = "+";
      break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      name = "-";
      break;
    default:
      if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
        name = std::string(1, char('a' + key - GLFW_KEY_A));
  }
  if (name.empty()) return;
  try {
    v.key(name);
  } catch (const InvalidInput&) {
    // an unbound key does nothing interactively
  }
}

void on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
  Viewer& v = *viewer_of(w);
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  if (action == GLFW_PRESS) {
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
    const bool pan = button == GLFW_MOUSE_BUTTON_RIGHT ||
                     (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_SHIFT));
    v.left = button == GLFW_MOUSE_BUTTON_LEFT && !pan;
    v.right = pan;
    v.moved = false;
    v.press_x = v.last_x = x;
    v.press_y = v.last_y = y;
  } else if (action == GLFW_RELEASE) {
    if (v.left && !v.moved) {
      int ww = 0, wh = 0;
      glfwGetWindowSize(w, &ww, &wh);
      v.pick(x, y, ww, wh);
    }
    v.left = v.right = false;
  }
}

void on_cursor(GLFWwindow* w, double x, double y) {
  Viewer& v = *viewer_of(w);
  if (!v.left && !v.right) return;
  if (std::abs(x - v.press_x) + std::abs(y - v.press_y) > 3) v.moved = true;
  int ww = 0, wh = 0;
  glfwGetWindowSize(w, &ww, &wh);
  const double dx = x - v.last_x, dy = y - v.last_y;
  if (v.left) orbit(v.camera, -0.4 * dx, 0.4 * dy);
  if (v.right) pan(v.camera, dx / std::max(wh, 1), dy / std::max(wh, 1));
  v.last_x = x;
  v.last_y = y;
}

void on_scroll_viewer(GLFWwindow* w, double, double dy) {
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
  double x = 0, y = 0;
  int ww = 0, wh = 0;
  glfwGetCursorPos(w, &x, &y);
  glfwGetWindowSize(w, &ww, &wh);
  zoom_at(viewer_of(w)->camera, ww, wh, x, y, std::pow(1.1, dy));
}

// Advances the script by one frame's worth. Returns false when it has finished.
bool run_script(Viewer& v, int width, int height) {
  while (v.script_pos < v.script.size()) {
    if (v.script_wait > 0) {
      --v.script_wait;
      return true;
    }
    const ScriptCommand& c = v.script[v.script_pos];
    const bool needs_sync = c.verb == "sync" || c.verb == "screenshot";
    if (needs_sync) {
      // In sync when the worker has answered every request and the answer is on screen.
      const bool in_sync = v.playback->idle() && !v.playback->status().busy && v.shown &&
                           v.shown->shown == std::min(v.requested, v.shown->steps_done);
      if (!in_sync) {
        if (!v.syncing) {
          v.syncing = true;
          v.sync_start = Clock::now();
        } else if (Clock::now() - v.sync_start > std::chrono::seconds(300)) {
          std::cerr << "bubbles view: script: '" << c.verb << "' timed out after 300 s\n";
          v.script_error = 2;
          return false;
        }
        return true;
      }
      v.syncing = false;
    }
    ++v.script_pos;
    if (c.verb == "wait") {
      v.script_wait = c.count;
    } else if (c.verb == "key") {
      v.key(c.args[0]);
    } else if (c.verb == "step") {
      v.go_to(c.count);
    } else if (c.verb == "screenshot") {
      v.pending_screenshot = c.args[0];  // taken after the next 3D draw
      return true;
    } else if (c.verb == "click") {
      v.pick(c.numbers[0], c.numbers[1], width, height);
    } else if (c.verb == "move") {
      if (c.count >= static_cast<int>(v.scene.objects.seeds.size())) {
        std::cerr << "bubbles view: script: no seed " << c.count << "\n";
        v.script_error = 2;
        return false;
      }
      for (Vec3& p : v.scene.objects.seeds[static_cast<std::size_t>(c.count)].cell.corners) {
        p += Vec3(c.numbers[0], c.numbers[1], c.numbers[2]);
      }
      v.requested = 0;
      v.rerun();
    } else if (c.verb == "quit") {
      return false;
    }
    if (v.quit) return false;
  }
  return false;
}

}  // namespace

int run_window(ViewerScene scene, const WindowOptions& options) {
  Viewer v;
  v.script = parse_script(options.script);  // malformed scripts fail before a window opens
  v.scripted = !options.script.empty();
  if (!glfwInit()) throw Error("bubbles view: cannot initialise GLFW (no display? set DISPLAY)");
  struct Terminate {
    ~Terminate() { glfwTerminate(); }
  } terminate;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, options.samples > 1 ? options.samples : 0);
  const std::string title = "bubbles - " + scene.name;
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!window) throw Error("bubbles view: cannot open a window with an OpenGL 3.3 core context");
  struct Destroy {
    GLFWwindow* w;
    ~Destroy() { glfwDestroyWindow(w); }
  } destroy{window};
  glfwMakeContextCurrent(window);
  glfwSwapInterval(v.scripted ? 0 : 1);
  glfwSetWindowUserPointer(window, &v);
  // Our callbacks first: ImGui's back end chains to them.
  glfwSetKeyCallback(window, on_key);
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetScrollCallback(window, on_scroll_viewer);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  struct ImGuiShutdown {
    ~ImGuiShutdown() {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
    }
  } imgui_shutdown;

  v.renderer = std::make_unique<Renderer>();
  v.render = options.render;
  v.surface = scene.objects.surface;
  v.display = scene.display;
  v.original_seeds = scene.objects.seeds;
  // The camera frames the seeds (the run is not known yet); `r` refits it to every cell of the
  // steps computed so far (window_state.h).
  Box bounds;
  for (const flow::SeedCell& s : scene.objects.seeds) {
    for (const Vec3& p : s.cell.corners) bounds.add(p);
  }
  if (scene.output_steps) {  // a run's output: every bubble it wrote
    for (const OutputBubbles& b : *scene.output_steps)
      for (const Vec3& p : b.positions) bounds.add(p);
  }
  if (bounds.empty()) bounds = domain_box(scene);
  v.aspect = double(options.width) / options.height;
  v.home_camera = options.camera
                      ? frame_box(bounds, v.aspect, (*options.camera)[0], (*options.camera)[1])
                      : frame_box(bounds, v.aspect);
  if (options.camera && (*options.camera)[2] > 0) v.home_camera.distance = (*options.camera)[2];
  v.fixed_distance = options.camera && (*options.camera)[2] > 0;
  {
    Box drawn = bounds;
    drawn.add(domain_box(scene));
    for (const auto& obstacle : scene.objects.obstacles) {
      drawn.add(obstacle->bounds().lo);
      drawn.add(obstacle->bounds().hi);
    }
    if (const auto walls = wall_mesh(scene)) {
      for (const MeshVertex& m : walls->vertices)
        drawn.add(Vec3(m.position[0], m.position[1], m.position[2]));
    }
    hold_in_depth(v.home_camera, drawn);
    v.drawn_bounds = drawn;
  }
  v.camera = v.home_camera;
  v.scene = std::move(scene);
  v.playback = std::make_unique<Playback>(v.scene);
  v.requested = 0;
  if (options.step > 0) v.go_to(options.step);

  auto last = Clock::now();
  while (!glfwWindowShouldClose(window) && !v.quit) {
    glfwPollEvents();
    if (auto p = v.playback->take()) {
      v.shown = std::move(p);
      v.renderer->upload(v.shown->frame);
    }
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    if (v.playing) {
      // Request the next step only once the current one is shown: play never outruns the worker.
      v.play_clock += dt;
      if (v.play_clock >= 1.0 / v.steps_per_second && v.playback->idle()) {
        v.play_clock = 0;
        if (v.requested < v.last_step()) {
          v.go_to(v.requested + 1);
        } else {
          v.playing = false;
        }
      }
    }
    int fbw = 0, fbh = 0, ww = 0, wh = 0;
    glfwGetFramebufferSize(window, &fbw, &fbh);
    glfwGetWindowSize(window, &ww, &wh);
    if (fbw > 0 && fbh > 0) v.aspect = double(fbw) / fbh;
    if (v.scripted) {
      try {
        if (!run_script(v, ww, wh)) v.quit = true;
      } catch (const std::exception& e) {
        std::cerr << "bubbles view: script: " << e.what() << "\n";
        v.script_error = 2;
        v.quit = true;
      }
    }
    if (fbw > 0 && fbh > 0) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      v.renderer->draw(v.camera, fbw, fbh, v.render);
      if (!v.pending_screenshot.empty()) {
        glReadBuffer(GL_BACK);
        try {
          // The 3D view with the overlay's text as in PNGs (the panels are not in it).
          Image shot = read_pixels(fbw, fbh);
          if (v.shown && (v.render.colour_bar || v.render.axes)) {
            draw_overlay_text(shot,
                              make_overlay(v.shown->frame, v.camera, fbw, fbh,
                                           v.render.colour_bar, v.render.axes),
                              text_scale(fbh));
          }
          write_png(v.pending_screenshot, shot);
          std::cout << "wrote " << v.pending_screenshot << " (step "
                    << (v.shown ? v.shown->frame.step : 0) << ")\n";
        } catch (const std::exception& e) {
          std::cerr << "bubbles view: screenshot: " << e.what() << "\n";
          v.script_error = 2;
          v.quit = true;
        }
        v.pending_screenshot.clear();
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      panels(v, fbw, fbh);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }
    glfwSwapBuffers(window);
  }
  v.playback.reset();  // join the worker before the GL objects go
  v.renderer.reset();
  return v.script_error;
}

}  // namespace bubbles::viewer
