// `bubbles run SCENE --out DIR`: the scene's simulation written step by step through the one
// series writer (io/run_series.h, io/series_writer.h) into a directory the run owns
// (io/run_directory.h).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <new>
#include <string>

#include "apps/commands.h"
#include "apps/step_eta.h"
#include "flow/simulation.h"
#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "io/run_directory.h"
#include "io/run_series.h"
#include "io/scene.h"

namespace bubbles::apps {
namespace {

namespace fs = std::filesystem;

// The signal that asked the run to stop (SIGINT, SIGTERM or SIGHUP), 0 while none did.
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int signal) {
  g_stop_signal = signal;
}

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Installs on_stop_signal for the stop signals while alive; restores the old handlers.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t i = 0; i < std::size(kStopSignals); ++i)
      sigaction(kStopSignals[i], &sa, &old_[i]);
  }
  ~StopSignals() {
    for (std::size_t i = 0; i < std::size(kStopSignals); ++i)
      sigaction(kStopSignals[i], &old_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_[std::size(kStopSignals)]{};
};

// Bytes in the largest binary unit that keeps the number at least 1 (KiB, MiB or GiB).
std::string bytes_text(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) v /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buf;
}

// Memory and disk for the seeds' bubbles (a lower bound when bubbles break): surfaces at the
// scene's depth (positions and the workspace, about 200 bytes a vertex) and, per output step,
// the PLY (63 bytes a vertex, 29 a triangle), OFF and base64 VTP (about 96 and 40).
io::RunEstimate estimate_run(const io::Scene& scene, std::size_t seeds, const fs::path& dir) {
  io::RunEstimate e = io::available_resources(dir);
  const double vertices = geometry::vertex_count(scene.surface.depth);
  const double triangles = geometry::triangle_count(scene.surface.depth);
  const double bubbles = static_cast<double>(seeds);
  e.memory_bytes = static_cast<std::uint64_t>(bubbles * vertices * 200.0);
  double per_step = 0;
  if (scene.output.ply) per_step += vertices * 63 + triangles * 29;
  if (scene.output.off) per_step += vertices * 60 + triangles * 24;
  if (scene.output.vtp) per_step += vertices * 96 + triangles * 40;
  // Point arrays per vertex (colour.array, which colour_value repeats in the PLY, and
  // output.point_arrays; "all" counted as PLOT3D's 5): a PLY float, a base64 Float64.
  const double arrays = (scene.colour.array.empty() ? 0.0 : 2.0) +
                        static_cast<double>(scene.output.point_arrays.size()) +
                        (scene.output.all_point_arrays ? 5.0 : 0.0);
  if (scene.output.ply) per_step += vertices * 4 * arrays;
  if (scene.output.vtp) per_step += vertices * 11 * arrays;
  const double steps = 1.0 + scene.steps / std::max(1, scene.output.every);
  e.disk_bytes = static_cast<std::uint64_t>(bubbles * per_step * steps);
  return e;
}

const char* kRunHelp =
    "usage: bubbles run SCENE --out DIR [options]\n"
    "\n"
    "Simulates the scene (docs/scenes.md) and writes into DIR:\n"
    "  bubbles_NNNNN.ply    every output step: all bubbles, binary PLY (float64 positions, one\n"
    "                       closed surface per bubble) with colours, normals, bubble_id and the\n"
    "                       scalars volume (the cell's), relative_volume, speed, surface_volume\n"
    "                       (the surface's own), colour_value; per-corner texcoord with the "
    "checker;\n"
    "                       per vertex, the field's point arrays that colour.array and\n"
    "                       output.point_arrays name (e.g. Pressure), interpolated there\n"
    "  bubbles_NNNNN.off    the same as OFF, when the scene asks for it\n"
    "  bubbles_NNNNN.vtp    VTK XML PolyData with bubble_id, parent_id, erosions, volume,\n"
    "                       relative_volume, speed, surface_volume, Normals and the same point\n"
    "                       arrays (the ParaView filter's output has the same arrays)\n"
    "  bubbles.pvd          the .vtp series with the time of each step (ParaView: open this)\n"
    "  summary.csv          per output step: bubbles alive, total volume, events so far\n"
    "  events.jsonl         one JSON object per life-cycle event\n"
    "  streamlines.vtp, ribbon_A_B.{ply,vtp}, tube_F.{ply,vtp}   traces the scene asks for\n"
    "  spline_NNNNN.ply, spline_reference.csv   with output.spline_reference (Fig. 1-2): the\n"
    "                       bicubic B-spline bubble of each cell and its vertices outside the "
    "cell\n"
    "\n"
    "options:\n"
    "  --out DIR       output directory (created). A run owns it: a second run into it refuses\n"
    "                  while one runs, and a new run first removes every file the earlier run\n"
    "                  wrote (listed in DIR/.bubbles-manifest) and nothing else\n"
    "  --steps N       override the scene's integration.steps\n"
    "  --every N       override output.every\n"
    "  --threads N     worker threads (default: the scene's, 0 = all cores)\n"
    "  --quiet         no progress output (warnings are still summarised at the end)\n"
    "\n"
    "The run stops early when no bubble is left. Step numbers are zero-padded to the digits of "
    "the\n"
    "last step (at least 5).\n"
    "\n"
    "exit status: 0 done, 1 bad input (or the directory is in use), 2 failure during the run\n"
    "(including out of memory or disk), 130 / 143 / 129 interrupted by SIGINT / SIGTERM / SIGHUP\n"
    "(every file left is complete and bubbles.pvd lists exactly the steps written)\n";

