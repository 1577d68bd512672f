// The interactive window. GLFW owns the window and input, Dear ImGui the panels (its GLFW and
// OpenGL 3 back ends come with Debian's libimgui-dev), Renderer the 3D view.
#include "viewer/window.h"

#include <epoxy/gl.h>
// epoxy must come before GLFW, which then includes no GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "viewer/playback.h"
#include "viewer/script.h"

namespace bubbles::viewer {
namespace {

using Clock = std::chrono::steady_clock;

struct Viewer {
  ViewerScene scene;  // as edited (seeds, options); re-run with restart
  std::vector<flow::SeedCell> original_seeds;
  std::unique_ptr<Playback> playback;
  std::unique_ptr<Renderer> renderer;
  std::shared_ptr<const Published> shown;  // the frame on screen
  Camera camera, home_camera;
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
  void reset_camera() { camera = home_camera; }

  // One key, by name (the GLFW callback and the script share this).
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
      display.scalar = static_cast<ColourScalar>((static_cast<int>(display.scalar) + 1) % 3);
      redisplay();
    } else if (k == "+" || k == "plus") {
      surface.depth = std::min(surface.depth + 1, 5);
      redisplay();
    } else if (k == "-" || k == "minus") {
      surface.depth = std::max(surface.depth - 1, 0);
      redisplay();
    } else if (k == "q" || k == "escape") {
      quit = true;
    } else {
      throw InvalidInput("key '" + k + "' is not bound (see bubbles view --help)");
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
  zoom(viewer_of(w)->camera, std::pow(1.1, dy));
}

const char* kScalarNames[] = {"volume", "relative volume V/V0", "speed"};
const char* kMapNames[] = {"viridis", "coolwarm", "grey"};
const char* kFairingNames[] = {"none", "umbrella", "curvature-weighted"};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The panels. Returns nothing; edits go straight to the viewer's state and requests.
void panels(Viewer& v, int fb_width) {
  const PlaybackStatus st = v.playback->status();
  const Frame* frame = v.shown ? &v.shown->frame : nullptr;

  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Playback");
  ImGui::Text("%s", v.scene.name.c_str());
  ImGui::Text("step %d  t = %.4g  bubbles %zu", frame ? frame->step : 0, frame ? frame->time : 0.0,
              frame ? frame->drawn_bubbles.size() : std::size_t(0));
  if (ImGui::Button("|<")) v.go_to(0);
  ImGui::SameLine();
  if (ImGui::Button("<")) v.go_to(v.requested - 1);
  ImGui::SameLine();
  if (ImGui::Button(v.playing ? "pause" : "play")) v.key("p");
  ImGui::SameLine();
  if (ImGui::Button(">")) v.go_to(v.requested + 1);
  ImGui::SliderFloat("steps/s", &v.steps_per_second, 0.5f, 60.0f, "%.1f");
  int step = v.requested;
  if (ImGui::SliderInt("time", &step, 0, v.last_step())) v.go_to(step);
  if (st.busy) {
    const float total = static_cast<float>(std::max(1, st.requested_step));
    ImGui::ProgressBar(
        std::min(1.0f, st.steps_done / total), ImVec2(-1, 0),
        ("computing " + std::to_string(st.steps_done) + " / " + std::to_string(st.requested_step))
            .c_str());
  } else {
    ImGui::Text("computed %d steps", st.steps_done);
  }
  if (!st.error.empty()) ImGui::TextColored(ImVec4(0.9f, 0.2f, 0.2f, 1), "%s", st.error.c_str());
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(8, 200), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Display");
  int scalar = static_cast<int>(v.display.scalar);
  if (ImGui::Combo("colour", &scalar, kScalarNames, 3)) {
    v.display.scalar = static_cast<ColourScalar>(scalar);
    v.redisplay();
  }
  int map = 0;
  for (int i = 0; i < 3; ++i) {
    if (v.display.colour_map == kMapNames[i]) map = i;
  }
  if (ImGui::Combo("map", &map, kMapNames, 3)) {
    v.display.colour_map = kMapNames[map];
    v.redisplay();
  }
  bool automatic = std::isnan(v.display.scalar_min);
  if (ImGui::Checkbox("automatic range", &automatic)) {
    v.display.scalar_min = automatic ? NAN : (frame ? frame->scalar_min : 0.0);
    v.display.scalar_max = automatic ? NAN : (frame ? frame->scalar_max : 1.0);
    v.redisplay();
  }
  if (!automatic) {
    double range[2] = {v.display.scalar_min, v.display.scalar_max};
    if (ImGui::InputScalarN("range", ImGuiDataType_Double, range, 2) && range[1] > range[0]) {
      v.display.scalar_min = range[0];
      v.display.scalar_max = range[1];
      v.redisplay();
    }
  }
  ImGui::Checkbox("texture (t)", &v.render.texture);
  ImGui::SameLine();
  ImGui::Checkbox("framed (f)", &v.render.framed);
  ImGui::Checkbox("obstacles (o)", &v.render.obstacles);
  ImGui::SameLine();
  ImGui::Checkbox("domain", &v.render.domain);
  ImGui::Checkbox("lighting", &v.render.lighting);
  ImGui::SameLine();
  ImGui::Checkbox("colour bar", &v.render.colour_bar);
  bool changed = false;
  changed |= ImGui::Checkbox("streamlines (l)", &v.display.streamlines);
  changed |= ImGui::Checkbox("ribbons", &v.display.ribbons);
  ImGui::SameLine();
  changed |= ImGui::SliderInt("edge", &v.display.ribbon_edge, 0, 11);
  changed |= ImGui::Checkbox("tubes", &v.display.tubes);
  ImGui::SameLine();
  changed |= ImGui::SliderInt("face", &v.display.tube_face, 0, 5);
  changed |= ImGui::SliderInt("depth", &v.surface.depth, 0, 5);
  ImGui::Text("%d triangles a bubble, %zu in all", geometry::triangle_count(v.surface.depth),
              frame ? frame->bubbles.indices.size() / 3 : std::size_t(0));
  int fairing = static_cast<int>(v.surface.fairing);
  if (ImGui::Combo("fairing", &fairing, kFairingNames, 3)) {
    v.surface.fairing = static_cast<geometry::FairingOperator>(fairing);
    changed = true;
  }
  bool spline = v.display.surface_kind == SurfaceKind::spline;  // Fig. 1's reference surface
  if (ImGui::Checkbox("spline bubble (Fig. 1)", &spline)) {
    v.display.surface_kind = spline ? SurfaceKind::spline : SurfaceKind::bubble;
    changed = true;
  }
  if (changed) v.redisplay();
  if (ImGui::Button("reset camera (r)")) v.reset_camera();
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(8, 520), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Seeds and run");
  if (!v.scene.objects.seeds.empty()) {
    v.selected_seed =
        std::clamp(v.selected_seed, 0, static_cast<int>(v.scene.objects.seeds.size()) - 1);
    ImGui::SliderInt("seed", &v.selected_seed, 0,
                     static_cast<int>(v.scene.objects.seeds.size()) - 1);
    flow::SeedCell& seed = v.scene.objects.seeds[static_cast<std::size_t>(v.selected_seed)];
    ImGui::Text("'%s'", seed.name.c_str());
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : seed.cell.corners) c += p / 8.0;
    double centre[3] = {c.x(), c.y(), c.z()};
    if (ImGui::InputScalarN("centre", ImGuiDataType_Double, centre, 3, nullptr, nullptr, "%.4g",
                            ImGuiInputTextFlags_EnterReturnsTrue)) {
      const Vec3 d = Vec3(centre[0], centre[1], centre[2]) - c;
      for (Vec3& p : seed.cell.corners) p += d;
    }
    double scale[3] = {1, 1, 1};
    if (ImGui::InputScalarN("scale", ImGuiDataType_Double, scale, 3, nullptr, nullptr, "%.4g",
                            ImGuiInputTextFlags_EnterReturnsTrue) &&
        scale[0] > 0 && scale[1] > 0 && scale[2] > 0) {
      for (Vec3& p : seed.cell.corners) {
        p = c + Vec3((p - c).x() * scale[0], (p - c).y() * scale[1], (p - c).z() * scale[2]);
      }
    }
    // Rotation about the seed's centre, degrees about x, y, z (applied in that order).
    double degrees[3] = {0, 0, 0};
    if (ImGui::InputScalarN("rotate", ImGuiDataType_Double, degrees, 3, nullptr, nullptr, "%.4g",
                            ImGuiInputTextFlags_EnterReturnsTrue)) {
      const double k = 3.14159265358979323846 / 180.0;
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(degrees[2] * k, Vec3::UnitZ()) *
                                 Eigen::AngleAxisd(degrees[1] * k, Vec3::UnitY()) *
                                 Eigen::AngleAxisd(degrees[0] * k, Vec3::UnitX()))
                                    .toRotationMatrix();
      for (Vec3& p : seed.cell.corners) p = c + r * (p - c);
    }
    // Reshape: any corner moved on its own (the seed need not stay a box; an invalid cell is
    // refused with its reason when the run restarts).
    v.selected_corner = std::clamp(v.selected_corner, 0, 7);
    ImGui::SliderInt("corner", &v.selected_corner, 0, 7);
    Vec3& corner = seed.cell.corners[static_cast<std::size_t>(v.selected_corner)];
    double at[3] = {corner.x(), corner.y(), corner.z()};
    if (ImGui::InputScalarN("corner at", ImGuiDataType_Double, at, 3, nullptr, nullptr, "%.4g",
                            ImGuiInputTextFlags_EnterReturnsTrue))
      corner = Vec3(at[0], at[1], at[2]);
    if (ImGui::Button("add copy")) {
      flow::SeedCell copy = seed;
      copy.name += "+";
      copy.key.clear();  // not from the scene file: messages name it by its name
      v.scene.objects.seeds.push_back(copy);
      v.selected_seed = static_cast<int>(v.scene.objects.seeds.size()) - 1;
    }
    ImGui::SameLine();
    if (ImGui::Button("remove") && v.scene.objects.seeds.size() > 1) {
      v.scene.objects.seeds.erase(v.scene.objects.seeds.begin() + v.selected_seed);
    }
    ImGui::SameLine();
    if (ImGui::Button("original seeds")) v.scene.objects.seeds = v.original_seeds;
  }
  ImGui::InputDouble("dt", &v.scene.objects.simulation.dt, 0, 0, "%.5g");
  ImGui::Checkbox("break", &v.scene.objects.simulation.break_enabled);
  ImGui::InputDouble("max aspect", &v.scene.objects.simulation.break_options.max_aspect_ratio, 0, 0,
                     "%.3g");
  ImGui::InputDouble("min size", &v.scene.objects.simulation.break_options.min_size, 0, 0, "%.3g");
  ImGui::InputInt("run length", &v.scene.objects.steps);
  v.scene.objects.steps = std::max(v.scene.objects.steps, 1);
  if (ImGui::Button("re-run from start")) v.rerun();
  if (v.scene.save && !v.scene.save_path.empty()) {
    ImGui::SameLine();
    if (ImGui::Button("save scene")) {
      ViewerScene out = v.scene;
      out.objects.surface = v.surface;
      out.display = v.display;
      out.texture = v.render.texture;
      try {
        v.scene.save(out, v.scene.save_path);
      } catch (const std::exception& e) {
        std::cerr << "bubbles view: " << e.what() << "\n";
      }
    }
  }
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(fb_width - 360.0f, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(350, 300), ImGuiCond_FirstUseEver);
  ImGui::Begin("Bubble and events");
  if (frame && v.picked >= 0) {
    const flow::RecordedBubble* b = nullptr;
    for (const flow::RecordedBubble& s : frame->drawn_bubbles) {
      if (s.id == v.picked) b = &s;
    }
    if (b) {
      ImGui::Text("bubble %lld (parent %lld)", static_cast<long long>(b->id),
                  static_cast<long long>(b->parent));
      ImGui::Text("volume %.5g  V/V0 %.4f  speed %.4g", b->volume, b->relative_volume(), b->speed);
      ImGui::Text("age %d steps (born at step %d)", frame->step - b->birth_step, b->birth_step);
      // Multi-resolution: this bubble's own depth, live.
      const auto own = v.display.bubble_depth.find(b->id);
      int depth = own != v.display.bubble_depth.end() ? own->second : v.surface.depth;
      if (ImGui::SliderInt("its depth", &depth, 0, 5)) {
        v.display.bubble_depth[b->id] = depth;
        v.redisplay();
      }
      ImGui::SameLine();
      if (ImGui::Button("as all") && own != v.display.bubble_depth.end()) {
        v.display.bubble_depth.erase(b->id);
        v.redisplay();
      }
    } else {
      ImGui::Text("bubble %lld is not alive at this step", static_cast<long long>(v.picked));
    }
  } else {
    ImGui::TextDisabled("click a bubble to pick it");
  }
  if (frame && !frame->must_break.empty()) {
    ImGui::TextColored(ImVec4(0.9f, 0.5f, 0.1f, 1),
                       "warning: %zu cells cannot be faired (drawn unfaired: they must break)",
                       frame->must_break.size());
  }
  ImGui::Separator();
  if (v.shown &&
      ImGui::BeginTable(
          "events", 4, ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders)) {
    ImGui::TableSetupColumn("step");
    ImGui::TableSetupColumn("event");
    ImGui::TableSetupColumn("bubble");
    ImGui::TableSetupColumn("children");
    ImGui::TableHeadersRow();
    const auto& events = v.shown->events;
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(events.size()));
    while (clipper.Step()) {
      for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
        const flow::Event& e = events[events.size() - 1 - static_cast<std::size_t>(i)];
        const bool mine =
            e.bubble == v.picked || e.children[0] == v.picked || e.children[1] == v.picked;
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%d", e.step);
        ImGui::TableNextColumn();
        if (mine) {
          ImGui::TextColored(ImVec4(0.3f, 0.6f, 1, 1), "%s", flow::to_string(e.kind));
        } else {
          ImGui::Text("%s", flow::to_string(e.kind));
        }
        ImGui::TableNextColumn();
        ImGui::Text("%lld", static_cast<long long>(e.bubble));
        ImGui::TableNextColumn();
        if (e.children[0] >= 0) {
          ImGui::Text("%lld %lld", static_cast<long long>(e.children[0]),
                      static_cast<long long>(e.children[1]));
        }
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();

  // Colour bar labels beside the renderer's bar (x 0.86..0.90, y -0.7..0.7 in NDC).
  if (frame && v.render.colour_bar) {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const ImGuiIO& io = ImGui::GetIO();
    const float w = io.DisplaySize.x, h = io.DisplaySize.y;
    for (int i = 0; i <= 4; ++i) {
      const double t = i / 4.0;
      const double value = frame->scalar_min + t * (frame->scalar_max - frame->scalar_min);
      const float y = (1 - static_cast<float>(-0.7 + 1.4 * t)) * 0.5f * h;
      const float x = (1 + 0.90f) * 0.5f * w + 4;
      dl->AddText(ImVec2(x, y - 7), IM_COL32(20, 20, 20, 255), fmt("%.4g", value).c_str());
    }
    dl->AddText(ImVec2((1 + 0.84f) * 0.5f * w, 0.15f * 0.5f * h - 18), IM_COL32(20, 20, 20, 255),
                to_string(frame->scalar));
  }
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
                           v.shown->frame.step == std::min(v.requested, v.shown->steps_done);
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
  // Camera fitted to the domain, the obstacles and the seeds (the run is not known yet).
  Box bounds = domain_box(scene);
  for (const flow::SeedCell& s : scene.objects.seeds) {
    for (const Vec3& p : s.cell.corners) bounds.add(p);
  }
  for (const auto& obstacle : scene.objects.obstacles) {
    bounds.add(obstacle->bounds().lo);
    bounds.add(obstacle->bounds().hi);
  }
  if (options.camera) {
    v.home_camera = fit_camera(bounds, (*options.camera)[0], (*options.camera)[1]);
    if ((*options.camera)[2] > 0) v.home_camera.distance = (*options.camera)[2];
  } else {
    v.home_camera = fit_camera(bounds);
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
          write_png(v.pending_screenshot, read_pixels(fbw, fbh));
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
      panels(v, fbw);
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
