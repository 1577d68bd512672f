#include "viewer/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "viewer/overlay.h"

namespace bubbles::viewer {
namespace {

const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_mvp;
uniform mat4 u_view;
out vec3 v_normal;
out vec3 v_colour;
out vec2 v_uv;
void main() {
  gl_Position = u_mvp * vec4(a_position, 1.0);
  v_normal = mat3(u_view) * a_normal;
  v_colour = a_colour;
  v_uv = a_uv;
}
)";

// Headlight in view space (+z towards the eye); two-sided, so open ribbons and tubes shade too.
const char* kMeshFragment = R"(#version 330 core
in vec3 v_normal;
in vec3 v_colour;
in vec2 v_uv;
uniform int u_lighting;
uniform int u_texture;
uniform float u_alpha;
uniform sampler2D u_checker;
out vec4 o_colour;
void main() {
  vec3 c = v_colour;
  if (u_texture != 0) c *= texture(u_checker, v_uv).r;
  if (u_lighting != 0) {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    c *= 0.3 + 0.7 * max(n.z, 0.0);
  }
  o_colour = vec4(c, u_alpha);
}
)";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_colour;
uniform mat4 u_mvp;
out vec3 v_colour;
void main() {
  gl_Position = u_mvp * vec4(a_position, 1.0);
  v_colour = a_colour;
}
)";

const char* kLineFragment = R"(#version 330 core
in vec3 v_colour;
out vec4 o_colour;
void main() { o_colour = vec4(v_colour, 1.0); }
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw Error(std::string("viewer: shader does not compile: ") + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw Error(std::string("viewer: shader program does not link: ") + log);
  }
  return p;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
  void create() {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ebo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    const GLsizei stride = sizeof(MeshVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(MeshVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(MeshVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(MeshVertex, colour)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(MeshVertex, uv)));
    glBindVertexArray(0);
  }
  void upload(const Mesh& m) {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(MeshVertex)),
                 m.vertices.empty() ? nullptr : m.vertices.data(), GL_DYNAMIC_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.empty() ? nullptr : m.indices.data(), GL_DYNAMIC_DRAW);
    glBindVertexArray(0);
    count = static_cast<GLsizei>(m.indices.size());
  }
  void draw() const {
    if (count == 0) return;
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
  }
  void destroy() {
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ebo);
    glDeleteVertexArrays(1, &vao);
  }
};

struct GpuLines {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
  void create() {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    const GLsizei stride = sizeof(LineVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(LineVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(LineVertex, colour)));
    glBindVertexArray(0);
  }
  void upload(const Lines& l) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(l.vertices.size() * sizeof(LineVertex)),
                 l.vertices.empty() ? nullptr : l.vertices.data(), GL_DYNAMIC_DRAW);
    count = static_cast<GLsizei>(l.vertices.size());
  }
  void draw() const {
    if (count == 0) return;
    glBindVertexArray(vao);
    glDrawArrays(GL_LINES, 0, count);
  }
  void destroy() {
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
  }
};

Eigen::Matrix4f to_float(const Mat4& m) {
  return m.cast<float>();
}

}  // namespace

struct Renderer::Impl {
  GLuint mesh_program = 0, line_program = 0, checker_texture = 0;
  int checker_squares = 0;
  GpuMesh bubbles, obstacles, walls, ribbons, tubes, bar;
  std::shared_ptr<const Mesh> uploaded_walls;  // walls change once a scene, not every frame
  GpuLines cell_edges, domain, streamlines, bar_outline;
  Frame summary;  // the uploaded frame's colour bar and trace range, for the overlay

