#include "viewer/frame.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <tuple>

#include "flow/bubble_surface.h"
#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/spline_bubble.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "viewer/frame_arrays.h"
#include "viewer/frame_parts.h"

namespace bubbles::viewer {
namespace {

using detail::add_line;
using detail::set3;

// The finest level of a depth split along the texture atlas's chart seams: GPU vertices carry
// one uv each, so a topology vertex on a seam appears once per chart (files instead keep one
// vertex per surface point with per-corner coordinates, docs/architecture.md).
struct Layout {
  std::vector<int> source;  // topology vertex of each render vertex
  std::vector<geometry::Vec2> uv;
  std::vector<std::uint32_t> indices;  // 3 per finest triangle, into the render vertices
  int n_topology_vertices = 0;
};

// The layout of a surface's triangles and per-corner texture coordinates (a depth's finest
// level, or an adaptive surface's own).
Layout make_layout(int n_vertices, const std::vector<geometry::Tri>& triangles,
                   const std::vector<std::array<geometry::Vec2, 3>>& tex_coords) {
  Layout l;
  l.n_topology_vertices = n_vertices;
  std::map<std::tuple<int, double, double>, std::uint32_t> index;
  l.indices.reserve(3 * triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = triangles[t][k];
      const geometry::Vec2& uv = tex_coords[t][k];
      const auto key = std::make_tuple(v, uv.x(), uv.y());
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, static_cast<std::uint32_t>(l.source.size())).first;
        l.source.push_back(v);
        l.uv.push_back(uv);
      }
      l.indices.push_back(it->second);
    }
  }
  return l;
}

void add_box_edges(Lines& lines, const Box& box, const Vec3& colour) {
  std::array<Vec3, 8> c;
  for (std::size_t i = 0; i < 8; ++i) {
    // The unit cube's corners (the one corner order), scaled to the box.
    const auto& uvw = geometry::kUnitCubeCorners[i];
    c[i] = Vec3(uvw[0] ? box.hi.x() : box.lo.x(), uvw[1] ? box.hi.y() : box.lo.y(),
                uvw[2] ? box.hi.z() : box.lo.z());
  }
  for (const auto& e : geometry::kHexEdges) add_line(lines, c[e[0]], c[e[1]], colour);
}

// The 12 hex edges of every bubble (framed mode).
void fill_cell_edges(const std::vector<flow::RecordedBubble>& bubbles, Frame& out) {
  out.cell_edges.vertices.clear();
  out.cell_edges.vertices.reserve(bubbles.size() * 24);
  const Vec3 edge_colour(0.08, 0.08, 0.08);
  for (const flow::RecordedBubble& b : bubbles) {
    for (const auto& e : geometry::kHexEdges) {
      add_line(out.cell_edges, b.cell.corners[e[0]], b.cell.corners[e[1]], edge_colour);
    }
  }
}

// The spline bubbles' vertex buffer: smooth area-weighted normals, one colour a bubble but
// kOutsideColour at the vertices outside[b] lists, uv 0. Every spline of one depth has the same
// size, so bubble b's triangles start at b * ni.
void fill_splines(const std::vector<flow::RecordedBubble>& bubbles, int depth,
                  const std::vector<geometry::SplineBubble>& splines,
                  const std::vector<std::vector<int>>& outside, Frame& out,
                  const std::vector<double>* values) {
  const std::size_t nb = bubbles.size();
  const std::size_t nv = nb ? splines[0].positions.size() : 0;
  const std::size_t ni = nb ? 3 * splines[0].triangles.size() : 0;
  if (values && values->size() < nb * nv) {
    throw InvalidInput("fill_splines: " + std::to_string(values->size()) + " vertex values for " +
                       std::to_string(nb * nv) + " vertices");
  }
  out.depth = depth;
  out.surface_kind = SurfaceKind::spline;
  out.drawn_bubbles = bubbles;
  out.bubbles.vertices.resize(nb * nv);
  out.bubbles.indices.resize(nb * ni);
  out.first_index.resize(nb + 1);
  for (std::size_t b = 0; b <= nb; ++b) out.first_index[b] = static_cast<std::uint32_t>(b * ni);
  tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
    const geometry::SplineBubble& s = splines[b];
    std::vector<Vec3> normals(nv, Vec3::Zero());
    for (const auto& t : s.triangles) {
      const Vec3 n =
          (s.positions[t[1]] - s.positions[t[0]]).cross(s.positions[t[2]] - s.positions[t[0]]);
      for (int k = 0; k < 3; ++k) normals[t[k]] += n;
    }
    const Vec3 colour = frame_colour(out, bubble_scalar(bubbles[b], out.scalar));
    MeshVertex* dst = out.bubbles.vertices.data() + b * nv;
    for (std::size_t i = 0; i < nv; ++i) {
      set3(dst[i].position, s.positions[i]);
      const double len = normals[i].norm();
      set3(dst[i].normal, len > 0 ? Vec3(normals[i] / len) : Vec3(Vec3::UnitZ()));
      set3(dst[i].colour, values ? frame_colour(out, (*values)[b * nv + i]) : colour);
      dst[i].uv[0] = dst[i].uv[1] = 0.0f;
    }
    for (const int v : outside[b]) std::copy(kOutsideColour, kOutsideColour + 3, dst[v].colour);
    std::uint32_t* idx = out.bubbles.indices.data() + b * ni;
    const auto base = static_cast<std::uint32_t>(b * nv);
    for (const auto& t : s.triangles) {
      for (int k = 0; k < 3; ++k) *idx++ = base + static_cast<std::uint32_t>(t[k]);
    }
  });
  fill_cell_edges(bubbles, out);
}

}  // namespace

