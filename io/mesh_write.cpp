// OFF and PLY writers of the project's own (the readers are OpenMesh's, io/mesh_io.cpp).
//
// OpenMesh 9's writers cannot hold what a bubble file needs: they store positions as float32 only
// and texture coordinates per vertex only, which splits every vertex on a chart seam into copies
// and leaves the file open along the seams. These writers keep one vertex per surface point,
// positions as float64 by default (PLY `double`, OFF with 17 significant digits, both exact), and
// texture coordinates per face corner (PLY `property list uchar float texcoord`, which MeshLab
// reads as wedge texture coordinates). docs/architecture.md describes the files.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;
using flow::colour_map;

std::string quoted(const std::string& path) {
  return "'" + path + "'";
}

// "off" or "ply" from the path's extension, else IoError.
std::string write_format(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != "off" && ext != "ply") {
    throw IoError("cannot write " + quoted(path) + ": unknown extension '" +
                  fs::path(path).extension().string() + "' (expected .off or .ply)");
  }
  return ext;
}

std::array<unsigned char, 3> to_rgb8(const Vec3& c) {
  auto q = [](double x) {
    return static_cast<unsigned char>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0));
  };
  return {q(c.x()), q(c.y()), q(c.z())};
}

// Everything one file holds, indexed like its vertices and triangles.
struct MeshToWrite {
  const std::vector<Vec3>* positions = nullptr;
  const std::vector<Tri>* triangles = nullptr;
  std::vector<Vec3> normals;                          // empty: none
  std::vector<std::array<unsigned char, 3>> colours;  // empty: none
  std::vector<std::array<Vec2, 3>> corner_uv;         // per triangle corner; empty: none
  std::vector<std::int32_t> bubble_id;                // empty: none
  std::vector<std::pair<std::string, std::vector<float>>> scalars;  // per vertex
};

// Area-weighted vertex normals, unit length (zero where every incident triangle is degenerate).
std::vector<Vec3> vertex_normals(const std::vector<Vec3>& p, const std::vector<Tri>& tris) {
  std::vector<Vec3> n(p.size(), Vec3::Zero());
  for (const Tri& t : tris) {
    const Vec3 w = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += w;
  }
  for (Vec3& v : n) {
    const double len = v.norm();
    v = len > 0 ? Vec3(v / len) : Vec3::Zero();
  }
  return n;
}

class Bytes {
 public:
  explicit Bytes(std::string& out) : out_(out) {}
  template <typename T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void text(const char* fmt, double v) {
    char buf[40];
    const int n = std::snprintf(buf, sizeof buf, fmt, v);
    out_.append(buf, static_cast<std::size_t>(n));
  }
  void add(const std::string& s) { out_ += s; }
  void add(char c) { out_ += c; }

 private:
  std::string& out_;
};

// %.17g round-trips every double, %.9g every float.
const char* real_format(PositionPrecision p) {
  return p == PositionPrecision::float64 ? "%.17g" : "%.9g";
}

