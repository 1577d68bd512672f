#pragma once
// What a run looked like at every recorded step: each step's live bubbles stored once, in one
// flat array. Corner histories (for traces, flow/traces.h), the viewer's earlier frames and the
// ParaView filter's time steps are all read from it, so a simulation itself keeps no history.
//
// A Recording is a plain value: record() appends, everything else reads. Reading from several
// threads is safe; record() and renumber() must not run concurrently with anything else.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "flow/simulation.h"
#include "flow/traces.h"

namespace bubbles::flow {

/// One live bubble at one recorded step: what drawing, colouring, picking and traces need.
struct RecordedBubble {
  std::int64_t id = -1;
  std::int64_t parent = -1;  ///< -1 for a seed
  int birth_step = 0;
  int erosions = 0;  ///< erode events of this bubble up to this step (Bubble::erosions)
  HexCell cell;
  double volume = 0;          ///< Bubble::volume
  double initial_volume = 0;  ///< Bubble::initial_volume (V0)
  double speed = 0;           ///< mean corner speed (NaN when no corner is valid)
  std::array<double, 8> corner_speed{};
  double relative_volume() const { return volume / initial_volume; }
};

/// A contiguous, read-only range of recorded bubbles (C++17 has no std::span).
struct RecordedStep {
  const RecordedBubble* first = nullptr;
  const RecordedBubble* last = nullptr;
  const RecordedBubble* begin() const { return first; }
  const RecordedBubble* end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
  bool empty() const { return first == last; }
  const RecordedBubble& operator[](std::size_t i) const { return first[i]; }
};

class Recording {
 public:
  /// Appends the simulation's current state as the next recorded step: its live bubbles in
  /// ascending id, its step index and time. Call it once after the seeds are added and once
  /// after each step() to record the whole run. Throws InvalidInput when the simulation's step
  /// index is not greater than the last recorded one.
  void record(const Simulation& sim);

  /// Recorded steps, and bubbles over all of them.
  int size() const { return static_cast<int>(step_index_.size()); }
  bool empty() const { return step_index_.empty(); }
  std::size_t bubble_count() const { return bubbles_.size(); }

  /// The live bubbles of recorded step k (0 <= k < size(), else InvalidInput), ascending id.
  RecordedStep step(int k) const;
  int step_index(int k) const;  ///< Simulation::step_index() when step k was recorded
  double time(int k) const;     ///< Simulation::time() when step k was recorded

  /// Bubble `id` at recorded step k, or nullptr when it was not alive then (binary search).
  const RecordedBubble* find(int k, std::int64_t id) const;

  /// The corners, time, corner speeds and V/V0 of bubble `id` at every recorded step up to and
  /// including recorded step `last` at which it was alive (flow/traces.h). Empty when it never
  /// was. Allocates; not for a per-step hot path.
  BubbleHistory history(std::int64_t id, int last = std::numeric_limits<int>::max()) const;

  /// Replaces every id and parent id by new_id[old] (parents of -1 stay -1) and re-sorts each
  /// step by the new ids. Throws InvalidInput when an id is outside new_id. Used to make ids
  /// global after a partitioned run (paraview/plugin).
  void renumber(const std::vector<std::int64_t>& new_id);

 private:
  std::vector<RecordedBubble> bubbles_;  // every step's bubbles, step after step
  std::vector<std::size_t> first_;       // size() + 1 offsets into bubbles_
  std::vector<int> step_index_;
  std::vector<double> time_;
};

}  // namespace bubbles::flow