  void make_checker(int n) {
    if (n == checker_squares) return;
    // One n x n checker per chart of the 3 x 2 atlas; texel edges fall on the chart seams.
    const int w = 3 * n, h = 2 * n;
    std::vector<std::uint8_t> texels(static_cast<std::size_t>(w) * h);
    const auto dark = static_cast<std::uint8_t>(kCheckerDark * 255.0 + 0.5);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) texels[y * w + x] = ((x + y) % 2) ? dark : 255;
    }
    glBindTexture(GL_TEXTURE_2D, checker_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, w, h, 0, GL_RED, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    checker_squares = n;
  }

  // The overlay's colour strips and lines, from pixels to normalised device coordinates.
  void make_overlay_geometry(const Overlay& overlay, int width, int height) {
    Mesh m;
    Lines lines;
    const auto ndc = [&](float x, float y, float* out) {
      out[0] = 2 * x / static_cast<float>(width) - 1;
      out[1] = 1 - 2 * y / static_cast<float>(height);
    };
    constexpr int kSegments = 64;
    for (const OverlayBar& bar : overlay.bars) {
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int i = 0; i <= kSegments; ++i) {
        const double t = double(i) / kSegments;
        const Vec3 c = flow::colour_map(t, bar.colour_map);
        const float y = bar.rect.y1 - static_cast<float>(t) * bar.rect.height();
        for (const float x : {bar.rect.x0, bar.rect.x1}) {
          MeshVertex v{};
          ndc(x, y, v.position);
          v.normal[2] = 1;
          for (int k = 0; k < 3; ++k) v.colour[k] = static_cast<float>(c[k]);
          m.vertices.push_back(v);
        }
        if (i > 0) {
          const auto a = base + static_cast<std::uint32_t>(2 * (i - 1));
          for (const std::uint32_t idx : {a, a + 1, a + 3, a, a + 3, a + 2})
            m.indices.push_back(idx);
        }
      }
    }
    for (const OverlayLine& l : overlay.lines) {
      LineVertex a{}, b{};
      ndc(l.x0, l.y0, a.position);
      ndc(l.x1, l.y1, b.position);
      for (int k = 0; k < 3; ++k) a.colour[k] = b.colour[k] = static_cast<float>(l.colour[k]);
      lines.vertices.push_back(a);
      lines.vertices.push_back(b);
    }
    bar.upload(m);
    bar_outline.upload(lines);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  if (epoxy_gl_version() < 33) {
    throw Error("viewer: OpenGL 3.3 is required, the context offers " +
                std::to_string(epoxy_gl_version() / 10) + "." +
                std::to_string(epoxy_gl_version() % 10));
  }
  impl_->mesh_program = link(kMeshVertex, kMeshFragment);
  impl_->line_program = link(kLineVertex, kLineFragment);
  glGenTextures(1, &impl_->checker_texture);
  for (GpuMesh* m : {&impl_->bubbles, &impl_->obstacles, &impl_->walls, &impl_->ribbons,
                     &impl_->tubes, &impl_->bar}) {
    m->create();
  }
  for (GpuLines* l :
       {&impl_->cell_edges, &impl_->domain, &impl_->streamlines, &impl_->bar_outline}) {
    l->create();
  }
}

Renderer::~Renderer() {
  for (GpuMesh* m : {&impl_->bubbles, &impl_->obstacles, &impl_->walls, &impl_->ribbons,
                     &impl_->tubes, &impl_->bar}) {
    m->destroy();
  }
  for (GpuLines* l :
       {&impl_->cell_edges, &impl_->domain, &impl_->streamlines, &impl_->bar_outline}) {
    l->destroy();
  }
  glDeleteTextures(1, &impl_->checker_texture);
  glDeleteProgram(impl_->mesh_program);
  glDeleteProgram(impl_->line_program);
}

void Renderer::upload(const Frame& frame) {
  impl_->bubbles.upload(frame.bubbles);
  impl_->obstacles.upload(frame.obstacles);
  if (frame.walls != impl_->uploaded_walls) {
    impl_->walls.upload(frame.walls ? *frame.walls : Mesh());
    impl_->uploaded_walls = frame.walls;
  }
  impl_->ribbons.upload(frame.ribbons);
  impl_->tubes.upload(frame.tubes);
  impl_->cell_edges.upload(frame.cell_edges);
  impl_->domain.upload(frame.domain);
  impl_->streamlines.upload(frame.streamlines);
  Frame& sum = impl_->summary;
  sum.scalar = frame.scalar;
  sum.colour_array = frame.colour_array;
  sum.colour_map = frame.colour_map;
  sum.scalar_min = frame.scalar_min;
  sum.scalar_max = frame.scalar_max;
  sum.has_traces = frame.has_traces;
  sum.trace_min = frame.trace_min;
  sum.trace_max = frame.trace_max;
}

