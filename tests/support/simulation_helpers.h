#pragma once
// Small helpers the flow tests share: an axis-aligned cell between two corners, the count of one
// kind of life-cycle event, and single-threaded options.
#include "flow/simulation.h"
#include "geometry/hex_cell.h"

namespace bubbles::testing {

/// The axis-aligned cell with lowest corner `lo` and highest `hi`, in VTK corner order.
inline geometry::HexCell box_between(const geometry::Vec3& lo, const geometry::Vec3& hi) {
  geometry::HexCell c;
  for (int i = 0; i < 8; ++i) {
    const auto& u = geometry::kUnitCubeCorners[i];
    c.corners[i] = lo + (hi - lo).cwiseProduct(geometry::Vec3(u[0], u[1], u[2]));
  }
  return c;
}

/// How many events of `kind` the simulation has had.
inline int event_count(const flow::Simulation& sim, flow::EventKind kind) {
  int n = 0;
  for (const flow::Event& e : sim.events()) n += e.kind == kind ? 1 : 0;
  return n;
}

/// Simulation options with time step `dt` on one thread (a run the tests can follow exactly).
inline flow::SimulationOptions serial_options(double dt = 0.02) {
  flow::SimulationOptions o;
  o.dt = dt;
  o.threads = 1;
  return o;
}

}  // namespace bubbles::testing
