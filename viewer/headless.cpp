#include "viewer/headless.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <string>

#include "geometry/exceptions.h"
#include "viewer/overlay.h"

namespace bubbles::viewer {
namespace {

std::string egl_error() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

// The display is initialised once per process and never terminated: eglTerminate would destroy
// the contexts of every other HeadlessRenderer on it.
EGLDisplay surfaceless_display() {
  static EGLDisplay display = [] {
    EGLDisplay d = EGL_NO_DISPLAY;
    if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
      d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    if (d == EGL_NO_DISPLAY) {
      throw Error(
          "headless rendering: no EGL surfaceless display (EGL_MESA_platform_surfaceless); "
          "install Mesa's EGL (libegl-mesa0) and drivers (libgl1-mesa-dri)");
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) {
      throw Error("headless rendering: eglInitialize failed on the surfaceless display (" +
                  egl_error() + ")");
    }
    return d;
  }();
  return display;
}

}  // namespace

struct HeadlessRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  int width = 0, height = 0, samples = 0;
  GLuint fbo = 0, colour = 0, depth = 0;       // drawn into (multisampled if samples > 1)
  GLuint resolve_fbo = 0, resolve_colour = 0;  // single-sampled copy that is read
  std::unique_ptr<Renderer> renderer;

  // Several renderers may live on one thread: each call makes its own context current.
  void make_current() const {
    if (eglGetCurrentContext() != context) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
    }
  }
  void finish_draw() {
    if (samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
      glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    }
    glFinish();
  }
};

HeadlessRenderer::HeadlessRenderer(int width, int height, int samples)
    : impl_(std::make_unique<Impl>()) {
  if (width < 1 || width > 16384 || height < 1 || height > 16384) {
    throw InvalidInput("render size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is not within 1..16384");
  }
  if (samples != 0 && samples != 1 && samples != 2 && samples != 4 && samples != 8) {
    throw InvalidInput("render samples " + std::to_string(samples) + " is not 0, 1, 2, 4 or 8");
  }
  Impl& r = *impl_;
  r.width = width;
  r.height = height;
  r.samples = samples;
  r.display = surfaceless_display();
  if (!eglBindAPI(EGL_OPENGL_API)) {
    throw Error("headless rendering: EGL has no desktop OpenGL API (" + egl_error() + ")");
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  // Configless (EGL_KHR_no_config_context): the framebuffer is our own FBO.
  r.context = eglCreateContext(r.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (r.context == EGL_NO_CONTEXT) {
    throw Error("headless rendering: cannot create an OpenGL 3.3 core context (" + egl_error() +
                ")");
  }
  if (!eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, r.context)) {
    eglDestroyContext(r.display, r.context);
    throw Error("headless rendering: eglMakeCurrent failed (" + egl_error() + ")");
  }
  const bool ms = samples > 1;
  glGenFramebuffers(1, &r.fbo);
  glGenRenderbuffers(1, &r.colour);
  glGenRenderbuffers(1, &r.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, r.colour);
  if (ms) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, r.depth);
  if (ms) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, r.fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r.colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("headless rendering: the offscreen framebuffer is incomplete");
  }
  if (ms) {
    glGenFramebuffers(1, &r.resolve_fbo);
    glGenRenderbuffers(1, &r.resolve_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, r.resolve_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, r.resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              r.resolve_colour);
    glEnable(GL_MULTISAMPLE);
  }
  r.renderer = std::make_unique<Renderer>();
}

HeadlessRenderer::~HeadlessRenderer() {
  Impl& r = *impl_;
  eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, r.context);
  r.renderer.reset();
  glDeleteFramebuffers(1, &r.fbo);
  glDeleteRenderbuffers(1, &r.colour);
  glDeleteRenderbuffers(1, &r.depth);
  if (r.resolve_fbo) glDeleteFramebuffers(1, &r.resolve_fbo);
  if (r.resolve_colour) glDeleteRenderbuffers(1, &r.resolve_colour);
  eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(r.display, r.context);
}

int HeadlessRenderer::width() const {
  return impl_->width;
}
int HeadlessRenderer::height() const {
  return impl_->height;
}

std::string HeadlessRenderer::gl_renderer() const {
  impl_->make_current();
  const auto* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "";
}

void HeadlessRenderer::upload(const Frame& frame) {
  impl_->make_current();
  impl_->renderer->upload(frame);
}

void HeadlessRenderer::redraw(const Camera& camera, const RenderOptions& options) {
  Impl& r = *impl_;
  r.make_current();
  glBindFramebuffer(GL_FRAMEBUFFER, r.fbo);
  r.renderer->draw(camera, r.width, r.height, options);
  r.finish_draw();
}

Image HeadlessRenderer::render(const Frame& frame, const Camera& camera,
                               const RenderOptions& options) {
  upload(frame);
  redraw(camera, options);
  Image image = read_pixels(impl_->width, impl_->height);
  if (options.colour_bar || options.axes) {
    const Overlay overlay = make_overlay(frame, camera, impl_->width, impl_->height,
                                         options.colour_bar, options.axes);
    draw_overlay_text(image, overlay, text_scale(impl_->height));
  }
  return image;
}

void render_png(const Frame& frame, const Camera& camera, int width, int height,
                const RenderOptions& options, const std::string& path) {
  HeadlessRenderer renderer(width, height);
  write_png(path, renderer.render(frame, camera, options));
}

}  // namespace bubbles::viewer
