// The traces of a frame (FrameBuilder::build, viewer/frame.cpp): streamlines, stream ribbons and
// stream tubes of the drawn bubbles' recorded corners (flow/traces.h), on their own range.
#include <algorithm>
#include <cmath>

#include "flow/colour.h"
#include "flow/traces.h"
#include "geometry/hex_cell.h"
#include "viewer/frame_parts.h"

namespace bubbles::viewer::detail {

// A triangle mesh with smooth area-weighted normals and per-vertex colours.
void add_smooth_mesh(Mesh& mesh, const std::vector<Vec3>& positions,
                     const std::vector<geometry::Tri>& triangles,
                     const std::vector<Vec3>& colours) {
  std::vector<Vec3> normals(positions.size(), Vec3::Zero());
  for (const auto& t : triangles) {
    const Vec3 n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    MeshVertex mv{};
    set3(mv.position, positions[v]);
    const double len = normals[v].norm();
    set3(mv.normal, len > 0 ? Vec3(normals[v] / len) : Vec3(Vec3::UnitZ()));
    set3(mv.colour, colours[v]);
    mesh.vertices.push_back(mv);
  }
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(base + static_cast<std::uint32_t>(t[k]));
  }
}

// Traces of the first max_traced drawn bubbles from their recorded steps up to `step`: first
// the traces and their range, then their colours on it (their own range, not the bubbles').
void fill_traces(const flow::Recording& recording, int step,
                 const std::vector<flow::RecordedBubble>& drawn, const FrameOptions& options,
                 Frame& out) {
  out.has_traces = false;
  if (options.streamlines || options.ribbons || options.tubes) {
    const std::size_t traced = std::min<std::size_t>(
        drawn.size(), static_cast<std::size_t>(std::max(0, options.max_traced)));
    // First the traces and their range, then their colours on it.
    struct Traced {
      double initial_volume = 0;
      std::vector<flow::TracePolyline> lines;
      flow::TraceMesh ribbon, tube;
    };
    std::vector<Traced> traces;
    // Trace vertices carry per-vertex scalars; volume is V/V0 times the bubble's V0.
    const auto scalar_of = [&](double v0, double speed, double rel) {
      switch (options.scalar) {
        case ColourScalar::speed:
          return speed;
        case ColourScalar::relative_volume:
          return rel;
        case ColourScalar::volume:
          return rel * v0;
      }
      return rel;
    };
    double ta = INFINITY, tz = -INFINITY;
    const auto see = [&](double v) {
      if (std::isfinite(v)) ta = std::min(ta, v), tz = std::max(tz, v);
    };
    for (std::size_t b = 0; b < traced; ++b) {
      const flow::RecordedBubble& bs = drawn[b];
      const flow::BubbleHistory h = recording.history(bs.id, step);
      if (h.corners_per_step.size() < 2) continue;
      Traced t;
      t.initial_volume = bs.initial_volume;
      if (options.streamlines) t.lines = flow::streamlines(h);
      if (options.ribbons) {
        const auto& e = geometry::kHexEdges[static_cast<std::size_t>(options.ribbon_edge)];
        t.ribbon = flow::stream_ribbon(h, e[0], e[1]);
      }
      if (options.tubes) t.tube = flow::stream_tube(h, options.tube_face);
      for (const flow::TracePolyline& line : t.lines)
        for (std::size_t i = 0; i < line.positions.size(); ++i)
          see(scalar_of(t.initial_volume, line.speed[i], line.relative_volume[i]));
      for (const flow::TraceMesh* m : {&t.ribbon, &t.tube})
        for (std::size_t v = 0; v < m->positions.size(); ++v)
          see(scalar_of(t.initial_volume, m->speed[v], m->relative_volume[v]));
      traces.push_back(std::move(t));
    }
    out.has_traces = !traces.empty();
    const flow::ColourRange tr = flow::colour_range(NAN, NAN, ta, tz, options.scalar);
    out.trace_min = tr.min;
    out.trace_max = tr.max;
    const auto trace_colour = [&](double v) { return flow::colour_of(v, tr, options.colour_map); };
    std::vector<Vec3> colours;
    for (const Traced& t : traces) {
      for (const flow::TracePolyline& line : t.lines) {
        for (std::size_t i = 0; i + 1 < line.positions.size(); ++i) {
          const Vec3 c =
              trace_colour(scalar_of(t.initial_volume, line.speed[i], line.relative_volume[i]));
          add_line(out.streamlines, line.positions[i], line.positions[i + 1], c);
        }
      }
      const auto add_trace = [&](const flow::TraceMesh& m, Mesh& dst) {
        if (m.positions.empty()) return;
        colours.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v)
          colours[v] = trace_colour(scalar_of(t.initial_volume, m.speed[v], m.relative_volume[v]));
        add_smooth_mesh(dst, m.positions, m.triangles, colours);
      };
      if (options.ribbons) add_trace(t.ribbon, out.ribbons);
      if (options.tubes) add_trace(t.tube, out.tubes);
    }
  }
}
}  // namespace bubbles::viewer::detail