void Renderer::draw(const Camera& camera, int width, int height, const RenderOptions& options) {
  Impl& r = *impl_;
  r.make_checker(std::max(1, options.checker));
  glViewport(0, 0, width, height);
  glClearColor(static_cast<float>(options.background.x()),
               static_cast<float>(options.background.y()),
               static_cast<float>(options.background.z()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  const Mat4 view = camera.view();
  const Eigen::Matrix4f mvp = to_float(camera.projection(double(width) / height) * view);
  const Eigen::Matrix4f v = to_float(view);

  glUseProgram(r.mesh_program);
  glUniformMatrix4fv(glGetUniformLocation(r.mesh_program, "u_mvp"), 1, GL_FALSE, mvp.data());
  glUniformMatrix4fv(glGetUniformLocation(r.mesh_program, "u_view"), 1, GL_FALSE, v.data());
  glUniform1i(glGetUniformLocation(r.mesh_program, "u_lighting"), options.lighting ? 1 : 0);
  glUniform1i(glGetUniformLocation(r.mesh_program, "u_checker"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, r.checker_texture);
  const GLint texture = glGetUniformLocation(r.mesh_program, "u_texture");
  // Surfaces are pushed back a little so that lines lying on them (framed mode) stay visible.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  const GLint alpha = glGetUniformLocation(r.mesh_program, "u_alpha");
  glUniform1f(alpha, 1.0f);
  const double opacity = std::clamp(options.surroundings_opacity, 0.0, 1.0);
  const bool translucent = opacity < 1.0;
  const auto surroundings = [&] {
    glUniform1i(texture, 0);
    if (options.obstacles) r.obstacles.draw();
    if (options.walls) r.walls.draw();
  };
  if (!translucent) surroundings();
  glUniform1i(texture, options.texture ? 1 : 0);
  r.bubbles.draw();
  glUniform1i(texture, 0);
  if (options.ribbons) r.ribbons.draw();
  if (options.tubes) r.tubes.draw();
  glDisable(GL_POLYGON_OFFSET_FILL);

  glUseProgram(r.line_program);
  glUniformMatrix4fv(glGetUniformLocation(r.line_program, "u_mvp"), 1, GL_FALSE, mvp.data());
  if (options.domain) r.domain.draw();
  if (options.framed) r.cell_edges.draw();
  if (options.streamlines) r.streamlines.draw();

  if (translucent) {
    // Last, blended and without depth writes: one grey blended over itself gives the same
    // colour whatever the order of its layers, so no sorting is needed.
    glUseProgram(r.mesh_program);
    glEnable(GL_BLEND);
    // The framebuffer's alpha stays 1, so PNGs stay opaque.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    glDepthMask(GL_FALSE);
    glUniform1f(alpha, static_cast<float>(opacity));
    surroundings();
    glUniform1f(alpha, 1.0f);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  if (options.colour_bar || options.axes) {
    r.make_overlay_geometry(
        make_overlay(r.summary, camera, width, height, options.colour_bar, options.axes), width,
        height);
    // Screen-space overlay: identity transforms, no depth test, no shading.
    glDisable(GL_DEPTH_TEST);
    const Eigen::Matrix4f id = Eigen::Matrix4f::Identity();
    glUseProgram(r.mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(r.mesh_program, "u_mvp"), 1, GL_FALSE, id.data());
    glUniformMatrix4fv(glGetUniformLocation(r.mesh_program, "u_view"), 1, GL_FALSE, id.data());
    glUniform1i(glGetUniformLocation(r.mesh_program, "u_lighting"), 0);
    glUniform1i(texture, 0);
    glUniform1f(alpha, 1.0f);
    r.bar.draw();
    glUseProgram(r.line_program);
    glUniformMatrix4fv(glGetUniformLocation(r.line_program, "u_mvp"), 1, GL_FALSE, id.data());
    r.bar_outline.draw();
    glEnable(GL_DEPTH_TEST);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

Image read_pixels(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(4 * static_cast<std::size_t>(width) * height);
  std::vector<std::uint8_t> raw(image.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  const std::size_t row = 4 * static_cast<std::size_t>(width);
  for (int y = 0; y < height; ++y) {
    std::copy_n(raw.data() + (height - 1 - y) * row, row, image.rgba.data() + y * row);
  }
  return image;
}

}  // namespace bubbles::viewer
