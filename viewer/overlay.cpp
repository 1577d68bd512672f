#include "viewer/overlay.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bubbles::viewer {
namespace {

// Dear ImGui's embedded default font, rasterised once into an alpha atlas. ImFontAtlas needs no
// ImGui context (its allocator is global), so this works headless and off the UI thread.
struct Font {
  ImFontAtlas atlas;
  ImFont* font = nullptr;
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;
  Font() {
    font = atlas.AddFontDefault();
    atlas.GetTexDataAsAlpha8(&pixels, &width, &height);
  }
};

const Font& font() {
  static const Font f;
  return f;
}

const ImFontGlyph* glyph(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  return font().font->FindGlyph(static_cast<ImWchar>(u >= 32 && u < 127 ? u : '?'));
}

void add_outline(Overlay& o, const PixelRect& r) {
  const float xs[5] = {r.x0, r.x1, r.x1, r.x0, r.x0}, ys[5] = {r.y0, r.y0, r.y1, r.y1, r.y0};
  for (int i = 0; i < 4; ++i) o.lines.push_back({xs[i], ys[i], xs[i + 1], ys[i + 1], {}});
}

void grow(PixelRect& area, bool& any, const PixelRect& r) {
  if (!any) {
    area = r;
    any = true;
    return;
  }
  area.x0 = std::min(area.x0, r.x0);
  area.y0 = std::min(area.y0, r.y0);
  area.x1 = std::max(area.x1, r.x1);
  area.y1 = std::max(area.y1, r.y1);
}

struct BarSpec {
  std::string title, colour_map;
  double lo = 0, hi = 1;
};

std::vector<std::string> bar_labels(const BarSpec& b, std::vector<double>& values) {
  values = {b.lo, b.hi};
  for (const double t : nice_ticks(b.lo, b.hi)) values.push_back(t);
  std::vector<std::string> out;
  for (const double v : values) out.push_back(tick_label(v));
  return out;
}

}  // namespace

float text_height(int scale) {
  return 13.0f * static_cast<float>(std::max(scale, 1));
}

float text_width(const std::string& text, int scale) {
  float w = 0;
  for (const char c : text) w += glyph(c)->AdvanceX;
  return w * static_cast<float>(std::max(scale, 1));
}

int text_scale(int height) {
  return height > 1000 ? 2 : 1;
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> out;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi) || count < 1) return out;
  const double raw = (hi - lo) / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p;
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  }
  for (double k = std::ceil(lo / step); k * step <= hi * (1 + 1e-12) + 1e-300; k += 1) {
    out.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
    if (out.size() > 100) break;
  }
  return out;
}

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v == 0 ? 0.0 : v);
  return buf;
}

std::string scalar_title(ColourScalar scalar) {
  switch (scalar) {
    case ColourScalar::volume:
      return "volume";
    case ColourScalar::relative_volume:
      return "relative volume V/V0";
    case ColourScalar::speed:
      return "speed";
  }
  return to_string(scalar);
}

Overlay make_overlay(const Frame& frame, const Camera& camera, int width, int height,
                     bool colour_bar, bool axes) {
  Overlay o;
  const int s = text_scale(height);
  const float fs = static_cast<float>(s), th = text_height(s), m = 10 * fs;
  const float W = static_cast<float>(width), H = static_cast<float>(height);
  bool any = false;
  if (colour_bar) {
    std::vector<BarSpec> specs;
    // A point array colouring the vertices is titled by its name (docs/scenes.md colour.array).
    specs.push_back({frame.colour_array.empty() ? scalar_title(frame.scalar) : frame.colour_array,
                     frame.colour_map, frame.scalar_min, frame.scalar_max});
    if (frame.has_traces) {
      specs.push_back({"traces", frame.colour_map, frame.trace_min, frame.trace_max});
    }
    // One label column for all bars, as wide as the widest number.
    float label_w = 0;
    for (const BarSpec& b : specs) {
      std::vector<double> values;
      for (const std::string& l : bar_labels(b, values))
        label_w = std::max(label_w, text_width(l, s));
    }
    const float bar_w = 14 * fs, gap = 4 * fs;
    const float x1 = W - m - label_w - 2 * gap, x0 = x1 - bar_w;
    // Each bar costs its title, a gap and half a label above and below it, and a space after;
    // what is left is shared 2 : 1 between the bubbles' and the traces' bars (a lone bar takes
    // up to 62% of the height). A traces bar that would be under 3 labels high is left out.
    const float fixed = th + gap + th + 3 * gap;
    if (specs.size() > 1 && (H - 2 * m - 2 * fixed) / 3 < 3 * th) specs.pop_back();
    const float room = H - 2 * m - static_cast<float>(specs.size()) * fixed;
    float y = m;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const BarSpec& b = specs[i];
      const float tw = text_width(b.title, s);
      OverlayText title{b.title, std::min(x0, W - m - tw), y, {}};
      title.x = std::max(title.x, 0.0f);
      o.texts.push_back(title);
      grow(o.bar_area, any, {title.x, y, title.x + tw, y + th});
      const float bar_h = std::max(
          specs.size() == 1 ? std::min(room, 0.62f * H) : room * (i == 0 ? 2.0f : 1.0f) / 3, 1.0f);
      PixelRect r{x0, y + th + gap + th / 2, x1, y + th + gap + th / 2 + bar_h};
      o.bars.push_back({r, b.colour_map});
      add_outline(o, r);
      grow(o.bar_area, any, {r.x0, r.y0 - th / 2, W - m, r.y1 + th / 2});
      std::vector<double> values;
      const std::vector<std::string> labels = bar_labels(b, values);
      std::vector<float> taken;  // label centres already placed
      for (std::size_t k = 0; k < values.size(); ++k) {
        const double t = (values[k] - b.lo) / (b.hi - b.lo);
        if (!(t >= -1e-9 && t <= 1 + 1e-9)) continue;
        const float ty = r.y1 - static_cast<float>(t) * r.height();
        bool clash = false;
        for (const float c : taken) clash = clash || std::abs(c - ty) < th;
        if (clash) continue;
        taken.push_back(ty);
        o.lines.push_back({r.x1, ty, r.x1 + gap, ty, {}});
        o.texts.push_back({labels[k], r.x1 + 2 * gap, ty - th / 2, {}});
      }
      y = r.y1 + th + 3 * gap;
    }
  }
  if (axes) {
    const float len = 36 * fs;
    const float ox = m + len + th, oy = H - m - len - th;
    o.axes_area = {ox - len - th, oy - len - th, ox + len + th, oy + len + th};
    const Vec3 f = camera.forward();
    const Vec3 sv = f.cross(Vec3::UnitZ()).normalized();
    const Vec3 uv = sv.cross(f);
    const Vec3 colours[3] = {Vec3(0.85, 0.1, 0.1), Vec3(0.1, 0.6, 0.1), Vec3(0.1, 0.25, 0.9)};
    const char* names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      const float dx = static_cast<float>(e.dot(sv)) * len,
                  dy = -static_cast<float>(e.dot(uv)) * len;
      o.lines.push_back({ox, oy, ox + dx, oy + dy, colours[k]});
      const float n = std::max(std::hypot(dx, dy), 1e-3f);
      const float lx = ox + dx + dx / n * 0.6f * th - text_width(names[k], s) / 2;
      const float ly = oy + dy + dy / n * 0.6f * th - th / 2;
      o.texts.push_back({names[k], lx, ly, colours[k]});
    }
  }
  return o;
}

