#include "flow/recording.h"

#include <algorithm>
#include <string>

#include "geometry/exceptions.h"

namespace bubbles::flow {

void Recording::record(const Simulation& sim) {
  if (!step_index_.empty() && sim.step_index() <= step_index_.back()) {
    throw InvalidInput(
        "recording: step " + std::to_string(sim.step_index()) +
        " is already recorded (last recorded: " + std::to_string(step_index_.back()) + ")");
  }
  if (first_.empty()) first_.push_back(0);
  const std::vector<Bubble>& all = sim.bubbles();
  for (const std::int64_t id : sim.alive()) {
    const Bubble& b = all[static_cast<std::size_t>(id)];
    RecordedBubble r;
    r.id = b.id;
    r.parent = b.parent;
    r.birth_step = b.birth_step;
    r.erosions = b.erosions;
    r.cell = b.cell;
    r.volume = b.volume;
    r.initial_volume = b.initial_volume;
    r.speed = b.speed;
    r.corner_speed = b.corner_speed;
    bubbles_.push_back(r);
  }
  first_.push_back(bubbles_.size());
  step_index_.push_back(sim.step_index());
  time_.push_back(sim.time());
}

RecordedStep Recording::step(int k) const {
  if (k < 0 || k >= size()) {
    throw InvalidInput("recording: no recorded step " + std::to_string(k) + " (" +
                       std::to_string(size()) + " recorded)");
  }
  const RecordedBubble* base = bubbles_.data();
  return {base + first_[k], base + first_[k + 1]};
}

int Recording::step_index(int k) const {
  step(k);  // range check
  return step_index_[static_cast<std::size_t>(k)];
}

double Recording::time(int k) const {
  step(k);
  return time_[static_cast<std::size_t>(k)];
}

const RecordedBubble* Recording::find(int k, std::int64_t id) const {
  const RecordedStep s = step(k);
  const RecordedBubble* it = std::lower_bound(
      s.begin(), s.end(), id, [](const RecordedBubble& b, std::int64_t v) { return b.id < v; });
  return it != s.end() && it->id == id ? it : nullptr;
}

BubbleHistory Recording::history(std::int64_t id, int last) const {
  BubbleHistory h;
  const int n = std::min(size() - 1, last);
  for (int k = 0; k <= n; ++k) {
    const RecordedBubble* b = find(k, id);
    if (!b) continue;
    h.corners_per_step.push_back(b->cell.corners);
    h.time.push_back(time_[static_cast<std::size_t>(k)]);
    h.speed.push_back(b->corner_speed);
    h.relative_volume.push_back(b->relative_volume());
  }
  return h;
}

void Recording::renumber(const std::vector<std::int64_t>& new_id) {
  const auto map = [&](std::int64_t old) {
    if (old < 0) return old;
    if (old >= static_cast<std::int64_t>(new_id.size()))
      throw InvalidInput("recording: renumber: no new id for bubble " + std::to_string(old));
    return new_id[static_cast<std::size_t>(old)];
  };
  for (const RecordedBubble& b : bubbles_) map(b.id), map(b.parent);  // all or nothing
  for (RecordedBubble& b : bubbles_) {
    b.id = map(b.id);
    b.parent = map(b.parent);
  }
  for (int k = 0; k < size(); ++k) {
    std::sort(bubbles_.begin() + static_cast<std::ptrdiff_t>(first_[k]),
              bubbles_.begin() + static_cast<std::ptrdiff_t>(first_[k + 1]),
              [](const RecordedBubble& a, const RecordedBubble& b) { return a.id < b.id; });
  }
}

}  // namespace bubbles::flow
