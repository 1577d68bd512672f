#include "io/series_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>

#include "flow/colour.h"
#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "geometry/float_margin.h"
#include "geometry/metrics.h"
#include "geometry/spline_bubble.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "io/mesh_io.h"

namespace bubbles::io {
namespace {

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string event_json_impl(const flow::Simulation& sim, const flow::Event& e) {
  std::ostringstream s;
  s << "{\"kind\":\"" << flow::to_string(e.kind) << "\",\"step\":" << e.step
    << ",\"time\":" << json_number(e.time) << ",\"bubble\":" << e.bubble
    << ",\"name\":" << json_string(sim.bubbles()[e.bubble].name) << ",\"place\":["
    << json_number(e.place.x()) << "," << json_number(e.place.y()) << ","
    << json_number(e.place.z()) << "]";
  if (e.kind == flow::EventKind::split || e.kind == flow::EventKind::break_) {
    s << ",\"children\":[";
    bool first = true;
    for (const std::int64_t c : e.children)
      if (c >= 0) {
        s << (first ? "" : ",") << c;
        first = false;
      }
    s << "]";
  }
  if (e.kind == flow::EventKind::erode) s << ",\"corners_moved\":" << e.detail;
  if (e.kind == flow::EventKind::extinguish)
    s << ",\"reason\":\"" << flow::to_string(static_cast<flow::EndReason>(e.detail)) << "\"";
  s << "}\n";
  return s.str();
}

// A bubble whose surface could not be built this step for the first time (status must_break:
// its cell is not star-shaped, or degenerate): the per-bubble detail of the run's warnings
// summary. The same leading fields as a life-cycle event; "place" is the centroid of the corners.
std::string surface_warning_json(const flow::Simulation& sim, std::int64_t id) {
  const flow::Bubble& b = sim.bubbles()[id];
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : b.cell.corners) centre += p / 8.0;
  std::ostringstream s;
  s << "{\"kind\":\"surface_warning\",\"step\":" << sim.step_index()
    << ",\"time\":" << json_number(sim.time()) << ",\"bubble\":" << id
    << ",\"name\":" << json_string(b.name) << ",\"place\":[" << json_number(centre.x()) << ","
    << json_number(centre.y()) << "," << json_number(centre.z())
    << "],\"warning\":\"not_star_shaped\",\"volume\":" << json_number(b.volume) << "}\n";
  return s.str();
}

double scalar_of(const flow::Bubble& b, flow::ColourScalar s) {
  return flow::scalar_value(s, b.volume, b.initial_volume, b.speed);
}

constexpr const char* kSummaryHeader =
    "step,time,alive,total_volume,bubbles_ever,seed,erode,split,break,extinguish,leave,"
    "surface_warnings\n";
constexpr const char* kSplineHeader =
    "step,bubble,name,vertices,vertices_outside,vertices_on_boundary,triangles_crossing\n";

}  // namespace

std::string event_json(const flow::Simulation& sim, const flow::Event& e) {
  return event_json_impl(sim, e);
}

int step_digits(int steps) {
  int digits = 1;
  for (long long v = std::max(steps, 0); v >= 10; v /= 10) ++digits;
  return std::max(5, digits);
}

std::string step_file_name(const std::string& stem, int step, const std::string& ext, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*d", digits, step);
  return stem + "_" + buf + "." + ext;
}

SeriesWriter::SeriesWriter(RunDirectory& dir, const Scene& scene, int total_steps,
                           std::shared_ptr<const flow::PointArrays> arrays)
    : dir_(dir),
      scene_(scene),
      digits_(step_digits(total_steps)),
      arrays_(std::move(arrays)),
      selection_(select_point_arrays(scene, arrays_.get())),
      summary_(dir.file("summary.csv"), kSummaryHeader),
      events_(dir.file("events.jsonl"), "") {
  if (scene.output.vtp) pvd_.emplace(dir.file("bubbles.pvd"));
  const bool by_array = selection_.colour != PointArraySelection::none;
  vtp_.set_point_arrays(selection_.vtp_names, by_array ? selection_.vtp_names[0] : "");
}

std::string SeriesWriter::step_file(const char* stem, int step, const char* ext) {
  return dir_.file(step_file_name(stem, step, ext, digits_));
}

