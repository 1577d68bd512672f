// Lock-step RK4 advection through a 64^3 grid (docs/performance.md), the project's side of
// the comparison with VTK's vtkStreamTracer (bench/vtk_stream_tracer.py; scripts/bench-advect.sh
// runs both and prints the ratios).
//
// The field: flow's "vortical" analytic field (swirl about z, axial stretch and shear, default
// parameters) sampled at the 64^3 points of [-1, 1]^3 and trilinearly interpolated, with full
// validity checks on every sample. N seeds in the annulus 0.3 <= s <= 0.8, -0.9 <= z <= -0.1
// (s the distance from the z axis), fixed random seed; S fixed steps of h each. Runs:
//   serial        flow::advance over the whole batch, time steps dt = h (the project's use)
//   blocked       advance_parallel on 1 thread: the same, in cache-sized blocks
//   parallel      advance_parallel on --threads threads
//   curvilinear   serial advance through the same grid stored as a CurvilinearGridField, hints
//   arc           blocked, through the field normalised to unit speed after interpolation, so
//                 that a step of h is a step of arc length h, as vtkStreamTracer takes it with
//                 LENGTH_UNIT (it normalises the interpolated vector at every RK4 stage); these
//                 end points are what the VTK script compares with.
//   curvilinear_arc  serial, hints, through the CurvilinearGridField normalised to unit speed:
//                 the like-for-like run for vtkStreamTracer on a vtkStructuredGrid of the same
//                 points (bench/vtk_stream_tracer.py --grid structured)
// A corner-step is one point advanced by one RK4 step (4 field samples). Repetitions of the runs
// are interleaved, so that the machine's slow phases hit all of them; the median is reported.
//
// Usage: bench_advect [--n N] [--steps S] [--h H] [--threads T] [--repeat R]
//                     [--runs serial,blocked,parallel,curvilinear,arc] [--out DIR]
// Writes DIR/params.txt, DIR/seeds.txt and DIR/ends_arc.txt (x y z valid, one point a line)
// when the arc run is among the runs, and DIR/ends_curvilinear_arc.txt for that run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/integrate.h"
#include "flow/parallel_advance.h"
#include "io/atomic_file.h"

namespace {

using namespace bubbles;
using namespace bubbles::flow;

constexpr int kGrid = 64;
constexpr double kLo = -1, kHi = 1;

struct Args {
  std::size_t n = 20000;
  int steps = 100;
  double h = 0.01;
  int threads = 2;
  int repeat = 3;
  std::string runs = "serial,blocked,parallel,curvilinear,arc";
  std::string out = "bench-advect-out";
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "bench_advect: %s\nusage: bench_advect [--n N] [--steps S] [--h H] [--threads T] "
               "[--repeat R] [--runs serial,blocked,parallel,curvilinear,arc,curvilinear_arc] [--out DIR]\n",
               why);
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + key).c_str());
    const std::string value = argv[++i];
    if (key == "--n")
      a.n = std::stoul(value);
    else if (key == "--steps")
      a.steps = std::stoi(value);
    else if (key == "--h")
      a.h = std::stod(value);
    else if (key == "--threads")
      a.threads = std::stoi(value);
    else if (key == "--repeat")
      a.repeat = std::stoi(value);
    else if (key == "--runs")
      a.runs = value;
    else if (key == "--out")
      a.out = value;
    else
      usage(("unknown option " + key).c_str());
  }
  if (a.n == 0 || a.steps < 1 || a.repeat < 1 || a.threads < 1 || !(a.h > 0))
    usage("n, steps, repeat, threads and h must be positive");
  return a;
}

double spacing() {
  return (kHi - kLo) / (kGrid - 1);
}

Vec3 grid_point(int i, int j, int k) {
  const double d = spacing();
  return Vec3(kLo + i * d, kLo + j * d, kLo + k * d);
}

// The analytic field at the grid points, i fastest.
std::vector<Vec3> grid_vectors(const VectorField& f) {
  std::vector<Vec3> pts;
  for (int k = 0; k < kGrid; ++k)
    for (int j = 0; j < kGrid; ++j)
      for (int i = 0; i < kGrid; ++i) pts.push_back(grid_point(i, j, k));
  std::vector<Vec3> v(pts.size());
  std::vector<Validity> ok(pts.size());
  f.sample(pts.data(), pts.size(), v.data(), ok.data());
  return v;
}

std::vector<Vec3> make_seeds(std::size_t n) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> radius(0.3, 0.8), angle(0, 2 * M_PI), z(-0.9, -0.1);
  std::vector<Vec3> seeds(n);
  for (Vec3& p : seeds) {
    const double r = radius(rng), a = angle(rng);
    p = Vec3(r * std::cos(a), r * std::sin(a), z(rng));
  }
  return seeds;
}

