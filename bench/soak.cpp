// Soak run (docs/reliability.md): 10,000 bubbles for 1000 steps in the vortical field with break
// on, on all cores, depth-2 surfaces of every live bubble every 100 steps. Prints time, the live
// count and the resident memory (VmRSS, VmHWM from /proc/self/status) every 100 steps, so that
// memory can be seen to stay flat after warm-up. Run under LeakSanitizer by building with
// -fsanitize=address (docs/reliability.md).
//
// Usage: soak [--bubbles N] [--steps S] [--threads T]
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "bench/random_cubes.h"
#include "flow/analytic.h"
#include "flow/simulation.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key));
  return -1;
}

// Every operator new of the process is counted, so that the table shows the allocations a step
// makes (the hot path is meant to make none per bubble).
std::atomic<std::uint64_t> g_news{0};

}  // namespace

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

namespace {

int main_soak(int argc, char** argv) {
  int bubbles = 10000, steps = 1000, threads = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--bubbles")) bubbles = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
  }
  SimulationOptions o;
  o.dt = 0.01;
  o.threads = threads;
  o.break_enabled = true;
  o.break_options.max_aspect_ratio = 3;
  o.break_options.min_size = 0.05;
  o.max_bubbles = 4 * bubbles;  // the cascade stops here
  std::shared_ptr<const VectorField> field(
      make_analytic_field("vortical", {{"swirl_decay", 1.0}, {"stretch", 0.05}}));
  Simulation sim(field, o);
  bench::add_random_cubes(sim, bubbles, {0.3, 1.2, -1, 2}, 0.04, 3, "s");
  geometry::SurfaceOptions so;
  so.depth = 2;
  std::vector<geometry::Surface> surfaces;
  const auto t0 = std::chrono::steady_clock::now();
  std::printf(
      "soak: %d bubbles, %d steps, vortical (swirl_decay 1, stretch 0.05), break on, "
      "max_bubbles %d\n",
      bubbles, steps, o.max_bubbles);
  std::printf("%6s %9s %9s %10s %10s %10s %10s %12s\n", "step", "seconds", "alive", "events",
              "rss_MB", "peak_MB", "heap_MB", "news/step");
  std::uint64_t news_before = g_news.load();
  for (int s = 1; s <= steps; ++s) {
    if (s % 100 == 1) news_before = g_news.load();
    sim.step();
    if (s % 100 == 0 || s == steps) {
      sim.build_surfaces(so, surfaces);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // heap_MB: bytes malloc has handed out and not had back (glibc's mallinfo2), which RSS
      // can hide (untouched pages) or exaggerate (pages kept after free).
      const struct mallinfo2 mi = mallinfo2();
      const std::uint64_t news = g_news.load() - news_before;
      std::printf("%6d %9.2f %9zu %10zu %10.1f %10.1f %10.1f %12.1f\n", s, t, sim.alive().size(),
                  sim.events().size(), status_kb("VmRSS:") / 1024.0, status_kb("VmHWM:") / 1024.0,
                  static_cast<double>(mi.uordblks + mi.hblkhd) / (1024.0 * 1024.0),
                  static_cast<double>(news) / 100.0);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return main_soak(argc, argv);
}
