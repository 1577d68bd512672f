#pragma once
// One run of the filter: seeds partitioned over ranks, each rank advancing its share with a
// flow::Simulation (flow::make_simulation), every step's live bubbles recorded (the filter's cache:
// ParaView's time requests then pick a step instead of re-simulating). No VTK here; the ranks talk
// through one callback.
//
// Partition-independent results: bubbles never interact (docs/lifecycle.md), so a bubble's
// corners do not depend on which other seeds share its Simulation. Seed s goes to rank
// s mod ranks. Ids are made global after the run: a bubble's id is the number of bubbles of the
// seeds before its seed, over the whole run, plus its rank among its own seed's descendants in
// creation order (which no partition changes). So any number of ranks gives the same bubbles,
// bitwise, with the same ids, as one rank. SimulationOptions::max_bubbles caps the whole
// population: the ranks sum their live bubbles before every step (Simulation::step(population)).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "flow/field.h"
#include "flow/recording.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"

namespace bubbles::paraview {

struct RunSettings {
  flow::SimulationOptions simulation;  ///< the library's defaults (RK4, dt 0.01, erode + split)
  int steps = 100;                     ///< steps after the seeds, >= 0
};

struct RunRecord {
  double dt = 0;
  /// Recorded step k: this rank's live bubbles after k steps (k = 0: the seeds), ascending
  /// global id (flow/recording.h; ids and parents made global with Recording::renumber).
  flow::Recording recording;
  std::int64_t total_bubbles = 0;  ///< bubbles ever, over all ranks
  /// Life-cycle events over all ranks: erode, split, break, extinguish, leave.
  std::array<std::int64_t, 6> event_counts{};
};

/// Sums the vector element-wise over all ranks, in place, on every rank (a no-op on one rank).
/// Collective: every rank calls it the same number of times with the same length.
using SumOverRanks = std::function<void(std::vector<std::int64_t>&)>;

/// Runs the seeds through `field`. Every seed is checked on every rank first (flow::check_seed,
/// against the field and every obstacle), so a bad seed throws InvalidInput naming it on all ranks
/// alike, before any collective call. A failure during the run on any rank throws bubbles::Error
/// on every rank (the ranks agree through the sums). `sum` is called once per step (the live
/// bubbles and whether a rank failed; all ranks stop together) and once at the end, on success
/// or failure: steps + 1 times on every rank, or fewer, alike on every rank, after a failure.
RunRecord run_bubbles(std::shared_ptr<const flow::VectorField> field,
                      const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
                      const std::vector<geometry::HexCell>& seeds, const RunSettings& settings,
                      int rank, int ranks, const SumOverRanks& sum);

}  // namespace bubbles::paraview
