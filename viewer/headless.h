#pragma once
// Rendering without a display: an EGL surfaceless context (Mesa's llvmpipe software rasterizer
// when there is no GPU) and an offscreen framebuffer, with the window's renderer.
#include <memory>
#include <string>

#include "viewer/camera.h"
#include "viewer/frame.h"
#include "viewer/image.h"
#include "viewer/renderer.h"

namespace bubbles::viewer {

/// An OpenGL 3.3 core context on EGL_PLATFORM_SURFACELESS_MESA with a width x height
/// framebuffer (4x multisampled by default, resolved on read). Current on the constructing
/// thread; use it from that thread only.
class HeadlessRenderer {
 public:
  /// Throws Error naming what is missing (no EGL surfaceless platform, no 3.3 context) and
  /// InvalidInput for a size outside 1..16384 or samples not 0, 1, 2, 4 or 8.
  HeadlessRenderer(int width, int height, int samples = 4);
  ~HeadlessRenderer();
  HeadlessRenderer(const HeadlessRenderer&) = delete;
  HeadlessRenderer& operator=(const HeadlessRenderer&) = delete;

  /// Uploads the frame, draws it, reads the pixels back (after glFinish) and draws the
  /// overlay's text (numbers, titles, axis names: viewer/overlay.h) into them.
  Image render(const Frame& frame, const Camera& camera, const RenderOptions& options);
  /// Draws the last uploaded frame again and waits for it (for benchmarks).
  void redraw(const Camera& camera, const RenderOptions& options);
  /// Uploads without drawing (for benchmarks).
  void upload(const Frame& frame);
  int width() const;
  int height() const;
  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One frame to a PNG file, written atomically: a HeadlessRenderer of the given size.
void render_png(const Frame& frame, const Camera& camera, int width, int height,
                const RenderOptions& options, const std::string& path);

}  // namespace bubbles::viewer