const char* to_string(SurfaceKind k) {
  return k == SurfaceKind::spline ? "spline" : "bubble";
}

double bubble_scalar(const flow::RecordedBubble& b, ColourScalar s) {
  return flow::scalar_value(s, b.volume, b.initial_volume, b.speed);
}

Vec3 frame_colour(const Frame& frame, double value) {
  return flow::colour_of(value, {frame.scalar_min, frame.scalar_max}, frame.colour_map);
}

int pick_bubble(const Frame& frame, const Vec3& origin, const Vec3& direction, double* distance) {
  int best = -1;
  double best_t = INFINITY;
  const auto& verts = frame.bubbles.vertices;
  const auto at = [&](std::uint32_t i) {
    const float* p = verts[i].position;
    return Vec3(p[0], p[1], p[2]);
  };
  for (std::size_t b = 0; b < frame.drawn_bubbles.size(); ++b) {
    // Slab test against the cell's bounds first: the surface lies inside its cell.
    Box box;
    for (const Vec3& c : frame.drawn_bubbles[b].cell.corners) box.add(c);
    double t0 = 0, t1 = best_t;
    for (int k = 0; k < 3; ++k) {
      const double inv = 1.0 / direction[k];
      double a = (box.lo[k] - origin[k]) * inv, z = (box.hi[k] - origin[k]) * inv;
      if (a > z) std::swap(a, z);
      t0 = std::max(t0, a);
      t1 = std::min(t1, z);
    }
    if (!(t0 <= t1)) continue;
    // Moller-Trumbore over the bubble's triangles.
    for (std::uint32_t i = frame.first_index[b]; i < frame.first_index[b + 1]; i += 3) {
      const Vec3 p0 = at(frame.bubbles.indices[i]), p1 = at(frame.bubbles.indices[i + 1]),
                 p2 = at(frame.bubbles.indices[i + 2]);
      const Vec3 e1 = p1 - p0, e2 = p2 - p0, q = direction.cross(e2);
      const double det = e1.dot(q);
      if (std::abs(det) < 1e-300) continue;
      const Vec3 s = origin - p0;
      const double u = s.dot(q) / det;
      if (u < 0 || u > 1) continue;
      const Vec3 r = s.cross(e1);
      const double v = direction.dot(r) / det;
      if (v < 0 || u + v > 1) continue;
      const double t = e2.dot(r) / det;
      if (t > 0 && t < best_t) {
        best_t = t;
        best = static_cast<int>(b);
      }
    }
  }
  if (distance) *distance = best_t;
  return best;
}

