// The Dear ImGui panels of the interactive window (viewer/window_state.h): playback, display,
// the seeds and the run, the picked bubble and the events, and the colour bar's labels.
#include <imgui.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "geometry/topology.h"
#include "viewer/overlay.h"
#include "viewer/window_state.h"

namespace bubbles::viewer::window_detail {
namespace {

const char* kScalarNames[] = {"volume", "relative volume V/V0", "speed"};
const char* kMapNames[] = {"viridis", "coolwarm", "grey"};
const char* kFairingNames[] = {"none", "umbrella", "curvature-weighted"};

// Each panel in its rectangle of panel_layout (window pixels), every frame: they follow the
// window's size and never overlap.
void place(const PixelRect& r, float sx, float sy) {
  ImGui::SetNextWindowPos(ImVec2(r.x0 * sx, r.y0 * sy), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(std::max(r.width(), 1.0f) * sx, std::max(r.height(), 1.0f) * sy),
                           ImGuiCond_Always);
}

void playback_panel(Viewer& v, const Frame* frame) {
  const PlaybackStatus st = v.playback->status();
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
}

void display_panel(Viewer& v, const Frame* frame) {
  ImGui::Begin("Display");
  // A bubble scalar, or a point array at the vertices (docs/scenes.md colour.array): the field's
  // arrays, or for a run's output the one its steps were read with.
  std::vector<std::string> arrays;
  if (v.display.point_arrays) {
    arrays = v.display.point_arrays->names();
  } else if (v.scene.output_steps && !v.scene.output_steps->empty() &&
             !v.scene.output_steps->front().vertex_array.empty()) {
    arrays.push_back(v.scene.output_steps->front().vertex_array);
  }
  std::vector<const char*> items(kScalarNames, kScalarNames + 3);
  int colour = static_cast<int>(v.display.scalar);
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    items.push_back(arrays[i].c_str());
    if (arrays[i] == v.display.colour_array) colour = static_cast<int>(3 + i);
  }
  if (ImGui::Combo("colour", &colour, items.data(), static_cast<int>(items.size()))) {
    if (colour < 3) {
      v.display.scalar = static_cast<ColourScalar>(colour);
      v.display.colour_array.clear();
    } else {
      v.display.colour_array = arrays[static_cast<std::size_t>(colour - 3)];
    }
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
  // Adaptive subdivision needs depth >= 1 (SurfaceOptions::adaptive); the box is greyed out
  // below that rather than letting the surface builder refuse the options.
  ImGui::SameLine();
  ImGui::BeginDisabled(v.surface.depth < 1);
  changed |= ImGui::Checkbox("adaptive", &v.surface.adaptive.enabled);
  ImGui::EndDisabled();
  if (v.surface.depth < 1) v.surface.adaptive.enabled = false;
  if (v.surface.adaptive.enabled)
    ImGui::Text("adaptive, %zu triangles in all",
                frame ? frame->bubbles.indices.size() / 3 : std::size_t(0));
  else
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
}

// Edits the selected seed in place: moved, scaled, rotated about its centre, or one corner moved.
void seed_editor(Viewer& v) {
  v.selected_seed =
      std::clamp(v.selected_seed, 0, static_cast<int>(v.scene.objects.seeds.size()) - 1);
  ImGui::SliderInt("seed", &v.selected_seed, 0, static_cast<int>(v.scene.objects.seeds.size()) - 1);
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

void seeds_panel(Viewer& v) {
  ImGui::Begin("Seeds and run");
  if (!v.scene.objects.seeds.empty()) seed_editor(v);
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
}

void events_table(const Viewer& v) {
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
}

void bubble_panel(Viewer& v, const Frame* frame) {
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
  events_table(v);
  ImGui::End();
}

// The overlay's text (viewer/overlay.h) beside the renderer's bars and triad, in the same
// font as the PNGs.
void overlay_labels(const Viewer& v, const Frame* frame, const Overlay& o, float sx, float sy) {
  if (!frame || (!v.render.colour_bar && !v.render.axes)) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (const OverlayText& t : o.texts) {
    const ImU32 c =
        IM_COL32(static_cast<int>(255 * t.colour.x()), static_cast<int>(255 * t.colour.y()),
                 static_cast<int>(255 * t.colour.z()), 255);
    dl->AddText(ImVec2(t.x * sx, t.y * sy), c, t.text.c_str());
  }
}

}  // namespace

void panels(Viewer& v, int fb_width, int fb_height) {
  const Frame* frame = v.shown ? &v.shown->frame : nullptr;
  const ImGuiIO& io = ImGui::GetIO();
  const float sx = io.DisplaySize.x / std::max(fb_width, 1);
  const float sy = io.DisplaySize.y / std::max(fb_height, 1);
  // The overlay as the renderer drew it (an empty frame before the first one arrives: the bar's
  // place is kept free all the same).
  const Frame none;
  const Overlay o = make_overlay(frame ? *frame : none, v.camera, fb_width, fb_height,
                                 v.render.colour_bar, v.render.axes);
  const PanelLayout l = panel_layout(fb_width, fb_height, o);
  place(l.playback, sx, sy);
  playback_panel(v, frame);
  place(l.display, sx, sy);
  display_panel(v, frame);
  place(l.seeds, sx, sy);
  seeds_panel(v);
  place(l.bubble, sx, sy);
  bubble_panel(v, frame);
  overlay_labels(v, frame, o, sx, sy);
}

}  // namespace bubbles::viewer::window_detail
