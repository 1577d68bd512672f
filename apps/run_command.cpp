// `bubbles run SCENE --out DIR`: simulates a scene and writes, per output step, the bubbles as
// PLY (and OFF) for MeshLab and as VTK XML PolyData for ParaView with a .pvd time series, plus
// a per-step summary (CSV), the event log (JSON lines) and the traces at the end.
//
// Every file is written to a temporary name and renamed; the .pvd, the summary and the event
// log are rewritten whole after each output step, so an interrupted run (SIGINT) leaves only
// complete files and a .pvd that lists exactly the steps whose files exist.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "apps/commands.h"
#include "flow/simulation.h"
#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "geometry/spline_bubble.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/scene.h"
#include "io/vtk_xml.h"

namespace bubbles::apps {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) {
  g_interrupted = true;
}

const char* kRunHelp =
    "usage: bubbles run SCENE --out DIR [options]\n"
    "\n"
    "Simulates the scene (docs/scenes.md) and writes into DIR:\n"
    "  bubbles_NNNNN.ply    every output step: all bubbles, binary PLY with colours, normals,\n"
    "                       texture coordinates, bubble_id and scalar properties (MeshLab)\n"
    "  bubbles_NNNNN.off    the same as OFF, when the scene asks for it\n"
    "  bubbles_NNNNN.vtp    VTK XML PolyData with bubble_id, volume, relative_volume, speed\n"
    "  bubbles.pvd          the .vtp series with the time of each step (ParaView: open this)\n"
    "  summary.csv          per output step: bubbles alive, total volume, events so far\n"
    "  events.jsonl         one JSON object per life-cycle event\n"
    "  streamlines.vtp, ribbon_A_B.{ply,vtp}, tube_F.{ply,vtp}   traces the scene asks for\n"
    "  spline_NNNNN.ply, spline_reference.csv   with output.spline_reference (Fig. 1-2): the\n"
    "                       bicubic B-spline bubble of each cell and its vertices outside the "
    "cell\n"
    "\n"
    "options:\n"
    "  --out DIR       output directory (created; files of an earlier run are replaced)\n"
    "  --steps N       override the scene's integration.steps\n"
    "  --every N       override output.every\n"
    "  --threads N     worker threads (default: the scene's, 0 = all cores)\n"
    "  --quiet         no progress output\n"
    "\n"
    "exit status: 0 done, 1 bad input, 2 failure during the run, 130 interrupted (Ctrl-C)\n";

std::string step_name(const char* stem, int step, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%05d.%s", stem, step, ext);
  return buf;
}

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