std::string ply_text(const MeshToWrite& m, const ExportOptions& o) {
  const auto& pos = *m.positions;
  const auto& tris = *m.triangles;
  const bool f64 = o.precision == PositionPrecision::float64;
  std::string out;
  out.reserve(64 * pos.size() + 48 * tris.size() + 1024);
  Bytes b(out);
  b.add(std::string("ply\nformat ") + (o.binary ? "binary_little_endian" : "ascii") + " 1.0\n");
  b.add("comment written by bubbles (stream bubbles)\n");
  b.add("element vertex " + std::to_string(pos.size()) + "\n");
  const std::string real = f64 ? "double" : "float";
  for (const char* c : {"x", "y", "z"}) b.add("property " + real + " " + c + "\n");
  if (!m.normals.empty()) b.add("property float nx\nproperty float ny\nproperty float nz\n");
  if (!m.colours.empty()) b.add("property uchar red\nproperty uchar green\nproperty uchar blue\n");
  if (!m.bubble_id.empty()) b.add("property int bubble_id\n");
  for (const auto& s : m.scalars) b.add("property float " + s.first + "\n");
  b.add("element face " + std::to_string(tris.size()) + "\n");
  b.add("property list uchar int vertex_indices\n");
  if (!m.corner_uv.empty()) b.add("property list uchar float texcoord\n");
  b.add("end_header\n");
  const char* fmt = real_format(o.precision);
  for (std::size_t v = 0; v < pos.size(); ++v) {
    if (o.binary) {
      for (int k = 0; k < 3; ++k) {
        if (f64)
          b.put<double>(pos[v][k]);
        else
          b.put<float>(static_cast<float>(pos[v][k]));
      }
      if (!m.normals.empty()) {
        for (int k = 0; k < 3; ++k) b.put<float>(static_cast<float>(m.normals[v][k]));
      }
      if (!m.colours.empty()) {
        for (int k = 0; k < 3; ++k) b.put<unsigned char>(m.colours[v][k]);
      }
      if (!m.bubble_id.empty()) b.put<std::int32_t>(m.bubble_id[v]);
      for (const auto& s : m.scalars) b.put<float>(s.second[v]);
    } else {
      for (int k = 0; k < 3; ++k) {
        if (k) b.add(' ');
        b.text(fmt, f64 ? pos[v][k] : static_cast<double>(static_cast<float>(pos[v][k])));
      }
      if (!m.normals.empty()) {
        for (int k = 0; k < 3; ++k) {
          b.add(' ');
          b.text("%.9g", static_cast<float>(m.normals[v][k]));
        }
      }
      if (!m.colours.empty()) {
        for (int k = 0; k < 3; ++k) b.add(" " + std::to_string(m.colours[v][k]));
      }
      if (!m.bubble_id.empty()) b.add(" " + std::to_string(m.bubble_id[v]));
      for (const auto& s : m.scalars) {
        b.add(' ');
        b.text("%.9g", s.second[v]);
      }
      b.add('\n');
    }
  }
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (o.binary) {
      b.put<unsigned char>(3);
      for (int k = 0; k < 3; ++k) b.put<std::int32_t>(tris[t][k]);
      if (!m.corner_uv.empty()) {
        b.put<unsigned char>(6);
        for (int k = 0; k < 3; ++k) {
          b.put<float>(static_cast<float>(m.corner_uv[t][k].x()));
          b.put<float>(static_cast<float>(m.corner_uv[t][k].y()));
        }
      }
    } else {
      b.add("3 " + std::to_string(tris[t][0]) + " " + std::to_string(tris[t][1]) + " " +
            std::to_string(tris[t][2]));
      if (!m.corner_uv.empty()) {
        b.add(" 6");
        for (int k = 0; k < 3; ++k) {
          for (int c = 0; c < 2; ++c) {
            b.add(' ');
            b.text("%.9g", static_cast<float>(m.corner_uv[t][k][c]));
          }
        }
      }
      b.add('\n');
    }
  }
  return out;
}

// OFF holds positions and, optionally, RGB colours (COFF); no normals or texture coordinates
// (OFF has per-vertex ones only, which would need seam copies).
std::string off_text(const MeshToWrite& m, const ExportOptions& o) {
  const auto& pos = *m.positions;
  const auto& tris = *m.triangles;
  std::string out;
  out.reserve(64 * pos.size() + 24 * tris.size() + 64);
  Bytes b(out);
  b.add(m.colours.empty() ? "OFF\n" : "COFF\n");
  b.add(std::to_string(pos.size()) + " " + std::to_string(tris.size()) + " 0\n");
  const char* fmt = real_format(o.precision);
  const bool f64 = o.precision == PositionPrecision::float64;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      if (k) b.add(' ');
      b.text(fmt, f64 ? pos[v][k] : static_cast<double>(static_cast<float>(pos[v][k])));
    }
    if (!m.colours.empty()) {
      for (int k = 0; k < 3; ++k) b.add(" " + std::to_string(m.colours[v][k]));
      b.add(" 255");
    }
    b.add('\n');
  }
  for (const Tri& t : tris) {
    b.add("3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
          "\n");
  }
  return out;
}

void write_mesh_file(const std::string& path, const std::string& format, const MeshToWrite& m,
                     const ExportOptions& o) {
  write_file_atomically(path, format == "ply" ? ply_text(m, o) : off_text(m, o));
}

