#pragma once
// The window's background worker: it owns the Run, computes steps as they are asked for and
// builds the frame of the shown step, so that the UI thread only uploads finished frames.
// Requests are numbered; the worker always serves the newest one, dropping stale work.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "viewer/frame.h"
#include "viewer/scene.h"

namespace bubbles::viewer {

/// A finished frame with what the panels show beside it.
struct Published {
  Frame frame;
  std::vector<flow::Event> events;  ///< every event up to frame.step
  int steps_done = 0;               ///< steps recorded so far
  /// The step shown as requested: the recorded step, or for a run's output the index of the
  /// written step (frame.step is then the simulation step it was written at).
  int shown = 0;
  Box run_bounds;                   ///< of every cell of every step recorded so far
  std::uint64_t generation = 0;     ///< the request it answers
};

struct PlaybackStatus {
  int requested_step = 0;
  int steps_done = 0;
  bool busy = false;  ///< a request is not yet answered
  std::string error;  ///< the last failure (seed rejected, step threw), empty when none
};

class Playback {
 public:
  /// Starts the worker on `scene` at step 0.
  explicit Playback(ViewerScene scene);
  ~Playback();  ///< stops and joins the worker
  Playback(const Playback&) = delete;
  Playback& operator=(const Playback&) = delete;

  /// Show `step` (>= 0): computes the steps up to it if needed.
  void request_step(int step);
  /// Rebuild the shown frame with new surface / frame options (no re-simulation).
  void request_display(const geometry::SurfaceOptions& surface, const FrameOptions& options);
  /// A new run of `scene` from step 0 (edited seeds or options), shown at step `step`.
  void restart(ViewerScene scene, int step = 0);

  /// The newest published frame if it is newer than the last one taken, else null.
  std::shared_ptr<const Published> take();
  PlaybackStatus status() const;
  /// True when the last request has been published (and taken or not).
  bool idle() const;

 private:
  void work();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::uint64_t generation_ = 0, published_generation_ = 0, taken_generation_ = 0;
  int requested_step_ = 0;
  geometry::SurfaceOptions surface_;
  FrameOptions options_;
  std::unique_ptr<ViewerScene> restart_scene_;  // set by restart(), consumed by the worker
  ViewerScene scene_;                           // the scene of the current run (worker only)
  std::shared_ptr<const Published> published_;
  int steps_done_ = 0;
  std::string error_;
  std::thread thread_;
};

}  // namespace bubbles::viewer