// Progress on stderr: a redrawn bar on a terminal, a plain line every 10% otherwise. The rate and
// the time left come from the mean of recent steps, whole output periods (apps/step_eta.h), shown
// once a few steps after the first have been timed.
class Progress {
 public:
  Progress(int total, bool quiet, int output_every)
      : total_(total),
        quiet_(quiet),
        tty_(isatty(STDERR_FILENO) != 0),
        eta_(total, eta_options(total, output_every)),
        last_(std::chrono::steady_clock::now()) {}
  void update(int done, std::size_t alive) {
    const auto now = std::chrono::steady_clock::now();
    eta_.record(done, std::chrono::duration<double>(now - last_).count());
    last_ = now;
    if (quiet_) return;
    char rate[64] = "estimating the time left";
    if (eta_.ready())
      std::snprintf(rate, sizeof rate, "%.1f steps/s, %.0f s left", 1.0 / eta_.seconds_per_step(),
                    eta_.remaining_seconds());
    if (tty_) {
      const int width = 30;
      const int fill = total_ > 0 ? width * done / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d steps, %zu bubbles, %-30s",
                   std::string(fill, '#').c_str(), std::string(width - fill, ' ').c_str(), done,
                   total_, alive, rate);
      if (done == total_) std::fputc('\n', stderr);
    } else {
      const int decile = total_ > 0 ? 10 * done / total_ : 10;
      if (decile != last_decile_ || done == total_) {
        last_decile_ = decile;
        std::fprintf(stderr, "step %d/%d, %zu bubbles, %s\n", done, total_, alive, rate);
      }
    }
    std::fflush(stderr);
  }
  void finish_line() {
    if (!quiet_ && tty_) std::fputc('\n', stderr);
  }

 private:
  // A window of whole output periods, and no estimate before one period has been timed (the
  // steps that write files are the slow ones; a run that writes only its last step has none).
  static EtaOptions eta_options(int total, int output_every) {
    EtaOptions o;
    o.window = window_for_output_every(output_every);
    o.min_steps =
        std::min(o.window, std::max(o.min_steps, output_every < total ? output_every : 1));
    return o;
  }

  int total_;
  bool quiet_, tty_;
  int last_decile_ = -1;
  StepEta eta_;
  std::chrono::steady_clock::time_point last_;
};

// The warnings of a run, one line per kind with its count, printed once the progress line is
// done (a line per bubble through the bar would be unreadable); the per-bubble details are in
// events.jsonl (docs/scenes.md, output).
void print_warnings(std::size_t unfairable) {
  if (unfairable > 0) {
    std::fprintf(stderr,
                 "bubbles run: warnings: %zu %s a cell that is not star-shaped at some step (no "
                 "valid surface: %s control surface was written; see summary.csv "
                 "surface_warnings and the surface_warning events in events.jsonl)\n",
                 unfairable, unfairable == 1 ? "bubble had" : "bubbles had",
                 unfairable == 1 ? "its" : "their");
  }
}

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
  io::SceneObjects objects = io::build_scene(scene);
  std::unique_ptr<flow::Simulation> sim = io::make_simulation(objects);
  io::RunDirectory dir(out);  // refuses a directory another run holds (exit 1)
  const io::RunEstimate need = estimate_run(scene, sim->alive().size(), out);
  if (need.memory_available > 0 && need.memory_bytes > need.memory_available) {
    throw InvalidInput("out of memory: the " + std::to_string(sim->alive().size()) +
                       " seeds' surfaces at depth " + std::to_string(scene.surface.depth) +
                       " need about " + bytes_text(need.memory_bytes) + " and " +
                       bytes_text(need.memory_available) +
                       " are available (lower the depth or the seeds)");
  }
  if (need.disk_available > 0 && need.disk_bytes > need.disk_available) {
    throw InvalidInput("out of disk space: the run's files need about " +
                       bytes_text(need.disk_bytes) + " and " + bytes_text(need.disk_available) +
                       " are free in '" + out.string() +
                       "' (raise output.every, lower the depth or the steps)");
  }

  // Failures from here on are failures of the run (exit 2), except a stop signal (128 + it).
  const StopSignals signals;
  try {
    Progress progress(scene.steps, quiet, scene.output.every);
    io::RunHooks hooks;
    hooks.stop = [] { return g_stop_signal != 0; };
    hooks.progress = [&](int step, std::size_t alive) { progress.update(step, alive); };
    const io::RunResult result = io::run_series(*sim, dir, scene, objects.point_arrays, hooks);
    const std::size_t unfairable = result.unfairable;
    const bool extinct = result.extinct;
    if (result.stopped) {
      const int signal = g_stop_signal;
      progress.finish_line();
      print_warnings(unfairable);
      std::fprintf(stderr,
                   "bubbles run: stopped by signal %d after step %d; the files written so far "
                   "are complete and bubbles.pvd lists them\n",
                   signal, sim->step_index());
      return 128 + signal;
    }
    if (extinct) progress.finish_line();
    print_warnings(unfairable);  // even with --quiet: a warning is not progress
    if (!quiet) {
      int n[6] = {0, 0, 0, 0, 0, 0};
      for (const flow::Event& e : sim->events()) ++n[static_cast<int>(e.kind)];
      if (extinct) {
        std::fprintf(stderr, "bubbles run: no bubble left after step %d: the run stopped there\n",
                     sim->step_index());
      }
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
                     result.spline_outside, result.spline_vertices, sim->step_index());
    }
    return 0;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "bubbles run: out of memory at step %d with %zu bubbles alive (lower the depth, "
                 "the seeds or simulation.max_bubbles)\n",
                 sim->step_index(), sim->alive().size());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bubbles run: failure at step %d: %s\n", sim->step_index(), e.what());
    return 2;
  }
}

}  // namespace bubbles::apps