void check_inputs(const std::string& fn, const std::vector<Vec3>& positions,
                  const std::vector<Tri>& triangles, const ExportOptions& options) {
  const int n = static_cast<int>(positions.size());
  for (int v = 0; v < n; ++v) {
    if (!positions[v].allFinite()) {
      throw InvalidInput(fn + ": position " + std::to_string(v) + " is not finite");
    }
    if (options.precision == PositionPrecision::float32) {
      for (int k = 0; k < 3; ++k) {
        if (std::abs(positions[v][k]) > std::numeric_limits<float>::max()) {
          throw InvalidInput(fn + ": position " + std::to_string(v) + " does not fit float32");
        }
      }
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Tri& tri = triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= n) {
        throw InvalidInput(fn + ": triangle " + std::to_string(t) + " refers to vertex " +
                           std::to_string(tri[k]) + " of " + std::to_string(n));
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      throw InvalidInput(fn + ": triangle " + std::to_string(t) + " repeats a vertex");
    }
  }
  if (!options.scalar.empty()) {
    if (options.scalar.size() != positions.size()) {
      throw InvalidInput(fn + ": " + std::to_string(options.scalar.size()) + " scalars given for " +
                         std::to_string(n) + " vertices");
    }
    if (!(options.scalar_max > options.scalar_min)) {
      throw InvalidInput(fn + ": scalar_max (" + std::to_string(options.scalar_max) +
                         ") must exceed scalar_min (" + std::to_string(options.scalar_min) + ")");
    }
    for (std::size_t v = 0; v < options.scalar.size(); ++v) {
      if (std::isnan(options.scalar[v])) {
        throw InvalidInput(fn + ": scalar " + std::to_string(v) + " is NaN");
      }
    }
    colour_map(0.0, options.colour_map);  // rejects an unknown map name up front
  }
}

std::vector<std::array<unsigned char, 3>> colours_of(const std::vector<double>& scalar,
                                                     const ExportOptions& o) {
  std::vector<std::array<unsigned char, 3>> c;
  c.reserve(scalar.size());
  const double span = o.scalar_max - o.scalar_min;
  for (double s : scalar) c.push_back(to_rgb8(colour_map((s - o.scalar_min) / span, o.colour_map)));
  return c;
}

const geometry::TopologyLevel* level_with(const geometry::SurfaceTopology& topology,
                                          std::size_t vertices) {
  for (const auto& l : topology.levels) {
    if (static_cast<std::size_t>(l.n_vertices) == vertices) return &l;
  }
  return nullptr;
}

// One closed or open triangle mesh to `path`, with texture coordinates per corner when `uv` is
// given (PLY only); `fn` names the caller in errors.
void write_triangles(const char* fn, const std::string& path, const std::vector<Vec3>& positions,
                     const std::vector<Tri>& triangles,
                     const std::vector<std::array<Vec2, 3>>* uv, const ExportOptions& options) {
  const std::string format = write_format(path);
  check_inputs(std::string(fn) + " " + quoted(path), positions, triangles, options);
  MeshToWrite m;
  m.positions = &positions;
  m.triangles = &triangles;
  if (options.normals && format == "ply") m.normals = vertex_normals(positions, triangles);
  if (!options.scalar.empty()) m.colours = colours_of(options.scalar, options);
  if (uv != nullptr && options.tex_coords && format == "ply") m.corner_uv = *uv;
  write_mesh_file(path, format, m, options);
}

}  // namespace

std::vector<Vec3> as_written(const std::vector<Vec3>& positions, PositionPrecision precision) {
  if (precision == PositionPrecision::float64) return positions;
  std::vector<Vec3> out(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    for (int k = 0; k < 3; ++k)
      out[v][k] = static_cast<double>(static_cast<float>(positions[v][k]));
  }
  return out;
}

void write_surface(const std::string& path, const geometry::SurfaceTopology& topology,
                   const std::vector<Vec3>& positions, const ExportOptions& options) {
  const geometry::TopologyLevel* level = level_with(topology, positions.size());
  if (level == nullptr) {
    std::string counts;
    for (const auto& l : topology.levels) {
      counts += (counts.empty() ? "" : ", ") + std::to_string(l.n_vertices);
    }
    throw InvalidInput("write_surface " + quoted(path) + ": " + std::to_string(positions.size()) +
                       " positions match no level of the depth-" + std::to_string(topology.depth) +
                       " topology (" + counts + " vertices)");
  }
  write_triangles("write_surface", path, positions, level->triangles, &level->tex_coords, options);
}