PanelLayout panel_layout(int width, int height, const Overlay& overlay) {
  const float W = static_cast<float>(width), H = static_cast<float>(height), m = 8;
  // The right edge left free: the colour bars and their labels.
  const float right = overlay.bar_area.width() > 0 ? overlay.bar_area.x0 - m : W - m;
  // The bottom of the left column: above the triad.
  const float bottom = overlay.axes_area.height() > 0 ? overlay.axes_area.y0 - m : H - m;
  const float free = std::max(right - m, 0.0f);
  const float left_w = std::min(330.0f, 0.5f * (free - m));
  const float right_w = std::min(350.0f, free - left_w - m);
  PanelLayout l;
  const float col = std::max(bottom - m, 0.0f);  // the left column's height
  const float play_h = std::min(150.0f, 0.25f * col);
  const float display_h = 0.55f * (col - play_h - 2 * m);
  l.playback = {m, m, m + left_w, m + play_h};
  l.display = {m, l.playback.y1 + m, m + left_w, l.playback.y1 + m + display_h};
  l.seeds = {m, l.display.y1 + m, m + left_w, std::max(bottom, l.display.y1 + m)};
  l.bubble = {right - right_w, m, right, m + std::min(320.0f, 0.45f * (H - 2 * m))};
  return l;
}

void draw_text(Image& image, const std::string& text, float x, float y, const Vec3& colour,
               int scale) {
  const Font& f = font();
  const int s = std::max(scale, 1);
  float pen = x;
  for (const char c : text) {
    const ImFontGlyph* g = glyph(c);
    if (g->Visible) {
      const int u0 = static_cast<int>(std::lround(g->U0 * f.width));
      const int v0 = static_cast<int>(std::lround(g->V0 * f.height));
      const int gw = static_cast<int>(std::lround((g->U1 - g->U0) * f.width));
      const int gh = static_cast<int>(std::lround((g->V1 - g->V0) * f.height));
      const int left = static_cast<int>(std::lround(pen + g->X0 * s));
      const int top = static_cast<int>(std::lround(y + g->Y0 * s));
      for (int gy = 0; gy < gh * s; ++gy) {
        const int py = top + gy;
        if (py < 0 || py >= image.height) continue;
        for (int gx = 0; gx < gw * s; ++gx) {
          const int px = left + gx;
          if (px < 0 || px >= image.width) continue;
          const double a = f.pixels[(v0 + gy / s) * f.width + u0 + gx / s] / 255.0;
          if (a <= 0) continue;
          std::uint8_t* p =
              image.rgba.data() + 4 * (static_cast<std::size_t>(py) * image.width + px);
          for (int k = 0; k < 3; ++k) {
            p[k] = static_cast<std::uint8_t>(std::lround((1 - a) * p[k] + a * 255.0 * colour[k]));
          }
        }
      }
    }
    pen += g->AdvanceX * s;
  }
}

void draw_overlay_text(Image& image, const Overlay& overlay, int scale) {
  for (const OverlayText& t : overlay.texts) draw_text(image, t.text, t.x, t.y, t.colour, scale);
}

}  // namespace bubbles::viewer