StepReport SeriesWriter::write_step(const flow::Simulation& sim) {
  const int step = sim.step_index();
  sim.build_surfaces(scene_.surface, surfaces_);
  const geometry::SurfaceTopology& topo = geometry::surface_topology(scene_.surface.depth);
  const auto& alive = sim.alive();
  const PositionPrecision precision = scene_.output.precision;
  if (precision == PositionPrecision::float32) fit_for_float32(sim, step);
  StepReport report;
  warned_.resize(sim.bubbles().size(), 0);
  for (std::size_t i = 0; i < alive.size(); ++i) {
    if (surfaces_[i].status == geometry::SurfaceStatus::ok) continue;
    ++report.surface_warnings;
    if (!warned_[alive[i]]) report.newly_unfairable.push_back(alive[i]);
    warned_[alive[i]] = 1;
  }

  // The point arrays at every vertex (flow/point_arrays.h), bubble after bubble; with
  // colour.array the first of them colours.
  const bool by_array = selection_.colour != PointArraySelection::none;
  std::vector<std::size_t> first_vertex(alive.size() + 1, 0);
  for (std::size_t i = 0; i < alive.size(); ++i)
    first_vertex[i + 1] = first_vertex[i] + surfaces_[i].positions.size();
  if (!selection_.empty()) {
    std::vector<const std::vector<Vec3>*> sets;
    for (std::size_t i = 0; i < alive.size(); ++i) sets.push_back(&surfaces_[i].positions);
    arrays_->sample_surfaces(selection_.written, sets, vertex_values_,
                             scene_.simulation.threads);
  }

  // One colour rule (flow/colour.h): the scene's range, or this step's data.
  double seen_lo = std::numeric_limits<double>::infinity(), seen_hi = -seen_lo;
  auto see = [&](double v) {
    if (std::isfinite(v)) {
      seen_lo = std::min(seen_lo, v);
      seen_hi = std::max(seen_hi, v);
    }
  };
  if (by_array) {
    for (const double v : vertex_values_[0]) see(v);
  } else {
    for (const std::int64_t id : alive) see(scalar_of(sim.bubbles()[id], scene_.colour.scalar));
  }
  const bool automatic = scene_.colour.auto_range;
  const double lo = automatic ? NAN : scene_.colour.range_min;
  const double hi = automatic ? NAN : scene_.colour.range_max;
  const flow::ColourRange range = by_array
                                      ? flow::colour_range(lo, hi, seen_lo, seen_hi)
                                      : flow::colour_range(lo, hi, seen_lo, seen_hi,
                                                           scene_.colour.scalar);

  // The volume each surface encloses, once per bubble for every format of the step.
  surface_volumes_.resize(alive.size());
  for (std::size_t i = 0; i < alive.size(); ++i) {
    surface_volumes_[i] =
        geometry::enclosed_volume(surfaces_[i].positions, geometry::surface_triangles(surfaces_[i]));
  }

  // A step whose files cannot all be written leaves none of them: the ones already renamed into
  // place are removed (each write is atomic, so a failed one left nothing).
  std::vector<std::string> written;
  try {
    if (!alive.empty() && (scene_.output.ply || scene_.output.off)) {
      BubbleMeshes meshes;
      std::vector<double> volume, relative, speed, colour;
      for (std::size_t i = 0; i < alive.size(); ++i) {
        const flow::Bubble& b = sim.bubbles()[alive[i]];
        meshes.positions.push_back(&surfaces_[i].positions);
        const bool own = geometry::is_adaptive(surfaces_[i]);
        meshes.triangles.push_back(own ? &surfaces_[i].triangles : nullptr);
        meshes.tex_coords.push_back(own ? &surfaces_[i].tex_coords : nullptr);
        meshes.ids.push_back(b.id);
        volume.push_back(b.volume);
        relative.push_back(b.relative_volume());
        speed.push_back(b.speed);
        const double c = scalar_of(b, scene_.colour.scalar);
        colour.push_back(std::isfinite(c) ? c : range.min);
      }
      meshes.scalars = {{"volume", volume},
                        {"relative_volume", relative},
                        {"speed", speed},
                        {"surface_volume", surface_volumes_}};
      // colour_value: the value that colours each vertex (the bubble's, or the point array's
      // there, NaN where the field has no data: mid grey).
      if (by_array)
        meshes.vertex_scalars.push_back({"colour_value", vertex_values_[0]});
      else
        meshes.scalars.push_back({"colour_value", colour});
      // The arrays are lent to the PLY (moved, not copied) and taken back for the VTP below.
      const std::size_t lent = meshes.vertex_scalars.size();
      for (std::size_t k = 0; k < selection_.written.size(); ++k)
        meshes.vertex_scalars.push_back({selection_.ply_names[k], std::move(vertex_values_[k])});
      meshes.colour_by = "colour_value";
      ExportOptions eo;
      eo.binary = scene_.output.ply_binary;
      eo.precision = precision;
      eo.tex_coords = scene_.colour.checker;
      eo.scalar_min = range.min;
      eo.scalar_max = range.max;
      eo.colour_map = scene_.colour.map;
      if (scene_.output.ply) {
        written.push_back(step_file("bubbles", step, "ply"));
        write_bubbles(written.back(), topo, meshes, eo);
      }
      if (scene_.output.off) {
        written.push_back(step_file("bubbles", step, "off"));
        write_bubbles(written.back(), topo, meshes, eo);
      }
      for (std::size_t k = 0; k < selection_.written.size(); ++k)
        vertex_values_[k] = std::move(meshes.vertex_scalars[lent + k].values);
    }
    if (scene_.output.vtp) {
      vtp_.clear();
      for (std::size_t i = 0; i < alive.size(); ++i) {
        const BubbleValues v = bubble_values(sim.bubbles()[alive[i]], surface_volumes_[i]);
        std::vector<const double*> point_values;
        for (const auto& a : vertex_values_) point_values.push_back(a.data() + first_vertex[i]);
        vtp_.add(geometry::surface_triangles(surfaces_[i]), surfaces_[i].positions, v,
                 point_values);
      }
      written.push_back(step_file("bubbles", step, "vtp"));
      VtpOptions vo;
      if (precision == PositionPrecision::float32) vo.points = VtkType::float32;
      write_vtp(written.back(), vtp_.poly_data(), vo);
      pvd_->add(sim.time(), step_file_name("bubbles", step, "vtp", digits_));
    }
  } catch (...) {
    for (const std::string& path : written) {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
    throw;
  }
  if (scene_.output.spline_reference) write_spline(sim, step);
  write_logs(sim, report);
  return report;
}

// Each ok surface rebuilt with the margin float32 needs (geometry::fit_for_float32); a bubble
// that float32 cannot hold stops the run rather than be written uncontained.
void SeriesWriter::fit_for_float32(const flow::Simulation& sim, int step) {
  const auto& alive = sim.alive();
  for (std::size_t i = 0; i < alive.size(); ++i) {
    const flow::Bubble& b = sim.bubbles()[alive[i]];
    const double needed =
        geometry::fit_for_float32(b.cell, scene_.surface, float32_work_, surfaces_[i]);
    if (needed > geometry::kMaxContainmentMargin) {
      std::ostringstream m;
      m << "step " << step << ": bubble " << b.id << " (" << json_string(b.name)
        << ") is too small or too far from the origin for float32 positions (it needs a margin "
           "of "
        << needed << " of its size; at most " << geometry::kMaxContainmentMargin
        << "): set output.precision to \"float64\"";
      throw InvalidInput(m.str());
    }
  }
}

// Fig. 1-2: the Catmull-Clark limit (bicubic B-spline) bubble of every live cell, with as many
// triangles as the bubble surfaces, checked against its cell with the exact verifier. Vertices
// outside are coloured 1 (red in coolwarm), the others 0.
void SeriesWriter::write_spline(const flow::Simulation& sim, int step) {
  const int depth = std::min(scene_.surface.depth + 1, geometry::kMaxSplineDepth);
  std::vector<geometry::Vec3> positions;
  std::vector<geometry::Tri> triangles;
  std::vector<double> outside;
  geometry::VerifyOptions vo;
  vo.check_self_intersection = false;
  vo.max_listed = std::numeric_limits<int>::max();
  spline_outside_ = spline_vertices_ = 0;
  std::ostringstream csv;
  for (const std::int64_t id : sim.alive()) {
    const flow::Bubble& b = sim.bubbles()[id];
    const geometry::SplineBubble sb = geometry::spline_bubble(b.cell, depth);
    const geometry::VerifyReport r =
        geometry::verify_surface(sb.positions, sb.triangles, b.cell, vo);
    const int base = static_cast<int>(positions.size());
    positions.insert(positions.end(), sb.positions.begin(), sb.positions.end());
    for (const geometry::Tri& t : sb.triangles)
      triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    outside.resize(positions.size(), 0.0);
    for (const int v : r.outside_vertices) outside[base + v] = 1.0;
    spline_outside_ += r.vertices_outside;
    spline_vertices_ += r.vertices;
    csv << step << "," << id << "," << json_string(b.name) << "," << r.vertices << ","
        << r.vertices_outside << "," << r.vertices_on_boundary << "," << r.triangles_crossing
        << "\n";
  }
  if (!positions.empty()) {
    ExportOptions eo;
    eo.binary = scene_.output.ply_binary;
    eo.tex_coords = false;
    eo.scalar = outside;
    eo.scalar_min = 0;
    eo.scalar_max = 1;
    eo.colour_map = "coolwarm";
    write_mesh(step_file("spline", step, "ply"), positions, triangles, eo);
  }
  if (!spline_csv_) spline_csv_.emplace(dir_.file("spline_reference.csv"), kSplineHeader);
  spline_csv_->append(csv.str());
}

void SeriesWriter::write_logs(const flow::Simulation& sim, const StepReport& report) {
  const int surface_warnings = report.surface_warnings;
  int n[6] = {0, 0, 0, 0, 0, 0};
  for (const flow::Event& e : sim.events()) ++n[static_cast<int>(e.kind)];
  std::ostringstream row;
  row << sim.step_index() << "," << json_number(sim.time()) << "," << sim.alive().size() << ","
      << json_number(sim.total_volume()) << "," << sim.bubbles().size();
  for (const int k : n) row << "," << k;
  row << "," << surface_warnings << "\n";
  std::string events;
  for (; events_written_ < sim.events().size(); ++events_written_) {
    events += event_json(sim, sim.events()[events_written_]);
  }
  for (const std::int64_t id : report.newly_unfairable) events += surface_warning_json(sim, id);
  if (!events.empty()) events_.append(events);
  summary_.append(row.str());
}

void SeriesWriter::write_traces(const flow::Simulation& sim, const flow::Recording& recording) {
  const SceneOutput& o = scene_.output;
  if (!o.traces()) return;
  for (const flow::Bubble& b : sim.bubbles()) {
    const flow::BubbleHistory h = recording.history(b.id);
    if (h.corners_per_step.size() < 2) continue;
    const std::string tag = "_" + std::to_string(b.id);
    if (!o.streamlines.empty()) {
      std::vector<flow::TracePolyline> all = flow::streamlines(h), chosen;
      for (const int c : o.streamlines) chosen.push_back(all[c]);
      write_vtp(dir_.file("streamlines" + tag + ".vtp"), traces_poly_data(chosen));
    }
    auto write_mesh_trace = [&](const flow::TraceMesh& m, const std::string& stem) {
      write_vtp(dir_.file(stem + tag + ".vtp"), traces_poly_data(m));
      ExportOptions eo;
      eo.scalar = m.relative_volume;
      double lo = INFINITY, hi = -INFINITY;
      for (const double v : m.relative_volume) {
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
      const flow::ColourRange range =
          flow::colour_range(NAN, NAN, lo, hi, flow::ColourScalar::relative_volume);
      eo.scalar_min = range.min;
      eo.scalar_max = range.max;
      eo.colour_map = scene_.colour.map;
      write_mesh(dir_.file(stem + tag + ".ply"), m.positions, m.triangles, eo);
    };
    for (const auto& r : o.ribbons) {
      write_mesh_trace(flow::stream_ribbon(h, r[0], r[1]),
                       "ribbon_" + std::to_string(r[0]) + "_" + std::to_string(r[1]));
    }
    for (const int f : o.tubes)
      write_mesh_trace(flow::stream_tube(h, f), "tube_" + std::to_string(f));
  }
}

}  // namespace bubbles::io