Mesh flat_mesh(const std::vector<Vec3>& positions, const std::vector<geometry::Tri>& triangles,
               const Vec3& colour) {
  Mesh m;
  m.vertices.reserve(3 * triangles.size());
  m.indices.reserve(3 * triangles.size());
  for (const auto& t : triangles) {
    const Vec3 n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    const double len = n.norm();
    if (!(len > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      MeshVertex mv{};
      set3(mv.position, positions[t[k]]);
      set3(mv.normal, n / len);
      set3(mv.colour, colour);
      m.indices.push_back(static_cast<std::uint32_t>(m.vertices.size()));
      m.vertices.push_back(mv);
    }
  }
  return m;
}

Box recording_bounds(const flow::Recording& recording) {
  Box box;
  for (int k = 0; k < recording.size(); ++k) {
    for (const flow::RecordedBubble& b : recording.step(k)) {
      for (const Vec3& c : b.cell.corners) box.add(c);
    }
  }
  return box;
}

struct FrameBuilder::Impl {
  struct Scratch {
    geometry::SurfaceWorkspace work;
    std::vector<Vec3> normals;
  };
  std::mutex layout_mutex;
  std::map<int, Layout> layouts;
  std::vector<Layout> adaptive_layouts;     // per drawn bubble whose surface is adaptive
  std::vector<const Layout*> bubble_layouts;  // per drawn bubble
  tbb::enumerable_thread_specific<Scratch> scratch;
  std::vector<geometry::Surface> surfaces;
  std::vector<geometry::SplineBubble> splines;
  std::vector<std::vector<int>> outside;    // per spline: its vertices outside the cell
  std::vector<std::uint32_t> first_vertex;  // per drawn bubble, then the total
  std::vector<std::size_t> first_value;     // per drawn bubble: its first surface vertex's value
  // Colouring by a point array: the drawn surfaces, their sampled values, the run's ranges.
  std::vector<const std::vector<Vec3>*> sampled;
  std::vector<std::size_t> one_array;
  std::vector<std::vector<double>> vertex_values;
  ArrayRanges array_ranges;

  const Layout& layout(int depth) {
    const std::lock_guard<std::mutex> lock(layout_mutex);
    auto it = layouts.find(depth);
    if (it == layouts.end()) {
      const geometry::TopologyLevel& level = geometry::surface_topology(depth).finest();
      it = layouts.emplace(depth, make_layout(level.n_vertices, level.triangles, level.tex_coords))
               .first;
    }
    return it->second;
  }
};

FrameBuilder::FrameBuilder() : impl_(std::make_unique<Impl>()) {}
FrameBuilder::~FrameBuilder() = default;

const std::vector<geometry::Surface>& FrameBuilder::surfaces() const {
  return impl_->surfaces;
}

void FrameBuilder::fill_bubbles(const std::vector<flow::RecordedBubble>& bubbles, int depth,
                                const std::vector<geometry::Surface>& surfaces, Frame& out,
                                const std::vector<double>* values) {
  if (surfaces.size() < bubbles.size()) {
    throw InvalidInput("FrameBuilder::fill_bubbles: " + std::to_string(surfaces.size()) +
                       " surfaces for " + std::to_string(bubbles.size()) + " bubbles");
  }
  std::vector<std::size_t>& first_value = impl_->first_value;
  first_value.assign(1, 0);
  for (std::size_t b = 0; b < bubbles.size(); ++b)
    first_value.push_back(first_value.back() + surfaces[b].positions.size());
  if (values && values->size() < first_value.back()) {
    throw InvalidInput("FrameBuilder::fill_bubbles: " + std::to_string(values->size()) +
                       " vertex values for " + std::to_string(first_value.back()) + " vertices");
  }
  // Each bubble at its own surface's depth (multi-resolution): offsets by prefix sums.
  const std::size_t nb = bubbles.size();
  out.depth = depth;
  out.surface_kind = SurfaceKind::bubble;
  out.drawn_bubbles = bubbles;
  out.first_index.resize(nb + 1);
  impl_->first_vertex.resize(nb + 1);
  out.first_index[0] = 0;
  impl_->first_vertex[0] = 0;
  // An adaptive surface has a layout of its own (made here, per frame); a uniform one its
  // depth's, made once.
  std::vector<Layout>& own = impl_->adaptive_layouts;
  own.resize(nb);
  std::vector<const Layout*>& layouts = impl_->bubble_layouts;
  layouts.resize(nb);
  tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
    const geometry::Surface& s = surfaces[b];
    if (geometry::is_adaptive(s)) {
      own[b] = make_layout(static_cast<int>(s.positions.size()), s.triangles, s.tex_coords);
      layouts[b] = &own[b];
    } else {
      layouts[b] = &impl_->layout(s.depth);
    }
  });
  for (std::size_t b = 0; b < nb; ++b) {
    const Layout& layout = *layouts[b];
    out.first_index[b + 1] = out.first_index[b] + static_cast<std::uint32_t>(layout.indices.size());
    impl_->first_vertex[b + 1] =
        impl_->first_vertex[b] + static_cast<std::uint32_t>(layout.source.size());
  }
  out.bubbles.vertices.resize(impl_->first_vertex[nb]);
  out.bubbles.indices.resize(out.first_index[nb]);

  tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
    const Layout& layout = *layouts[b];
    const auto& triangles = geometry::surface_triangles(surfaces[b]);
    const std::size_t nv = layout.source.size(), ni = layout.indices.size();
    const std::vector<Vec3>& p = surfaces[b].positions;
    std::vector<Vec3>& normals = impl_->scratch.local().normals;
    normals.assign(static_cast<std::size_t>(layout.n_topology_vertices), Vec3::Zero());
    for (const auto& t : triangles) {
      const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);  // area-weighted
      normals[t[0]] += n;
      normals[t[1]] += n;
      normals[t[2]] += n;
    }
    const Vec3 colour = frame_colour(out, bubble_scalar(bubbles[b], out.scalar));
    const double* value = values ? values->data() + first_value[b] : nullptr;
    MeshVertex* dst = out.bubbles.vertices.data() + impl_->first_vertex[b];
    for (std::size_t i = 0; i < nv; ++i) {
      const int v = layout.source[i];
      set3(dst[i].position, p[v]);
      const double len = normals[v].norm();
      set3(dst[i].normal, len > 0 ? Vec3(normals[v] / len) : Vec3(Vec3::UnitZ()));
      set3(dst[i].colour, value ? frame_colour(out, value[v]) : colour);
      dst[i].uv[0] = static_cast<float>(layout.uv[i].x());
      dst[i].uv[1] = static_cast<float>(layout.uv[i].y());
    }
    std::uint32_t* idx = out.bubbles.indices.data() + out.first_index[b];
    const std::uint32_t base = impl_->first_vertex[b];
    for (std::size_t i = 0; i < ni; ++i) idx[i] = base + layout.indices[i];
  });

  fill_cell_edges(bubbles, out);
}