std::string event_json(const flow::Simulation& sim, const flow::Event& e) {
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

double scalar_of(const flow::Bubble& b, io::ColourScalar s) {
  switch (s) {
    case io::ColourScalar::volume:
      return b.volume;
    case io::ColourScalar::relative_volume:
      return b.relative_volume();
    case io::ColourScalar::speed:
      return b.speed;
  }
  return 0;
}

// Progress on stderr: a redrawn bar on a terminal, a plain line every 10% otherwise.
class Progress {
 public:
  Progress(int total, bool quiet)
      : total_(total),
        quiet_(quiet),
        tty_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void update(int done, std::size_t alive) {
    if (quiet_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0;
    const double left = rate > 0 ? (total_ - done) / rate : 0;
    if (tty_) {
      const int width = 30;
      const int fill = total_ > 0 ? width * done / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d steps, %zu bubbles, %.1f steps/s, %.0f s left  ",
                   std::string(fill, '#').c_str(), std::string(width - fill, ' ').c_str(), done,
                   total_, alive, rate, left);
      if (done == total_) std::fputc('\n', stderr);
    } else {
      const int decile = total_ > 0 ? 10 * done / total_ : 10;
      if (decile != last_decile_ || done == total_) {
        last_decile_ = decile;
        std::fprintf(stderr, "step %d/%d, %zu bubbles, %.1f steps/s, %.0f s left\n", done, total_,
                     alive, rate, left);
      }
    }
    std::fflush(stderr);
  }
  void finish_line() {
    if (!quiet_ && tty_) std::fputc('\n', stderr);
  }

 private:
  int total_;
  bool quiet_, tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

struct Writer {
  fs::path dir;
  const io::Scene& scene;
  const flow::Simulation& sim;
  std::optional<io::PvdSeries> pvd;  // only when .vtp files are written
  std::string summary =
      "step,time,alive,total_volume,bubbles_ever,seed,erode,split,break,"
      "extinguish,leave,surface_warnings\n";
  std::size_t events_written = 0;
  std::string events_text;
  std::vector<geometry::Surface> surfaces;
  io::BubblePolyDataBuilder vtp;
  int surface_warnings = 0;
  std::vector<std::uint8_t> warned;  // per bubble id: a must_break warning was printed
  std::string spline_csv =
      "step,bubble,name,vertices,vertices_outside,vertices_on_boundary,triangles_crossing\n";
  int spline_outside = 0, spline_vertices = 0;  // at the last output step, all bubbles

  Writer(fs::path d, const io::Scene& s, const flow::Simulation& m)
      : dir(std::move(d)), scene(s), sim(m) {
    if (scene.output.vtp) pvd.emplace((dir / "bubbles.pvd").string());
  }

  void write_step(bool quiet) {
    const int step = sim.step_index();
    sim.build_surfaces(scene.surface, surfaces);
    const geometry::SurfaceTopology& topo = geometry::surface_topology(scene.surface.depth);
    const auto& alive = sim.alive();
    int warnings_now = 0;
    warned.resize(sim.bubbles().size(), 0);
    for (std::size_t i = 0; i < alive.size(); ++i)
      if (surfaces[i].status != geometry::SurfaceStatus::ok) {
        ++warnings_now;
        if (!warned[alive[i]] && !quiet) {
          std::fprintf(stderr,
                       "\nwarning: step %d: bubble %lld ('%s'): its cell is not star-shaped, "
                       "no valid surface; the control surface is shown (the cell must be "
                       "broken down)\n",
                       step, static_cast<long long>(alive[i]),
                       sim.bubbles()[alive[i]].name.c_str());
        }
        warned[alive[i]] = 1;
      }
    surface_warnings = warnings_now;

    // Colour range: the scene's, or this step's data.
    double lo = scene.colour.range_min, hi = scene.colour.range_max;
    if (scene.colour.auto_range) {
      lo = std::numeric_limits<double>::infinity();
      hi = -lo;
      for (const std::int64_t id : alive) {
        const double v = scalar_of(sim.bubbles()[id], scene.colour.scalar);
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
      if (!(lo < hi)) {
        const double mid = std::isfinite(lo) ? lo : 0;
        lo = mid - 0.5;
        hi = mid + 0.5;
      }
    }

    if (!alive.empty() && (scene.output.ply || scene.output.off)) {
      io::BubbleMeshes meshes;
      std::vector<double> volume, relative, speed, colour;
      for (std::size_t i = 0; i < alive.size(); ++i) {
        const flow::Bubble& b = sim.bubbles()[alive[i]];
        meshes.positions.push_back(&surfaces[i].positions);
        meshes.ids.push_back(b.id);
        volume.push_back(b.volume);
        relative.push_back(b.relative_volume());
        speed.push_back(b.speed);
        const double c = scalar_of(b, scene.colour.scalar);
        colour.push_back(std::isfinite(c) ? c : lo);
      }
      meshes.scalars = {{"volume", volume},
                        {"relative_volume", relative},
                        {"speed", speed},
                        {"colour_value", colour}};
      meshes.colour_by = "colour_value";
      io::ExportOptions eo;
      eo.binary = scene.output.ply_binary;
      eo.tex_coords = scene.colour.checker;
      eo.scalar_min = lo;
      eo.scalar_max = hi;
      eo.colour_map = scene.colour.map;
      if (scene.output.ply)
        io::write_bubbles((dir / step_name("bubbles", step, "ply")).string(), topo, meshes, eo);
      if (scene.output.off)
        io::write_bubbles((dir / step_name("bubbles", step, "off")).string(), topo, meshes, eo);
    }
    if (scene.output.vtp) {
      vtp.clear();
      for (std::size_t i = 0; i < alive.size(); ++i) {
        const flow::Bubble& b = sim.bubbles()[alive[i]];
        io::BubbleValues v;
        v.id = b.id;
        v.volume = b.volume;
        v.relative_volume = b.relative_volume();
        v.speed = b.speed;
        vtp.add(topo, surfaces[i].positions, v);
      }
      const std::string name = step_name("bubbles", step, "vtp");
      io::write_vtp((dir / name).string(), vtp.poly_data());
      pvd->add(sim.time(), name);
    }
    if (scene.output.spline_reference) write_spline(step);
    write_logs();
  }

  // Fig. 1-2: the Catmull-Clark limit (bicubic B-spline) bubble of every live cell, with as many
  // triangles as the bubble surfaces, checked against its cell with the exact verifier. Vertices
  // outside are coloured 1 (red in coolwarm), the others 0.
  void write_spline(int step) {
    const int depth = std::min(scene.surface.depth + 1, geometry::kMaxSplineDepth);
    std::vector<geometry::Vec3> positions;
    std::vector<geometry::Tri> triangles;
    std::vector<double> outside;
    geometry::VerifyOptions vo;
    vo.check_self_intersection = false;
    vo.max_listed = std::numeric_limits<int>::max();
    spline_outside = spline_vertices = 0;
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
      spline_outside += r.vertices_outside;
      spline_vertices += r.vertices;
      csv << step << "," << id << "," << json_string(b.name) << "," << r.vertices << ","
          << r.vertices_outside << "," << r.vertices_on_boundary << "," << r.triangles_crossing
          << "\n";
    }
    if (!positions.empty()) {
      io::ExportOptions eo;
      eo.binary = scene.output.ply_binary;
      eo.tex_coords = false;
      eo.scalar = outside;
      eo.scalar_min = 0;
      eo.scalar_max = 1;
      eo.colour_map = "coolwarm";
      io::write_mesh((dir / step_name("spline", step, "ply")).string(), positions, triangles, eo);
    }
    spline_csv += csv.str();
    io::write_file_atomically((dir / "spline_reference.csv").string(), spline_csv);
  }

  void write_logs() {
    int n[6] = {0, 0, 0, 0, 0, 0};
    for (const flow::Event& e : sim.events()) ++n[static_cast<int>(e.kind)];
    std::ostringstream row;
    row << sim.step_index() << "," << json_number(sim.time()) << "," << sim.alive().size() << ","
        << json_number(sim.total_volume()) << "," << sim.bubbles().size();
    for (const int k : n) row << "," << k;
    row << "," << surface_warnings << "\n";
    summary += row.str();
    for (; events_written < sim.events().size(); ++events_written)
      events_text += event_json(sim, sim.events()[events_written]);
    io::write_file_atomically((dir / "summary.csv").string(), summary);
    io::write_file_atomically((dir / "events.jsonl").string(), events_text);
  }

  void write_traces() {
    const io::SceneOutput& o = scene.output;
    if (!o.traces()) return;
    for (const flow::Bubble& b : sim.bubbles()) {
      const flow::BubbleHistory& h = sim.history(b.id);
      if (h.corners_per_step.size() < 2) continue;
      const std::string tag = "_" + std::to_string(b.id);
      if (!o.streamlines.empty()) {
        std::vector<flow::TracePolyline> all = flow::streamlines(h), chosen;
        for (const int c : o.streamlines) chosen.push_back(all[c]);
        io::write_vtp((dir / ("streamlines" + tag + ".vtp")).string(),
                      io::traces_poly_data(chosen));
      }
      auto write_mesh_trace = [&](const flow::TraceMesh& m, const std::string& stem) {
        io::write_vtp((dir / (stem + tag + ".vtp")).string(), io::traces_poly_data(m));
        io::ExportOptions eo;
        eo.scalar = m.relative_volume;
        double lo = *std::min_element(m.relative_volume.begin(), m.relative_volume.end());
        double hi = *std::max_element(m.relative_volume.begin(), m.relative_volume.end());
        if (!(lo < hi)) {
          lo -= 0.5;
          hi += 0.5;
        }
        eo.scalar_min = lo;
        eo.scalar_max = hi;
        eo.colour_map = scene.colour.map;
        io::write_mesh((dir / (stem + tag + ".ply")).string(), m.positions, m.triangles, eo);
      };
      for (const auto& r : o.ribbons)
        write_mesh_trace(flow::stream_ribbon(h, r[0], r[1]),
                         "ribbon_" + std::to_string(r[0]) + "_" + std::to_string(r[1]));
      for (const int f : o.tubes)
        write_mesh_trace(flow::stream_tube(h, f), "tube_" + std::to_string(f));
    }
  }
};

}  // namespace

int run_run(Args& a) {
  if (a.flag("help")) {
    std::fputs(kRunHelp, stdout);
    return 0;
  }
  if (a.positional.size() != 1) throw InvalidInput("give exactly one scene file (see --help)");
  if (!a.has("out")) throw InvalidInput("--out DIR is required (see --help)");
  const fs::path out = a.str("out", "");
  const bool quiet = a.flag("quiet");
  const int steps_override = a.integer("steps", -1, 0, 100000000);
  const int every_override = a.integer("every", -1, 1, 100000000);
  const int threads_override = a.integer("threads", -1, 0, 4096);
  a.reject_unknown("run");

  // Bad input: everything up to here and the scene itself (exit 1 through main's handlers).
  io::Scene scene = io::load_scene(a.positional[0]);
  if (steps_override >= 0) scene.steps = steps_override;
  if (every_override >= 1) scene.output.every = every_override;
  if (threads_override >= 0) scene.simulation.threads = threads_override;
  if (scene.output.traces()) scene.simulation.record_history = true;
  io::SceneObjects objects = io::build_scene(scene);
  objects.simulation = scene.simulation;
  objects.steps = scene.steps;
  std::unique_ptr<flow::Simulation> sim = io::make_simulation(objects);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw IoError("cannot create output directory '" + out.string() + "': " + ec.message());

  // Failures from here on are failures of the run (exit 2), except an interrupt (130).
  g_interrupted = false;
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  struct sigaction old {};
  sigaction(SIGINT, &sa, &old);
  struct Restore {
    struct sigaction old;
    ~Restore() { sigaction(SIGINT, &old, nullptr); }
  } restore{old};

  try {
    Writer w(out, scene, *sim);
    Progress progress(scene.steps, quiet);
    w.write_step(quiet);
    progress.update(0, sim->alive().size());
    for (int s = 1; s <= scene.steps; ++s) {
      if (g_interrupted) break;
      sim->step();
      if (g_interrupted) break;  // the step's files are not started: none is half-written
      if (s % scene.output.every == 0 || s == scene.steps) w.write_step(quiet);
      progress.update(s, sim->alive().size());
    }
    if (g_interrupted) {
      progress.finish_line();
      std::fprintf(stderr,
                   "bubbles run: interrupted after step %d; the files written so far are "
                   "complete and bubbles.pvd lists them\n",
                   sim->step_index());
      return 130;
    }
    w.write_traces();
    if (!quiet) {
      int n[6] = {0, 0, 0, 0, 0, 0};
      for (const flow::Event& e : sim->events()) ++n[static_cast<int>(e.kind)];
      std::fprintf(stderr,
                   "bubbles run: %d steps, %zu bubbles alive of %zu, events: %d erode, %d split, "
                   "%d break, %d extinguish, %d leave; output in %s (open bubbles.pvd in "
                   "ParaView, bubbles_*.ply in MeshLab)\n",
                   sim->step_index(), sim->alive().size(), sim->bubbles().size(), n[1], n[2], n[3],
                   n[4], n[5], out.string().c_str());
      if (scene.output.spline_reference)
        std::fprintf(stderr,
                     "bubbles run: spline reference (bicubic B-spline bubbles, Fig. 1-2): %d of "
                     "%d vertices outside their cells at step %d (spline_reference.csv)\n",
                     w.spline_outside, w.spline_vertices, sim->step_index());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bubbles run: failure at step %d: %s\n", sim->step_index(), e.what());
    return 2;
  }
}

}  // namespace bubbles::apps
