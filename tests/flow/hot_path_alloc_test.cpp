// The per-bubble, per-step work is the hot path and makes no heap allocation once warm: a
// Simulation step over many bubbles, and the surfaces built for them, call operator new zero
// times. (The soak found two allocations per bubble per step in geometry::bounding_volume.)
// One thread, so that the warm-up surely covers every thread: a worker thread that first gets
// work later builds its own workspace then (4 allocations, once; seen with 2 threads).
// This binary's operator new is replaced by a counting one; under AddressSanitizer, whose own
// operator new must stay, the test is skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/seeds.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"

#if defined(__SANITIZE_ADDRESS__)
#define BUBBLES_COUNT_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BUBBLES_COUNT_NEW 0
#endif
#endif
#ifndef BUBBLES_COUNT_NEW
#define BUBBLES_COUNT_NEW 1
#endif

namespace {
std::atomic<long> g_news{0};
}  // namespace

#if BUBBLES_COUNT_NEW
void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

namespace bubbles::flow {
namespace {

void seed(Simulation& sim, int n, double radius_lo, double radius_hi, double z_lo, double z_hi) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int b = 0; b < n; ++b) {
    const double r = radius_lo + (radius_hi - radius_lo) * u(rng), a = 6.283185307179586 * u(rng);
    BoxSeed s;
    s.centre = Vec3(r * std::cos(a), r * std::sin(a), z_lo + (z_hi - z_lo) * u(rng));
    s.size = Vec3::Constant(0.05);
    sim.add_seed(seed_box(s), "s");
  }
}

// Warm up for `warm_up` steps, then count operator new over `steps` steps with surfaces built
// after each. `adaptive_surfaces`, when given, gets how many of the last step's surfaces were
// refined.
long news_in_steady_steps(Simulation& sim, int steps, bool adaptive = false,
                          int* adaptive_surfaces = nullptr, int warm_up = 3) {
  geometry::SurfaceOptions so;
  so.depth = 2;
  so.adaptive.enabled = adaptive;
  std::vector<geometry::Surface> surfaces;
  for (int s = 0; s < warm_up; ++s) {
    sim.step();
    sim.build_surfaces(so, surfaces);
  }
  const long before = g_news.load();
  for (int s = 0; s < steps; ++s) {
    sim.step();
    sim.build_surfaces(so, surfaces);
  }
  const long news = g_news.load() - before;
  if (adaptive_surfaces) {
    *adaptive_surfaces = 0;
    for (const geometry::Surface& s : surfaces) *adaptive_surfaces += geometry::is_adaptive(s);
  }
  return news;
}

TEST(HotPath, SteadyStepsInAnAnalyticFieldAllocateNothing) {
  if (!BUBBLES_COUNT_NEW) GTEST_SKIP() << "operator new is AddressSanitizer's here";
  SimulationOptions o;
  o.dt = 0.01;
  o.threads = 1;
  o.break_enabled = true;  // tested every step, never met by these small cubes
  Simulation sim(std::shared_ptr<const VectorField>(make_analytic_field("vortical", {})), o);
  seed(sim, 300, 0.3, 1.2, -0.5, 0.5);
  EXPECT_EQ(news_in_steady_steps(sim, 10), 0);
  EXPECT_EQ(sim.alive().size(), 300u);  // the steady state really was steady
}

TEST(HotPath, SteadyAdaptiveStepsAllocateNothing) {
  if (!BUBBLES_COUNT_NEW) GTEST_SKIP() << "operator new is AddressSanitizer's here";
  // Adaptive surfaces differ in size from bubble to bubble and step to step; once the
  // workspaces and the surfaces have grown to the largest, a step allocates nothing.
  SimulationOptions o;
  o.dt = 0.01;
  o.threads = 1;
  Simulation sim(std::shared_ptr<const VectorField>(make_analytic_field("vortical", {})), o);
  // The study's thin cells (3-10% thick, jittered) made 0.05 across: their rims bend by about
  // 30 degrees and refined they are smoother, so the refined surfaces are kept (a cube's
  // bubble, at 18 degrees, is not refined by default).
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  for (int b = 0; b < 100; ++b) {
    geometry::HexCell cell = geometry::random_cell(geometry::CellKind::thin, 500 + b);
    Vec3 centre = Vec3::Zero();
    for (const Vec3& c : cell.corners) centre += c / 8.0;
    double size = 0;
    for (const Vec3& c : cell.corners) size = std::max(size, (c - centre).norm());
    const double r = 0.3 + 0.9 * u(rng), a = 6.283185307179586 * u(rng);
    const Vec3 at(r * std::cos(a), r * std::sin(a), u(rng) - 0.5);
    for (Vec3& c : cell.corners) c = at + (c - centre) * (0.025 / size);
    sim.add_seed(cell, "s");
  }
  int refined = 0;
  // The usual three warm-up steps: every table is reserved for the budget on first use (the
  // corner table for valences up to 24; these cells reach 14), so once every surface has been
  // refined, which these are from the first step, nothing grows.
  EXPECT_EQ(news_in_steady_steps(sim, 10, true, &refined), 0);
  EXPECT_EQ(sim.alive().size(), 100u);
  EXPECT_GT(refined, 50) << "too few bubbles were refined for the test to mean anything";
  std::printf("[ info ] %d of 100 surfaces refined in the last step\n", refined);
}

TEST(HotPath, SteadyStepsInAGridFieldAllocateNothing) {
  if (!BUBBLES_COUNT_NEW) GTEST_SKIP() << "operator new is AddressSanitizer's here";
  // Rigid rotation about z sampled on a uniform 21^3 grid over [-2, 2]^3.
  const GridDims d{21, 21, 21};
  std::vector<Vec3> v;
  for (int k = 0; k < 21; ++k)
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 21; ++i) v.emplace_back(-(-2 + 0.2 * j), -2 + 0.2 * i, 0.0);
  auto field = std::make_shared<UniformGridField>(d, Vec3(-2, -2, -2), Vec3::Constant(0.2), v);
  SimulationOptions o;
  o.dt = 0.01;
  o.threads = 1;
  Simulation sim(field, o);
  seed(sim, 300, 0.3, 1.2, -0.5, 0.5);
  EXPECT_EQ(news_in_steady_steps(sim, 10), 0);
  EXPECT_EQ(sim.alive().size(), 300u);
}

}  // namespace
}  // namespace bubbles::flow
