#pragma once
// The OpenGL 3.3 core renderer shared by the window and headless rendering. Needs a current
// context (epoxy resolves the entry points); draws into whatever framebuffer is bound.
#include <memory>

#include "viewer/camera.h"
#include "viewer/frame.h"
#include "viewer/image.h"

namespace bubbles::viewer {

struct RenderOptions {
  bool texture = false;  ///< checker texture on the bubbles (shows rotation and stretch)
  bool framed = false;   ///< the cells' 12 edges over the bubbles (paper Fig. 11)
  bool obstacles = true;
  bool walls = true;  ///< the field's grid walls (Frame::walls)
  /// Opacity of obstacles and walls in (0, 1]: below 1 they are drawn after everything else,
  /// blended, so that bubbles behind a wall show through it.
  double surroundings_opacity = 1.0;
  bool domain = true;
  bool streamlines = true;  ///< drawn when the frame has them
  bool ribbons = true;
  bool tubes = true;
  bool colour_bar = true;  ///< with numbers and title (viewer/overlay.h)
  bool axes = true;        ///< the axes triad at the bottom left
  /// Headlight diffuse shading (ambient 0.3 + diffuse 0.7, no specular), so that a surface
  /// facing the eye shows its colour-map colour exactly. Off: the colours unshaded.
  bool lighting = true;
  Vec3 background = Vec3(1, 1, 1);
  /// Checker squares per side of each hex face's chart; the dark squares are 0.4 x the colour.
  int checker = 4;
};

/// The dark checker squares' factor (light squares keep the colour).
inline constexpr double kCheckerDark = 0.4;

class Renderer {
 public:
  /// Compiles the shaders and creates the buffers. Throws Error when the current context is not
  /// OpenGL 3.3 or a shader does not compile (the message has the driver's log).
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Copies the frame's arrays into GPU buffers (one vertex buffer for all bubbles).
  void upload(const Frame& frame);
  /// Clears and draws the uploaded frame into the bound framebuffer's (0, 0, width, height),
  /// with the overlay's bars and lines (make_overlay); its text is the caller's (draw_text in
  /// PNGs, ImGui in the window).
  void draw(const Camera& camera, int width, int height, const RenderOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// glReadPixels of the bound read framebuffer's (0, 0, width, height), flipped to top row first.
Image read_pixels(int width, int height);

}  // namespace bubbles::viewer