// The wrapped field divided by its speed after interpolation, as VTK's stream tracer does with
// vtkMath::Normalize (each component over sqrt(x^2 + y^2 + z^2); a zero vector stays zero).
class UnitSpeedField final : public VectorField {
 public:
  explicit UnitSpeedField(const VectorField& f) : f_(f) {}
  void sample(const Vec3* p, std::size_t n, Vec3* v, Validity* ok,
              std::int64_t* hints) const override {
    f_.sample(p, n, v, ok, hints);
    for (std::size_t i = 0; i < n; ++i) {
      const double s = std::sqrt(v[i].x() * v[i].x() + v[i].y() * v[i].y() + v[i].z() * v[i].z());
      if (s != 0) v[i] = Vec3(v[i].x() / s, v[i].y() / s, v[i].z() / s);
    }
  }
  Bounds bounds() const override { return f_.bounds(); }
  std::string describe() const override { return "unit speed " + f_.describe(); }

 private:
  const VectorField& f_;
};

struct Result {
  std::vector<double> rates;      // corner-steps per second of wall time, one per repetition
  std::vector<double> cpu_rates;  // corner-steps per second of process CPU time (all threads)
  std::vector<Vec3> end;
  std::vector<Validity> validity;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// S steps from the seeds; `step` advances the whole batch once. Returns the rate.
// `reset` runs before the warm-up step and before the timed steps (e.g. to clear hints).
// Records the rates of wall and CPU time in `r`.
template <class Reset, class Step>
void timed(const Args& a, const std::vector<Vec3>& seeds, Result& r, Reset&& reset, Step&& step) {
  r.end = seeds;
  r.validity.assign(seeds.size(), Validity::valid);
  reset();
  step(r.end, r.validity);  // warm-up: sizes the workspaces, touches the grid
  r.end = seeds;
  reset();
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < a.steps; ++s) step(r.end, r.validity);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double steps = static_cast<double>(seeds.size()) * a.steps;
  r.rates.push_back(steps / sec);
  r.cpu_rates.push_back(steps / cpu);
}

std::string points_text(const std::vector<Vec3>& p, const std::vector<Validity>* ok) {
  std::string out;
  char line[128];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int len =
        ok ? std::snprintf(line, sizeof line, "%.17g %.17g %.17g %d\n", p[i].x(), p[i].y(),
                           p[i].z(), (*ok)[i] == Validity::valid ? 1 : 0)
           : std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p[i].x(), p[i].y(), p[i].z());
    out.append(line, static_cast<std::size_t>(len));
  }
  return out;
}