const std::vector<double>& FrameBuilder::colour_by_array(const flow::Recording& recording, int step,
                                                         const geometry::SurfaceOptions& surface,
                                                         const FrameOptions& options, Frame& out) {
  // Point array colouring (docs/scenes.md, colour.array): the drawn surfaces' vertex values,
  // and the range of the step or, kept per step in array_ranges, of the run.
  Impl& m = *impl_;
  const std::size_t k = colour_array_index(options);
  m.sampled.clear();
  if (options.surface_kind == SurfaceKind::spline) {
    for (const geometry::SplineBubble& s : m.splines) m.sampled.push_back(&s.positions);
  } else {
    for (const geometry::Surface& s : m.surfaces) m.sampled.push_back(&s.positions);
  }
  m.one_array.assign(1, k);
  options.point_arrays->sample_surfaces(m.one_array, m.sampled, m.vertex_values);
  ValueRange seen;
  for (const double v : m.vertex_values[0]) seen.see(v);
  if (!options.range_per_step)
    seen =
        m.array_ranges.run_range(recording, options.point_arrays, k, surface, options, step, seen);
  const flow::ColourRange range =
      flow::colour_range(options.scalar_min, options.scalar_max, seen.lo, seen.hi);
  out.scalar_min = range.min;
  out.scalar_max = range.max;
  return m.vertex_values[0];
}

