#include "bubble_run.h"

#include <algorithm>
#include <string>

#include "flow/seeds.h"
#include "geometry/exceptions.h"

namespace bubbles::paraview {

namespace {

// Indices into the per-run sum: [failed, event counts (6), bubbles per seed...].
constexpr std::size_t kFailed = 0, kEvents = 1, kSeedCounts = 7;

std::size_t event_slot(flow::EventKind kind) {
  switch (kind) {
    case flow::EventKind::erode: return 0;
    case flow::EventKind::split: return 1;
    case flow::EventKind::break_: return 2;
    case flow::EventKind::extinguish: return 3;
    case flow::EventKind::leave: return 4;
    case flow::EventKind::seed: return 5;
  }
  return 5;
}

std::string seed_name(std::size_t s) { return "seed " + std::to_string(s); }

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
  record.steps.resize(settings.steps + 1);
  std::vector<std::int64_t> totals(kSeedCounts + seeds.size(), 0);

  // Local bookkeeping: for every local bubble id its seed, its rank among that seed's bubbles
  // and its erode count; global ids replace the ordinals once every rank's counts are known.
  std::vector<std::int32_t> seed_of;
  std::vector<std::int64_t> ordinal_of;
  std::vector<std::int32_t> erosions;
  std::string failure;
  try {
    flow::Simulation sim(field, settings.simulation);
    for (const auto& o : obstacles) sim.add_obstacle(o);
    for (std::size_t s = rank; s < seeds.size(); s += ranks) sim.add_seed(seeds[s], seed_name(s));
    std::vector<std::int32_t> local_seed;  // seed index of the k-th seed added
    for (std::size_t s = rank; s < seeds.size(); s += ranks) local_seed.push_back(int(s));
    std::size_t events_seen = 0;
    auto take_step = [&](int k) {
      const auto& bubbles = sim.bubbles();
      for (std::size_t id = seed_of.size(); id < bubbles.size(); ++id) {
        const std::int64_t parent = bubbles[id].parent;
        // Seeds are the first local ids (added before any step); children follow their parent.
        seed_of.push_back(parent < 0 ? local_seed[id] : seed_of[parent]);
        ordinal_of.push_back(totals[kSeedCounts + seed_of.back()]++);
        erosions.push_back(0);
      }
      const auto& events = sim.events();
      for (; events_seen < events.size(); ++events_seen) {
        const flow::Event& e = events[events_seen];
        if (e.kind == flow::EventKind::erode) ++erosions[e.bubble];
        ++totals[kEvents + event_slot(e.kind)];
      }
      std::vector<BubbleState>& out = record.steps[k];
      out.reserve(sim.alive().size());
      for (std::int64_t id : sim.alive()) {
        const flow::Bubble& b = bubbles[id];
        BubbleState st;
        st.id = id;  // local until the ids are made global
        st.parent = b.parent;
        st.seed = seed_of[id];
        st.erosions = erosions[id];
        st.cell = b.cell;
        st.volume = b.volume;
        st.relative_volume = b.relative_volume();
        st.speed = b.speed;
        st.corner_speed = b.corner_speed;
        out.push_back(st);
      }
    };
    take_step(0);
    for (int k = 1; k <= settings.steps; ++k) {
      sim.step();
      take_step(k);
    }
  } catch (const std::exception& e) {
    failure = e.what();
    totals[kFailed] = 1;
  }
  sum(totals);
  if (totals[kFailed] != 0)
    throw Error(failure.empty() ? std::string("the run failed on another rank (see its log)")
                                : failure);
  std::vector<std::int64_t> offset(seeds.size() + 1, 0);
  for (std::size_t s = 0; s < seeds.size(); ++s)
    offset[s + 1] = offset[s] + totals[kSeedCounts + s];
  record.total_bubbles = offset.back();
  for (std::size_t i = 0; i < 6; ++i) record.event_counts[i] = totals[kEvents + i];
  auto global = [&](std::int64_t local) {
    return local < 0 ? local : offset[seed_of[local]] + ordinal_of[local];
  };
  for (auto& step : record.steps) {
    for (BubbleState& st : step) {
      st.parent = global(st.parent);
      st.id = global(st.id);
    }
    std::sort(step.begin(), step.end(),
              [](const BubbleState& a, const BubbleState& b) { return a.id < b.id; });
  }
  return record;
}

flow::BubbleHistory bubble_history(const RunRecord& record, std::int64_t id, int last) {
  flow::BubbleHistory h;
  last = std::min<int>(last, static_cast<int>(record.steps.size()) - 1);
  for (int k = 0; k <= last; ++k) {
    const auto& step = record.steps[k];
    auto it = std::lower_bound(step.begin(), step.end(), id,
                               [](const BubbleState& b, std::int64_t v) { return b.id < v; });
    if (it == step.end() || it->id != id) continue;
    h.corners_per_step.push_back(it->cell.corners);
    h.time.push_back(k * record.dt);
    h.speed.push_back(it->corner_speed);
    h.relative_volume.push_back(it->relative_volume);
  }
  return h;
}

}  // namespace bubbles::paraview
