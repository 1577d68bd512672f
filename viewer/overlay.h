#pragma once
// What is drawn over the 3D view in screen space, laid out by pure functions so that the PNG
// and the window agree and tests can check the layout: the colour bar (colour map strip, ticks,
// numbers, the scalar's name), a second bar for traces (their own range), and the axes triad.
// Text is Dear ImGui's built-in font (ProggyClean, 13 px) in both: the window draws it with
// ImGui, PNGs rasterise it on the CPU from the same font atlas (draw_text), no display needed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "viewer/camera.h"
#include "viewer/frame.h"
#include "viewer/image.h"

namespace bubbles::viewer {

/// A rectangle in pixels: x to the right, y down, from (x0, y0) to (x1, y1).
struct PixelRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
  bool overlaps(const PixelRect& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
  bool inside(float w, float h) const { return x0 >= 0 && y0 >= 0 && x1 <= w && y1 <= h; }
};

struct OverlayText {
  std::string text;
  float x = 0, y = 0;  ///< top-left corner of the text, pixels
  Vec3 colour = Vec3(0.08, 0.08, 0.08);
};
struct OverlayLine {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixels
  Vec3 colour = Vec3(0.08, 0.08, 0.08);
};
/// A vertical colour strip: `colour_map` from the bottom (0) to the top (1) of `rect`.
struct OverlayBar {
  PixelRect rect;
  std::string colour_map;
};

struct Overlay {
  std::vector<OverlayBar> bars;
  std::vector<OverlayLine> lines;  ///< bar outlines and ticks, the triad's axes
  std::vector<OverlayText> texts;
  /// Everything the colour bars and their labels cover (empty rect when none): the window keeps
  /// its panels out of it.
  PixelRect bar_area;
  PixelRect axes_area;  ///< the triad and its labels (empty rect when none)
};

/// Where the window's four panels go (viewer/window_panels.cpp): a left column of Playback,
/// Display, and Seeds and run above the axes triad, and Bubble and events at the top right, left
/// of the colour bars. Each panel keeps its rectangle (its content scrolls), so at any size from
/// 640x480 up they stay on screen, never cover each other, the bars, their labels or the triad.
struct PanelLayout {
  PixelRect playback, display, seeds, bubble;
};
PanelLayout panel_layout(int width, int height, const Overlay& overlay);

/// Text height in pixels of draw_text at `scale` (13 px a scale unit).
float text_height(int scale = 1);
/// Width in pixels of `text` in the built-in font at `scale`.
float text_width(const std::string& text, int scale = 1);
/// The text scale for an image of this height: 1 up to 1000 pixels high, 2 above.
int text_scale(int height);

/// Up to about `count` round values (1, 2 or 5 times a power of ten apart) within [lo, hi]; empty
/// when lo >= hi or either is not finite.
std::vector<double> nice_ticks(double lo, double hi, int count = 5);
/// "%.4g" of v, with -0 as 0.
std::string tick_label(double v);

/// The colour bar's title for a scalar: its name ("relative volume V/V0", "volume", "speed"; the
/// data carry no units, and V/V0 has none).
std::string scalar_title(ColourScalar scalar);

/// The colour bar (when `colour_bar`) at the right edge: the frame's colour map over
/// [scalar_min, scalar_max], min and max numbered, round ticks between, the scalar's title
/// (or the point array's name, Frame::colour_array) above; below it, when the frame has traces, a
/// shorter bar for their range (of the same scalar) titled "traces". The axes triad (when `axes`)
/// at the bottom left: x, y, z as seen from the camera, red, green, blue, labelled. Pure; no
/// OpenGL.
Overlay make_overlay(const Frame& frame, const Camera& camera, int width, int height,
                     bool colour_bar, bool axes);

/// Alpha-blends `text` (ASCII; other bytes show as '?') into `image` with its top-left corner at
/// (x, y), clipped to the image. Thread-safe (the font atlas is built once).
void draw_text(Image& image, const std::string& text, float x, float y, const Vec3& colour,
               int scale = 1);
/// Draws every text of `overlay` into `image` (the lines and bars are the renderer's).
void draw_overlay_text(Image& image, const Overlay& overlay, int scale);

}  // namespace bubbles::viewer