void write_surface(const std::string& path, const geometry::Surface& surface,
                   const ExportOptions& options) {
  if (!geometry::is_adaptive(surface)) {
    write_surface(path, geometry::surface_topology(surface.depth), surface.positions, options);
    return;
  }
  if (surface.tex_coords.size() != surface.triangles.size()) {
    throw InvalidInput("write_surface " + quoted(path) + ": " +
                       std::to_string(surface.tex_coords.size()) + " texture coordinate triples for " +
                       std::to_string(surface.triangles.size()) + " triangles");
  }
  write_triangles("write_surface", path, surface.positions, surface.triangles,
                  &surface.tex_coords, options);
}

void write_mesh(const std::string& path, const std::vector<Vec3>& positions,
                const std::vector<Tri>& triangles, const ExportOptions& options) {
  write_triangles("write_mesh", path, positions, triangles, nullptr, options);
}

void write_bubbles(const std::string& path, const geometry::SurfaceTopology& topology,
                   const BubbleMeshes& bubbles, const ExportOptions& options) {
  const std::string format = write_format(path);
  const std::string fn = "write_bubbles " + quoted(path);
  const std::size_t nb = bubbles.positions.size();
  if (bubbles.ids.size() != nb) {
    throw InvalidInput(fn + ": " + std::to_string(bubbles.ids.size()) + " ids for " +
                       std::to_string(nb) + " bubbles");
  }
  if ((!bubbles.triangles.empty() && bubbles.triangles.size() != nb) ||
      bubbles.tex_coords.size() != bubbles.triangles.size()) {
    throw InvalidInput(fn + ": " + std::to_string(bubbles.triangles.size()) +
                       " triangle lists and " + std::to_string(bubbles.tex_coords.size()) +
                       " texture coordinate lists for " + std::to_string(nb) + " bubbles");
  }
  if (!options.scalar.empty()) {
    throw InvalidInput(fn + ": options.scalar must be empty (colour by a bubble scalar instead)");
  }
  static const char* const kReserved[] = {"x",
                                          "y",
                                          "z",
                                          "nx",
                                          "ny",
                                          "nz",
                                          "red",
                                          "green",
                                          "blue",
                                          "s",
                                          "t",
                                          "texcoord",
                                          "vertex_indices",
                                          "bubble_id"};
  // Per-bubble scalars first, then per-vertex ones: one namespace of PLY properties.
  std::vector<const std::string*> names;
  for (const BubbleScalar& sc : bubbles.scalars) names.push_back(&sc.name);
  for (const VertexScalar& sc : bubbles.vertex_scalars) names.push_back(&sc.name);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& name = *names[k];
    const std::string what = fn + ": scalar '" + name + "'";
    bool valid = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
    for (char c : name) valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!valid) throw InvalidInput(what + " is not a valid PLY property name");
    for (const char* r : kReserved) {
      if (name == r) throw InvalidInput(what + " clashes with a standard PLY property");
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (*names[j] == name) throw InvalidInput(what + " is given twice");
    }
  }
  const BubbleScalar* colour = nullptr;
  for (const BubbleScalar& sc : bubbles.scalars) {
    if (sc.values.size() != nb) {
      throw InvalidInput(fn + ": scalar '" + sc.name + "' has " + std::to_string(sc.values.size()) +
                         " values for " + std::to_string(nb) + " bubbles");
    }
    if (sc.name == bubbles.colour_by) colour = &sc;
  }
  const VertexScalar* vertex_colour = nullptr;
  for (const VertexScalar& sc : bubbles.vertex_scalars)
    if (sc.name == bubbles.colour_by) vertex_colour = &sc;
  if (!bubbles.colour_by.empty() && colour == nullptr && vertex_colour == nullptr) {
    throw InvalidInput(fn + ": colour_by '" + bubbles.colour_by + "' names no scalar");
  }
  // One mesh of all bubbles; bubble b's vertices follow bubble b-1's.
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  MeshToWrite m;
  std::vector<int> vertex_bubble;
  ExportOptions opts = options;
  for (std::size_t b = 0; b < nb; ++b) {
    const std::vector<Vec3>* p = bubbles.positions[b];
    if (p == nullptr)
      throw InvalidInput(fn + ": positions of bubble " + std::to_string(b) + " are null");
    if (bubbles.ids[b] < std::numeric_limits<std::int32_t>::min() ||
        bubbles.ids[b] > std::numeric_limits<std::int32_t>::max()) {
      throw InvalidInput(fn + ": id " + std::to_string(bubbles.ids[b]) + " of bubble " +
                         std::to_string(b) + " does not fit the PLY int bubble_id");
    }
    const bool own = !bubbles.triangles.empty() && bubbles.triangles[b] != nullptr;
    const geometry::TopologyLevel* level = own ? nullptr : level_with(topology, p->size());
    if (!own && level == nullptr) {
      throw InvalidInput(fn + ": bubble " + std::to_string(b) + " has " +
                         std::to_string(p->size()) +
                         " positions, which match no level of the depth-" +
                         std::to_string(topology.depth) + " topology");
    }
    const std::vector<Tri>& tris = own ? *bubbles.triangles[b] : level->triangles;
    const std::vector<std::array<Vec2, 3>>* uv = own ? bubbles.tex_coords[b] : &level->tex_coords;
    if (uv == nullptr || uv->size() != tris.size()) {
      throw InvalidInput(fn + ": bubble " + std::to_string(b) +
                         " has its own triangles but not one texture coordinate triple each");
    }
    const int offset = static_cast<int>(positions.size());
    for (const Tri& t : tris) {
      for (int k : t) {
        if (k < 0 || static_cast<std::size_t>(k) >= p->size()) {
          throw InvalidInput(fn + ": bubble " + std::to_string(b) + ": a triangle names vertex " +
                             std::to_string(k) + " of " + std::to_string(p->size()));
        }
      }
      triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    }
    positions.insert(positions.end(), p->begin(), p->end());
    vertex_bubble.insert(vertex_bubble.end(), p->size(), static_cast<int>(b));
    if (options.tex_coords && format == "ply") {
      m.corner_uv.insert(m.corner_uv.end(), uv->begin(), uv->end());
    }
    if (colour != nullptr) opts.scalar.insert(opts.scalar.end(), p->size(), colour->values[b]);
  }
  for (const VertexScalar& sc : bubbles.vertex_scalars) {
    if (sc.values.size() != positions.size()) {
      throw InvalidInput(fn + ": vertex scalar '" + sc.name + "' has " +
                         std::to_string(sc.values.size()) + " values for " +
                         std::to_string(positions.size()) + " vertices");
    }
  }
  check_inputs(fn, positions, triangles, opts);
  m.positions = &positions;
  m.triangles = &triangles;
  if (options.normals && format == "ply") m.normals = vertex_normals(positions, triangles);
  if (colour != nullptr) m.colours = colours_of(opts.scalar, opts);
  if (vertex_colour != nullptr) {
    if (!(options.scalar_max > options.scalar_min))
      throw InvalidInput(fn + ": scalar_max must exceed scalar_min");
    const flow::ColourRange range{options.scalar_min, options.scalar_max};
    m.colours.reserve(positions.size());
    for (const double v : vertex_colour->values)
      m.colours.push_back(to_rgb8(flow::colour_of(v, range, options.colour_map)));
  }
  if (format == "ply") {
    m.bubble_id.reserve(positions.size());
    for (int b : vertex_bubble) m.bubble_id.push_back(static_cast<std::int32_t>(bubbles.ids[b]));
    for (const BubbleScalar& sc : bubbles.scalars) {
      std::vector<float> v;
      v.reserve(positions.size());
      for (int b : vertex_bubble) v.push_back(static_cast<float>(sc.values[b]));
      m.scalars.emplace_back(sc.name, std::move(v));
    }
    for (const VertexScalar& sc : bubbles.vertex_scalars)
      m.scalars.emplace_back(sc.name, std::vector<float>(sc.values.begin(), sc.values.end()));
  }
  write_mesh_file(path, format, m, opts);
}

}  // namespace bubbles::io
