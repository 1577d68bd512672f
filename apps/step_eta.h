#pragma once
// The remaining-time estimate of `bubbles run`'s progress line: the mean duration of the most
// recent steps (a moving window) times the steps left. The first step is left out (it pays for
// thread start-up, the first surface allocations and page faults: one slow step would otherwise
// make the first ETA many times the real run), and no estimate is given until a few steps have
// been timed. The window should span whole output periods (window_for_output_every): a step that
// writes files is much slower than one that does not, and a window of whole periods averages them
// in their true proportion instead of swinging with each written step.
//
// Pure arithmetic on the durations it is given (no clock), so that it is tested on synthetic
// times. Header-only: apps/run_command.cpp and tests/apps/step_eta_test.cpp both include it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace bubbles::apps {

struct EtaOptions {
  int warmup_steps = 1;  ///< first steps left out of the average (start-up costs)
  int min_steps = 3;     ///< steps timed after the warm-up before an estimate is given
  int window = 20;       ///< the most recent steps averaged (>= 1)
};

/// The window for a run that writes every `every`-th step: whole output periods, at least 20
/// steps, at most 100000 (the memory of the window). Thread-safe.
inline int window_for_output_every(int every) {
  const int period = std::clamp(every, 1, 100000);
  const int periods = (20 + period - 1) / period;
  return std::min(100000, period * periods);
}

/// Estimates the time left of a run of `total_steps` steps from the durations of the recent
/// steps. Not thread-safe (one per progress line).
class StepEta {
 public:
  explicit StepEta(int total_steps, EtaOptions options = {})
      : total_(total_steps), options_(options) {
    options_.window = std::max(1, options_.window);
  }

  /// Records that the run reached step `done` `seconds` after it reached the previous step
  /// recorded (step 0 at the start): the time is shared evenly by the steps in between. A
  /// `done` not above the last one recorded, or a negative or non-finite time, is ignored.
  void record(int done, double seconds) {
    const int steps = done - done_;
    if (steps <= 0 || !std::isfinite(seconds) || seconds < 0) return;
    done_ = done;
    const double per_step = seconds / steps;
    for (int s = 0; s < steps; ++s) {
      if (seen_++ < options_.warmup_steps) continue;
      if (recent_.size() < static_cast<std::size_t>(options_.window)) {
        recent_.push_back(per_step);
      } else {
        recent_[next_] = per_step;
        next_ = (next_ + 1) % recent_.size();
      }
    }
  }

  /// True once min_steps steps after the warm-up have been timed.
  bool ready() const {
    return !recent_.empty() && recent_.size() >= static_cast<std::size_t>(options_.min_steps);
  }
  /// The mean duration of a step in the window, in seconds; NaN until ready().
  double seconds_per_step() const {
    if (!ready()) return NAN;
    double sum = 0;
    for (const double d : recent_) sum += d;
    return sum / static_cast<double>(recent_.size());
  }
  /// seconds_per_step() times the steps left (0 at the end); NaN until ready().
  double remaining_seconds() const {
    if (!ready()) return NAN;
    return seconds_per_step() * (done_ < total_ ? total_ - done_ : 0);
  }

 private:
  int total_;
  EtaOptions options_;
  int done_ = 0;                // the last step recorded
  int seen_ = 0;                // steps recorded, warm-up included
  std::vector<double> recent_;  // the window's durations, a ring once full
  std::size_t next_ = 0;        // the oldest entry once full
};

}  // namespace bubbles::apps
