#include "viewer/frame_arrays.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cstring>
#include <tuple>
#include <vector>

#include "flow/bubble_surface.h"
#include "geometry/exceptions.h"
#include "geometry/spline_bubble.h"

namespace bubbles::viewer {
namespace {

// Every option that changes a surface's positions (not the observer, which is ignored).
auto surface_key(const geometry::SurfaceOptions& s) {
  return std::make_tuple(
      s.depth, s.fairing, s.iterations_per_level, s.final_iterations, s.finishing_pairs,
      s.finishing_lambda, s.finishing_mu, s.normalised_frame, s.radial_iterations,
      s.radial_threshold_deg, s.radial_volume_weight, s.radial_volume_weight_hard,
      s.radial_volume_floor, s.radial_volume_weight_floor, s.refinish_rounds,
      s.refinish_threshold_deg, s.sliver_edge_ratio, s.lambda, s.hibernate_face_centres, s.hard_rule,
      s.containment_margin,
      s.adaptive.enabled, s.adaptive.max_triangles, s.adaptive.angle_threshold_deg,
      s.adaptive.rounds, s.adaptive.radial_iterations);
}

void mix(std::uint64_t& h, std::uint64_t word) {
  // FNV-1a over the word's bytes.
  for (int i = 0; i < 8; ++i) {
    h ^= (word >> (8 * i)) & 0xffu;
    h *= 1099511628211ull;
  }
}

}  // namespace

std::size_t colour_array_index(const FrameOptions& options) {
  const flow::PointArrays* arrays = options.point_arrays.get();
  if (arrays == nullptr) {
    throw InvalidInput("colour array '" + options.colour_array +
                       "': the field has no point arrays (only a gridded field read from a file "
                       "has them)");
  }
  const std::size_t k = arrays->find(options.colour_array);
  if (k == arrays->size()) {
    throw InvalidInput(
        "colour array '" + options.colour_array +
        "': the field has no such point array (its point arrays: " + arrays->names_text() + ")");
  }
  return k;
}

std::uint64_t step_fingerprint(const flow::RecordedStep& step) {
  std::uint64_t h = 14695981039346656037ull;
  mix(h, step.size());
  for (const flow::RecordedBubble& b : step) {
    mix(h, static_cast<std::uint64_t>(b.id));
    for (const Vec3& c : b.cell.corners) {
      for (int k = 0; k < 3; ++k) {
        std::uint64_t bits = 0;
        const double v = c[k];
        std::memcpy(&bits, &v, sizeof bits);
        mix(h, bits);
      }
    }
  }
  return h;
}

struct ArrayRanges::Impl {
  struct Scratch {
    geometry::SurfaceWorkspace work;
    geometry::Surface surface;
    std::vector<std::vector<double>> values;
    ValueRange seen;
  };
  struct Kept {
    bool valid = false;
    std::uint64_t fingerprint = 0;
    ValueRange range;
  };
  // The key every kept range shares; a change drops them all.
  std::shared_ptr<const flow::PointArrays> arrays;
  std::size_t array = 0;
  decltype(surface_key(geometry::SurfaceOptions())) surface;
  std::map<std::int64_t, int> bubble_depth;
  SurfaceKind kind = SurfaceKind::bubble;
  std::vector<Kept> steps;
  std::vector<std::size_t> one_array;
  tbb::enumerable_thread_specific<Scratch> scratch;

  // The range of step `bubbles`' surfaces (built as FrameBuilder::build builds them).
  ValueRange sample_step(const flow::RecordedStep& bubbles, const geometry::SurfaceOptions& so) {
    for (Scratch& s : scratch) s.seen = ValueRange();
    tbb::parallel_for(std::size_t(0), bubbles.size(), [&](std::size_t b) {
      Scratch& s = scratch.local();
      const std::vector<Vec3>* positions = &s.surface.positions;
      geometry::SplineBubble spline;
      if (kind == SurfaceKind::spline) {
        spline = geometry::spline_bubble(bubbles[b].cell, so.depth + 1);
        positions = &spline.positions;
      } else {
        geometry::SurfaceOptions own = so;
        const auto d = bubble_depth.find(bubbles[b].id);
        if (d != bubble_depth.end()) own.depth = d->second;
        flow::bubble_surface(bubbles[b].cell, own, s.work, s.surface);
      }
      this->arrays->sample(one_array, positions->data(), positions->size(), s.values);
      for (const double v : s.values[0]) s.seen.see(v);
    });
    ValueRange r;
    for (const Scratch& s : scratch) r.add(s.seen);
    return r;
  }
};

ArrayRanges::ArrayRanges() : impl_(std::make_unique<Impl>()) {}
ArrayRanges::~ArrayRanges() = default;

ValueRange ArrayRanges::run_range(const flow::Recording& recording,
                                  const std::shared_ptr<const flow::PointArrays>& arrays,
                                  std::size_t array, const geometry::SurfaceOptions& surface,
                                  const FrameOptions& options, int known,
                                  const ValueRange& known_range) {
  Impl& m = *impl_;
  if (m.arrays != arrays || m.array != array || m.surface != surface_key(surface) ||
      m.bubble_depth != options.bubble_depth || m.kind != options.surface_kind) {
    m.arrays = arrays;
    m.array = array;
    m.surface = surface_key(surface);
    m.bubble_depth = options.bubble_depth;
    m.kind = options.surface_kind;
    m.steps.clear();
  }
  m.one_array.assign(1, array);
  geometry::SurfaceOptions so = surface;
  so.observer = nullptr;
  m.steps.resize(static_cast<std::size_t>(recording.size()));
  ValueRange all;
  for (int k = 0; k < recording.size(); ++k) {
    const flow::RecordedStep bubbles = recording.step(k);
    Impl::Kept& kept = m.steps[static_cast<std::size_t>(k)];
    const std::uint64_t fp = step_fingerprint(bubbles);
    if (!kept.valid || kept.fingerprint != fp) {
      kept.range = k == known ? known_range : m.sample_step(bubbles, so);
      kept.fingerprint = fp;
      kept.valid = true;
    }
    all.add(kept.range);
  }
  return all;
}

}  // namespace bubbles::viewer
