// One population step of 1000 bubbles (docs/performance.md): flow::Simulation::step()
// (lock-step RK4 of 8000 corners through a 64^3 grid, the life cycle's checks and events) plus
// the depth-2 surfaces of every bubble (Simulation::build_surfaces), on 1 thread (the baseline)
// and on 2, in the same run. Target: at most 40 ms a step on 2 cores.
//
// Usage: bench_population [--bubbles N] [--steps S] [--repeat R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "bench/random_cubes.h"
#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/simulation.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

std::shared_ptr<const VectorField> grid_of_vortical() {
  const int n = 64;
  const auto f = make_analytic_field("vortical");
  std::vector<Vec3> pts, v(n * n * n);
  const Vec3 origin = Vec3::Constant(-1), spacing = Vec3::Constant(2.0 / (n - 1));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) pts.push_back(origin + Vec3(i, j, k).cwiseProduct(spacing));
  std::vector<Validity> val(pts.size());
  f->sample(pts.data(), pts.size(), v.data(), val.data());
  return std::make_shared<UniformGridField>(GridDims{n, n, n}, origin, spacing, std::move(v));
}

struct Timing {
  double step_ms = 0, surfaces_ms = 0;
};

Timing run(const std::shared_ptr<const VectorField>& field, int threads, int bubbles, int steps) {
  SimulationOptions o;
  o.dt = 0.01;
  o.threads = threads;
  Simulation sim(field, o);
  bench::add_random_cubes(sim, bubbles, {0.3, 0.5, -0.9, 0.6}, 0.04, 1, "b");
  geometry::SurfaceOptions so;
  so.depth = 2;
  std::vector<geometry::Surface> surfaces;
  sim.build_surfaces(so, surfaces);  // warm the workspaces
  std::vector<double> st, su;
  for (int s = 0; s < steps; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step();
    const auto t1 = std::chrono::steady_clock::now();
    sim.build_surfaces(so, surfaces);
    const auto t2 = std::chrono::steady_clock::now();
    st.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    su.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  std::sort(st.begin(), st.end());
  std::sort(su.begin(), su.end());
  if (sim.alive().size() != static_cast<std::size_t>(bubbles))
    std::fprintf(stderr, "note: %zu of %d bubbles alive at the end\n", sim.alive().size(), bubbles);
  return {st[st.size() / 2], su[su.size() / 2]};
}

}  // namespace

int main(int argc, char** argv) {
  int bubbles = 1000, steps = 20, repeat = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--bubbles"))
      bubbles = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--steps"))
      steps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeat"))
      repeat = std::atoi(argv[i + 1]);
  }
  const auto field = grid_of_vortical();
  std::printf(
      "population step: %d bubbles, depth-2 surfaces, RK4 through a 64^3 grid; median "
      "of %d steps, best of %d repeats (interleaved)\n",
      bubbles, steps, repeat);
  Timing best[2] = {{1e30, 1e30}, {1e30, 1e30}};
  for (int r = 0; r < repeat; ++r)
    for (int t = 0; t < 2; ++t) {
      const Timing x = run(field, t + 1, bubbles, steps);
      if (x.step_ms + x.surfaces_ms < best[t].step_ms + best[t].surfaces_ms) best[t] = x;
    }
  for (int t = 0; t < 2; ++t)
    std::printf("%d thread%s: step %.2f ms + surfaces %.2f ms = %.2f ms\n", t + 1, t ? "s" : " ",
                best[t].step_ms, best[t].surfaces_ms, best[t].step_ms + best[t].surfaces_ms);
  const double one = best[0].step_ms + best[0].surfaces_ms;
  const double two = best[1].step_ms + best[1].surfaces_ms;
  std::printf("speed-up on 2 threads: %.2fx; target <= 40 ms on 2 cores: %s\n", one / two,
              two <= 40 ? "met" : "missed");
  return 0;
}
