#pragma once
// Shared by the population benchmark and the soak: seeds a simulation with many small cubes at
// random around the z axis (where the analytic vortical field swirls).
#include <cmath>
#include <random>

#include "flow/seeds.h"
#include "flow/simulation.h"

namespace bubbles::bench {

/// Where the cubes go: radius from the z axis in [r_lo, r_lo + r_span], height in
/// [z_lo, z_lo + z_span].
struct CubeRing {
  double r_lo = 0.3, r_span = 0.5, z_lo = -0.9, z_span = 0.6;
};

/// Adds `n` axis-aligned cubes of edge `edge`, centres drawn from `ring` with std::mt19937(seed)
/// (radius, angle, height in that order: the same seeds give the same population), named `name`.
inline void add_random_cubes(flow::Simulation& sim, int n, const CubeRing& ring, double edge,
                             unsigned seed, const char* name) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int b = 0; b < n; ++b) {
    const double r = ring.r_lo + ring.r_span * u(rng);
    const double a = 6.283185307179586 * u(rng);
    flow::BoxSeed s;
    s.centre = geometry::Vec3(r * std::cos(a), r * std::sin(a), ring.z_lo + ring.z_span * u(rng));
    s.size = geometry::Vec3::Constant(edge);
    sim.add_seed(flow::seed_box(s), name);
  }
}

}  // namespace bubbles::bench