void FrameBuilder::build(const flow::Recording& recording, int step,
                         const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
                         const Box& domain, const geometry::SurfaceOptions& surface,
                         const FrameOptions& options, Frame& out) {
  if (step < 0 || step >= recording.size()) {
    throw InvalidInput("FrameBuilder::build: step " + std::to_string(step) + " is not in the " +
                       std::to_string(recording.size()) + " recorded steps");
  }
  if (options.ribbon_edge < 0 || options.ribbon_edge > 11) {
    throw InvalidInput("ribbon edge " + std::to_string(options.ribbon_edge) + " is not in 0..11");
  }
  if (options.tube_face < 0 || options.tube_face > 5) {
    throw InvalidInput("tube face " + std::to_string(options.tube_face) + " is not in 0..5");
  }
  flow::colour_map(0.0, options.colour_map);  // rejects an unknown map before any work
  const flow::RecordedStep bubbles = recording.step(step);
  out.step = recording.step_index(step);
  out.time = recording.time(step);

  const std::size_t n = bubbles.size();
  const bool spline = options.surface_kind == SurfaceKind::spline;
  std::vector<flow::RecordedBubble> drawn;
  out.must_break.clear();
  out.leaves_cell.clear();
  out.vertices_outside = 0;
  if (spline) {
    // The spline has no validity condition: every bubble is drawn.
    if (surface.depth < 0 || surface.depth + 1 > geometry::kMaxSplineDepth) {
      throw InvalidInput("spline display: depth " + std::to_string(surface.depth) +
                         " is outside 0.." + std::to_string(geometry::kMaxSplineDepth - 1));
    }
    impl_->surfaces.clear();  // surfaces() is of bubble builds only
    impl_->splines.resize(n);
    impl_->outside.resize(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t b) {
      const geometry::SplineBubble& s = impl_->splines[b] =
          geometry::spline_bubble(bubbles[b].cell, surface.depth + 1);
      geometry::VerifyOptions vo;
      vo.max_listed = static_cast<int>(s.positions.size());
      vo.check_self_intersection = false;
      impl_->outside[b] =
          geometry::verify_surface(s.positions, s.triangles, bubbles[b].cell, vo).outside_vertices;
    });
    drawn.assign(bubbles.begin(), bubbles.end());
    for (std::size_t b = 0; b < n; ++b) {
      if (!impl_->outside[b].empty()) out.leaves_cell.push_back(bubbles[b].id);
      out.vertices_outside += static_cast<int>(impl_->outside[b].size());
    }
  } else {
    // Surfaces in parallel, one workspace per thread, by the one rule (flow/bubble_surface.h):
    // a cell that cannot be faired is drawn as its control surface and listed in must_break.
    geometry::SurfaceOptions so = surface;
    so.observer = nullptr;
    impl_->surfaces.resize(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t b) {
      geometry::SurfaceOptions own = so;  // a bubble's own depth, when it has one
      const auto d = options.bubble_depth.find(bubbles[b].id);
      if (d != options.bubble_depth.end()) own.depth = d->second;
      flow::bubble_surface(bubbles[b].cell, own, impl_->scratch.local().work, impl_->surfaces[b]);
    });
    drawn.assign(bubbles.begin(), bubbles.end());
    for (std::size_t b = 0; b < n; ++b) {
      if (impl_->surfaces[b].status == geometry::SurfaceStatus::must_break)
        out.must_break.push_back(bubbles[b].id);
    }
  }

  // Colour range.
  out.scalar = options.scalar;
  out.colour_map = options.colour_map;
  const std::vector<double>* values =
      options.colour_array.empty() ? nullptr
                                   : &colour_by_array(recording, step, surface, options, out);
  out.colour_array = options.colour_array;
  if (!values) {
    ValueRange seen;
    if (options.range_per_step) {
      for (const flow::RecordedBubble& b : drawn) seen.see(bubble_scalar(b, options.scalar));
    } else {
      // The run's range: O(bubbles recorded) a frame, a few ms for a million recorded bubbles.
      for (int k = 0; k < recording.size(); ++k)
        for (const flow::RecordedBubble& b : recording.step(k))
          seen.see(bubble_scalar(b, options.scalar));
    }
    const flow::ColourRange range = flow::colour_range(options.scalar_min, options.scalar_max,
                                                       seen.lo, seen.hi, options.scalar);
    out.scalar_min = range.min;
    out.scalar_max = range.max;
  }

  if (spline) {
    fill_splines(drawn, surface.depth, impl_->splines, impl_->outside, out, values);
  } else {
    fill_bubbles(drawn, surface.depth, impl_->surfaces, out, values);
  }

  // Static layers.
  out.domain.vertices.clear();
  if (!domain.empty()) add_box_edges(out.domain, domain, Vec3(0.55, 0.55, 0.6));
  out.obstacles.clear();
  for (const auto& obstacle : obstacles) {
    const Mesh m = flat_mesh(obstacle->positions(), obstacle->triangles(), kObstacleColour);
    const auto base = static_cast<std::uint32_t>(out.obstacles.vertices.size());
    out.obstacles.vertices.insert(out.obstacles.vertices.end(), m.vertices.begin(),
                                  m.vertices.end());
    for (const std::uint32_t i : m.indices) out.obstacles.indices.push_back(base + i);
  }

  // Traces of the first max_traced drawn bubbles, from their recorded steps up to this one.
  out.streamlines.vertices.clear();
  out.ribbons.clear();
  out.tubes.clear();
  detail::fill_traces(recording, step, drawn, options, out);

  // Bounds of everything drawn.
  out.bubble_bounds = Box();
  for (const flow::RecordedBubble& b : drawn) {
    for (const Vec3& c : b.cell.corners) out.bubble_bounds.add(c);
  }
  out.bounds = out.bubble_bounds;
  out.bounds.add(domain);
  for (const auto& obstacle : obstacles) {
    const auto ob = obstacle->bounds();
    out.bounds.add(ob.lo);
    out.bounds.add(ob.hi);
  }
  for (const LineVertex& v : out.streamlines.vertices) {
    out.bounds.add(Vec3(v.position[0], v.position[1], v.position[2]));
  }
}

}  // namespace bubbles::viewer
