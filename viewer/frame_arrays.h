#pragma once
// Colouring a frame by a point array of the field's dataset (FrameOptions::colour_array,
// docs/scenes.md colour.array): the array's index, and the run's range of its vertex values kept
// per recorded step, so that a frame does not build and sample every step's surfaces again.
// Used by FrameBuilder (viewer/frame.cpp); no OpenGL.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "viewer/frame.h"

namespace bubbles::viewer {

/// The index of options.colour_array in options.point_arrays. Throws InvalidInput naming the
/// array and the arrays there are, or saying that the field has none (options.point_arrays
/// null: an analytic or panel-flow field). Thread-safe.
std::size_t colour_array_index(const FrameOptions& options);

/// The finite min and max of the values seen (lo = INFINITY, hi = -INFINITY when none was).
struct ValueRange {
  double lo = INFINITY, hi = -INFINITY;
  void see(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void add(const ValueRange& o) { lo = std::min(lo, o.lo), hi = std::max(hi, o.hi); }
};

/// A hash of a recorded step's bubbles (their ids and the bits of their corners): a kept range
/// is reused only for the same bubbles. Thread-safe.
std::uint64_t step_fingerprint(const flow::RecordedStep& step);

/// Per recorded step, the range of one point array at the vertices of the step's surfaces, built
/// as FrameBuilder draws them (`surface`, options.bubble_depth, options.surface_kind). A step's
/// range is kept while its bubbles (step_fingerprint), the arrays, the array and those options
/// stay the same, and built again otherwise. Not thread-safe (one per FrameBuilder); the work
/// for a step runs in parallel over its bubbles, with a result independent of the thread count.
class ArrayRanges {
 public:
  ArrayRanges();
  ~ArrayRanges();
  ArrayRanges(const ArrayRanges&) = delete;
  ArrayRanges& operator=(const ArrayRanges&) = delete;

  /// The range over every recorded step of `recording` of array `array` of `arrays` (not null).
  /// Recorded step `known` (-1: none) has the range `known_range` (the drawn step's, sampled by
  /// the caller from the same surfaces), which is kept for it. Throws what the surface builds
  /// throw (InvalidInput for bad surface options).
  ValueRange run_range(const flow::Recording& recording,
                       const std::shared_ptr<const flow::PointArrays>& arrays, std::size_t array,
                       const geometry::SurfaceOptions& surface, const FrameOptions& options,
                       int known, const ValueRange& known_range);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bubbles::viewer