bool has_run(const Args& a, const std::string& name) {
  std::stringstream s(a.runs);
  for (std::string item; std::getline(s, item, ',');)
    if (item == name) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  const auto analytic = make_analytic_field("vortical");
  const std::vector<Vec3> vectors = grid_vectors(*analytic);
  const UniformGridField uniform({kGrid, kGrid, kGrid}, Vec3::Constant(kLo),
                                 Vec3::Constant(spacing()), vectors);
  std::vector<Vec3> positions;
  for (int k = 0; k < kGrid; ++k)
    for (int j = 0; j < kGrid; ++j)
      for (int i = 0; i < kGrid; ++i) positions.push_back(grid_point(i, j, k));
  std::optional<CurvilinearGridField> curvilinear;
  if (has_run(a, "curvilinear") || has_run(a, "curvilinear_arc"))
    curvilinear.emplace(GridDims{kGrid, kGrid, kGrid}, std::move(positions), vectors);
  const UnitSpeedField unit(uniform);
  std::optional<UnitSpeedField> unit_curvilinear;
  if (curvilinear) unit_curvilinear.emplace(*curvilinear);
  const std::vector<Vec3> seeds = make_seeds(a.n);
  const Method rk4 = Method::rk4;

  ParallelOptions one, many;
  one.threads.value = 1;
  many.threads.value = a.threads;
  AdvanceWorkspace blocked_ws(one), arc_ws(one);
  std::optional<AdvanceWorkspace> parallel_ws;  // its arena only when used (taskset -c 0 warns)
  if (has_run(a, "parallel")) parallel_ws.emplace(many);
  IntegratorWorkspace serial_ws, curvi_ws, curvi_arc_ws;
  std::vector<std::int64_t> hints;

  std::printf(
      "bench_advect: %s, %dx%dx%d on [%g, %g]^3, %zu seeds, %d RK4 steps of %g, "
      "%d repetitions (interleaved), median reported\n",
      analytic->describe().c_str(), kGrid, kGrid, kGrid, kLo, kHi, a.n, a.steps, a.h, a.repeat);
  const char* names[] = {"serial", "blocked", "parallel", "curvilinear", "arc", "curvilinear_arc"};
  std::map<std::string, Result> results;
  const auto none = [] {};
  for (int rep = 0; rep < a.repeat; ++rep) {
    for (const char* name : names) {
      if (!has_run(a, name)) continue;
      Result& r = results[name];
      const std::string n = name;
      if (n == "serial")
        timed(a, seeds, r, none, [&](std::vector<Vec3>& p, std::vector<Validity>& ok) {
          advance(uniform, rk4, a.h, p.data(), p.size(), ok.data(), serial_ws);
        });
      else if (n == "blocked")
        timed(a, seeds, r, none, [&](std::vector<Vec3>& p, std::vector<Validity>& ok) {
          advance_parallel(uniform, rk4, a.h, p.data(), p.size(), ok.data(), blocked_ws);
        });
      else if (n == "parallel")
        timed(a, seeds, r, none, [&](std::vector<Vec3>& p, std::vector<Validity>& ok) {
          advance_parallel(uniform, rk4, a.h, p.data(), p.size(), ok.data(), *parallel_ws);
        });
      else if (n == "curvilinear")
        timed(
            a, seeds, r, [&] { hints.assign(seeds.size(), -1); },
            [&](std::vector<Vec3>& p, std::vector<Validity>& ok) {
              advance(*curvilinear, rk4, a.h, p.data(), p.size(), ok.data(), curvi_ws,
                      hints.data());
            });
      else if (n == "arc")
        timed(a, seeds, r, none, [&](std::vector<Vec3>& p, std::vector<Validity>& ok) {
          advance_parallel(unit, rk4, a.h, p.data(), p.size(), ok.data(), arc_ws);
        });
      else if (n == "curvilinear_arc")
        timed(
            a, seeds, r, [&] { hints.assign(seeds.size(), -1); },
            [&](std::vector<Vec3>& p, std::vector<Validity>& ok) {
              advance(*unit_curvilinear, rk4, a.h, p.data(), p.size(), ok.data(), curvi_arc_ws,
                      hints.data());
            });
    }
  }

  // Every run integrates the same points: the grid runs must agree bit for bit with serial.
  const Result* serial = results.count("serial") ? &results["serial"] : nullptr;
  for (const char* name : names) {
    if (!results.count(name)) continue;
    const Result& r = results[name];
    std::size_t valid = 0;
    for (Validity v : r.validity) valid += v == Validity::valid;
    std::string note;
    if (serial && r.end.size() == serial->end.size() &&
        (std::string(name) == "blocked" || std::string(name) == "parallel"))
      note = std::memcmp(r.end.data(), serial->end.data(), r.end.size() * sizeof(Vec3)) == 0
                 ? ", bit-identical to serial"
                 : ", DIFFERS from serial";
    auto runs = [](const std::vector<double>& v) {
      std::string out;
      for (double x : v) out += " " + std::to_string(x / 1e6).substr(0, 5);
      return out;
    };
    // Fields 3 and 4 are what scripts/bench-advect.sh reads.
    std::printf(
        "RESULT %-12s %7.3f %7.3f  M corner-steps/s of wall, CPU time (runs:%s;%s); %zu of "
        "%zu points valid at the end%s\n",
        name, median(r.rates) / 1e6, median(r.cpu_rates) / 1e6, runs(r.rates).c_str(),
        runs(r.cpu_rates).c_str(), valid, r.validity.size(), note.c_str());
  }
  if (results.count("parallel") && results.count("blocked"))
    std::printf("SPEEDUP parallel/blocked on %d threads: %.2fx\n", a.threads,
                median(results["parallel"].rates) / median(results["blocked"].rates));

  if (results.count("arc") || results.count("curvilinear_arc")) {
    std::filesystem::create_directories(a.out);
    std::ostringstream params;
    params.precision(17);
    params << "grid " << kGrid << "\nlo " << kLo << "\nhi " << kHi << "\nsteps " << a.steps
           << "\nh " << a.h << "\nfield " << analytic->describe() << "\n";
    for (const auto& p : analytic->parameters())
      params << "param_" << p.name << " " << p.value << "\n";
    io::write_file_atomically(a.out + "/params.txt", params.str());
    io::write_file_atomically(a.out + "/seeds.txt", points_text(seeds, nullptr));
    for (const char* run : {"arc", "curvilinear_arc"}) {
      if (!results.count(run)) continue;
      const std::string name = std::string("ends_") + run + ".txt";
      io::write_file_atomically(a.out + "/" + name,
                                points_text(results[run].end, &results[run].validity));
      std::printf("wrote %s/%s\n", a.out.c_str(), name.c_str());
    }
    std::printf("wrote %s/params.txt, seeds.txt\n", a.out.c_str());
  }
  return 0;
}
