#include "bubble_run.h"

#include <algorithm>
#include <string>

#include "flow/scene_objects.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"

namespace bubbles::paraview {

namespace {

// Indices into the per-run sum: [failed, event counts (6), bubbles per seed...].
constexpr std::size_t kFailed = 0, kEvents = 1, kSeedCounts = 7;

std::size_t event_slot(flow::EventKind kind) {
  switch (kind) {
    case flow::EventKind::erode:
      return 0;
    case flow::EventKind::split:
      return 1;
    case flow::EventKind::break_:
      return 2;
    case flow::EventKind::extinguish:
      return 3;
    case flow::EventKind::leave:
      return 4;
    case flow::EventKind::seed:
      return 5;
  }
  return 5;
}

std::string seed_name(std::size_t s) {
  return "seed " + std::to_string(s);
}

}  // namespace

RunRecord run_bubbles(std::shared_ptr<const flow::VectorField> field,
                      const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
                      const std::vector<geometry::HexCell>& seeds, const RunSettings& settings,
                      int rank, int ranks, const SumOverRanks& sum) {
  if (settings.steps < 0)
    throw InvalidInput("Number Of Steps must be >= 0, got " + std::to_string(settings.steps));
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    flow::check_seed(seeds[s], *field, nullptr, seed_name(s));
    for (const auto& o : obstacles) flow::check_seed(seeds[s], *field, o.get(), seed_name(s));
  }
  RunRecord record;
  record.dt = settings.simulation.dt;
  std::vector<std::int64_t> totals(kSeedCounts + seeds.size(), 0);

  // Local bookkeeping: for every local bubble id its seed and its rank among that seed's
  // bubbles; global ids replace the local ones once every rank's counts are known.
  std::vector<std::int32_t> seed_of;
  std::vector<std::int64_t> ordinal_of;
  std::string failure;
  std::unique_ptr<flow::Simulation> sim;
  std::size_t events_seen = 0;
  // Local seed k (local id k: seeds are added before any step) is seed rank + k * ranks.
  const auto local_seed_of = [&](std::size_t id) {
    return static_cast<std::int32_t>(static_cast<std::size_t>(rank) + id * ranks);
  };
  auto take_step = [&] {
    const auto& bubbles = sim->bubbles();
    for (std::size_t id = seed_of.size(); id < bubbles.size(); ++id) {
      const std::int64_t parent = bubbles[id].parent;
      // Seeds are the first local ids (added before any step); children follow their parent.
      seed_of.push_back(parent < 0 ? local_seed_of(id) : seed_of[parent]);
      ordinal_of.push_back(totals[kSeedCounts + seed_of.back()]++);
    }
    const auto& events = sim->events();
    for (; events_seen < events.size(); ++events_seen)
      ++totals[kEvents + event_slot(events[events_seen].kind)];
    record.recording.record(*sim);
  };
  try {
    flow::SceneObjects share;  // this rank's seeds
    share.field = field;
    share.obstacles = obstacles;
    share.simulation = settings.simulation;
    share.steps = settings.steps;
    for (std::size_t s = rank; s < seeds.size(); s += ranks)
      share.seeds.push_back({seed_name(s), seed_name(s), seeds[s]});
    sim = flow::make_simulation(share);
    take_step();
  } catch (const std::exception& e) {
    failure = e.what();
  }
  // One sum per step: the ranks stop together when one fails, and Max Bubbles counts the whole
  // population, so any number of ranks makes the bubbles one rank would (Simulation::step).
  for (int k = 1; k <= settings.steps; ++k) {
    std::vector<std::int64_t> live{failure.empty() ? 0 : 1,
                                   failure.empty() ? std::int64_t(sim->alive().size()) : 0};
    sum(live);
    if (live[0] != 0) break;
    try {
      sim->step(live[1]);
      take_step();
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (!failure.empty()) totals[kFailed] = 1;
  sum(totals);
  if (totals[kFailed] != 0)
    throw Error(failure.empty() ? std::string("the run failed on another rank (see its log)")
                                : failure);
  std::vector<std::int64_t> offset(seeds.size() + 1, 0);
  for (std::size_t s = 0; s < seeds.size(); ++s)
    offset[s + 1] = offset[s] + totals[kSeedCounts + s];
  record.total_bubbles = offset.back();
  for (std::size_t i = 0; i < 6; ++i) record.event_counts[i] = totals[kEvents + i];
  std::vector<std::int64_t> global(seed_of.size());
  for (std::size_t local = 0; local < seed_of.size(); ++local)
    global[local] = offset[seed_of[local]] + ordinal_of[local];
  record.recording.renumber(global);
  return record;
}

}  // namespace bubbles::paraview
