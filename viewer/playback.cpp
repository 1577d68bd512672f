#include "viewer/playback.h"

#include <algorithm>
#include <exception>
#include <optional>
#include <utility>

namespace bubbles::viewer {

Playback::Playback(ViewerScene scene) {
  surface_ = scene.objects.surface;
  options_ = scene.display;
  restart_scene_ = std::make_unique<ViewerScene>(std::move(scene));
  generation_ = 1;
  thread_ = std::thread([this] { work(); });
}

Playback::~Playback() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Playback::request_step(int step) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    requested_step_ = std::max(0, step);
    ++generation_;
  }
  wake_.notify_all();
}

void Playback::request_display(const geometry::SurfaceOptions& surface,
                               const FrameOptions& options) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    surface_ = surface;
    options_ = options;
    ++generation_;
  }
  wake_.notify_all();
}

void Playback::restart(ViewerScene scene, int step) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    restart_scene_ = std::make_unique<ViewerScene>(std::move(scene));
    requested_step_ = std::max(0, step);
    ++generation_;
  }
  wake_.notify_all();
}

std::shared_ptr<const Published> Playback::take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!published_ || published_->generation == taken_generation_) return nullptr;
  taken_generation_ = published_->generation;
  return published_;
}

PlaybackStatus Playback::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  PlaybackStatus s;
  s.requested_step = requested_step_;
  s.steps_done = steps_done_;
  s.busy = published_generation_ != generation_;
  s.error = error_;
  return s;
}

bool Playback::idle() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return published_generation_ == generation_;
}

void Playback::work() {
  std::unique_ptr<Run> run;
  FrameBuilder builder;
  std::shared_ptr<const Mesh> walls;
  Box run_bounds;
  int bounded = 0;  // recorded steps already in run_bounds
  const auto grow_bounds = [&] {
    for (; bounded < run->recording().size(); ++bounded)
      for (const flow::RecordedBubble& b : run->recording().step(bounded))
        for (const Vec3& c : b.cell.corners) run_bounds.add(c);
  };
  // A run's output: the extremes of what colours it over every written step, per colouring.
  std::optional<std::pair<std::pair<std::string, ColourScalar>, std::pair<double, double>>>
      output_seen;
  std::uint64_t done = 0;
  for (;;) {
    std::uint64_t gen = 0;
    int target = 0;
    geometry::SurfaceOptions surface;
    FrameOptions options;
    std::unique_ptr<ViewerScene> fresh;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != done; });
      if (stop_) return;
      gen = generation_;
      target = requested_step_;
      surface = surface_;
      options = options_;
      fresh = std::move(restart_scene_);
    }
    try {
      if (fresh) {
        scene_ = std::move(*fresh);
        run.reset();
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          steps_done_ = 0;
          error_.clear();
        }
        walls = wall_mesh(scene_);
        output_seen.reset();
        run_bounds = Box();
        bounded = 0;
        if (scene_.output) {
          for (const OutputBubbles& b : *scene_.output_steps)
            for (const Vec3& p : b.positions) run_bounds.add(p);
          const std::lock_guard<std::mutex> lock(mutex_);
          steps_done_ = static_cast<int>(scene_.output->steps.size()) - 1;
        } else {
          run = std::make_unique<Run>(scene_);
        }
      }
      if (scene_.output) {  // a run's output: every step is there already
        const auto& steps = *scene_.output_steps;
        const std::size_t last = steps.size() - 1;
        const std::size_t shown = std::min(static_cast<std::size_t>(std::max(target, 0)), last);
        auto pub = std::make_shared<Published>();
        // The run's observed extremes, scanned once per colouring (every vertex of every step).
        const auto key = std::make_pair(options.colour_array, options.scalar);
        if (!output_seen || output_seen->first != key)
          output_seen.emplace(key, output_values_of(steps, options));
        const auto [lo, hi] =
            options.range_per_step ? output_values(steps[shown], options) : output_seen->second;
        output_frame(scene_.output->steps[shown], steps[shown], options,
                     output_colour_range(lo, hi, options), domain_box(scene_),
                     scene_.objects.obstacles, pub->frame);
        pub->frame.walls = walls;
        pub->run_bounds = run_bounds;
        pub->steps_done = static_cast<int>(last);
        pub->shown = static_cast<int>(shown);
        pub->generation = gen;
        done = gen;
        const std::lock_guard<std::mutex> lock(mutex_);
        published_ = std::move(pub);
        published_generation_ = gen;
        continue;
      }
      if (!run) {  // the last restart failed: nothing to show until the next one
        done = gen;
        const std::lock_guard<std::mutex> lock(mutex_);
        published_generation_ = gen;
        continue;
      }
      // Step one at a time so that a newer request (or a stop) is seen between steps.
      bool superseded = false;
      while (run->steps_done() < target) {
        run->advance_to(run->steps_done() + 1);
        const std::lock_guard<std::mutex> lock(mutex_);
        steps_done_ = run->steps_done();
        if (stop_) return;
        if (restart_scene_) {
          superseded = true;
          break;
        }
        target = std::max(requested_step_, 0);
        if (generation_ != gen) gen = generation_, surface = surface_, options = options_;
      }
      if (superseded) continue;
      auto pub = std::make_shared<Published>();
      const int shown = std::min(target, run->steps_done());
      builder.build(run->recording(), shown, scene_.objects.obstacles, domain_box(scene_), surface,
                    options, pub->frame);
      pub->frame.walls = walls;
      grow_bounds();
      pub->run_bounds = run_bounds;
      for (const flow::Event& e : run->simulation().events()) {
        if (e.step <= shown) pub->events.push_back(e);
      }
      pub->steps_done = run->steps_done();
      pub->shown = shown;
      pub->generation = gen;
      done = gen;
      const std::lock_guard<std::mutex> lock(mutex_);
      published_ = std::move(pub);
      published_generation_ = gen;
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
      if (fresh) run.reset();
      done = gen;
      published_generation_ = gen;
    }
  }
}

}  // namespace bubbles::viewer
