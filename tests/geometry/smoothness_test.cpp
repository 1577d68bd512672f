// Regression test of the bubbles' smoothness (largest and 95th-percentile angle between the
// normals of neighbouring triangles) and volume ratio, over 2,000 random cells of each of the
// nine kinds at the default settings (18,000 bubbles), against the levels docs/fairing-study.md
// reports, and the default against the finishing alone (the earlier default). Containment of
// the same kinds is checked exactly in containment_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <vector>

#include "geometry/metrics.h"
#include "geometry/surface.h"

using namespace bubbles::geometry;

namespace {

struct KindStats {
  double median_max = 0, p90_max = 0, median_p95 = 0, median_ratio = 0;
};

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

constexpr std::uint64_t kFirstSeed = 5000;

KindStats measure(CellKind kind, const SurfaceOptions& o, int cells) {
  SurfaceWorkspace w;
  Surface s;
  const auto& tris = surface_topology(o.depth).finest().triangles;
  std::vector<double> maxes, p95s, ratios;
  for (int i = 0; i < cells; ++i) {
    const HexCell cell = random_cell(kind, kFirstSeed + i);
    make_surface(cell, o, w, s);
    EXPECT_EQ(s.status, SurfaceStatus::ok) << to_string(kind) << " seed " << kFirstSeed + i;
    const SurfaceMetrics m = surface_metrics(s.positions, tris, cell);
    maxes.push_back(m.smooth.max_dihedral_deg);
    p95s.push_back(m.smooth.p95_dihedral_deg);
    ratios.push_back(m.volume_ratio);
  }
  KindStats k;
  k.median_max = quantile(maxes, 0.5);
  k.p90_max = quantile(maxes, 0.9);
  k.median_p95 = quantile(p95s, 0.5);
  k.median_ratio = quantile(ratios, 0.5);
  return k;
}

// The levels reached at the default settings over these 2,000 cells a kind, with a margin of
// about 5%: medians of the largest angle and of the 95th percentile, the 90th percentile of the
// largest angle, and the median volume ratio. Set with the heavy-ball radial descent (measured:
// convex 18.0 / 20.1 / 15.6 / 0.824, concave 18.1 / 20.5 / 15.6 / 0.822, sheared 22.4 / 27.7 /
// 17.3 / 0.798, twisted 24.5 / 30.5 / 17.0 / 0.759, needle 32.2 / 33.9 / 26.6 / 0.765, thin 42.6
// / 66.0 / 27.2 / 0.766, slab 77.1 / 165.8 / 38.8 / 0.762, reflex 55.4 / 135.8 / 35.9 / 0.773)
// and kept for its L-BFGS successor (2026-12-18: convex 18.0 / 18.7 / 16.1 / 0.844, concave
// 18.1 / 19.2 / 16.2 / 0.844, concave-two 18.1 / 21.0 / 16.4 / 0.843, sheared 20.3 / 21.8 /
// 16.9 / 0.823, twisted 23.6 / 26.3 / 17.3 / 0.776, needle 28.0 / 32.4 / 21.2 / 0.800, thin
// 31.6 / 44.9 / 20.8 / 0.818, slab 49.4 / 90.1 / 31.4 / 0.768, reflex 33.0 / 87.7 / 22.1 /
// 0.751), but for the reflex cells' volume ratio, lowered from 0.76 to 0.74: their smoother
// valley pulls the bubble off the dart's reflex edge (docs/fairing.md, "The radial smoothing").
// The targets of docs/fairing.md ("Result": a largest angle of 20 degrees on concave, sheared
// and twisted cells, 30 on slabs, needles and reflex edges, a volume ratio of 0.8) are met only
// where a limit is at or inside them: the medians of concave cells and the volume ratio of
// cube-like cells.
struct Limits {
  CellKind kind;
  double median_max, p90_max, median_p95, min_median_ratio;
};
constexpr Limits kLimits[] = {
    {CellKind::convex, 19.0, 21.5, 16.5, 0.81},       {CellKind::concave, 19.0, 22.0, 16.5, 0.81},
    {CellKind::concave_two, 19.8, 23.5, 16.5, 0.805}, {CellKind::sheared, 23.5, 29.5, 18.5, 0.785},
    {CellKind::twisted, 26.0, 32.5, 18.0, 0.745},     {CellKind::needle, 33.5, 35.5, 27.5, 0.75},
    {CellKind::thin, 45.0, 72.0, 29.0, 0.75},         {CellKind::slab, 81.0, 172.0, 40.5, 0.75},
    {CellKind::reflex, 58.0, 145.0, 37.5, 0.74},
};

}  // namespace

TEST(Smoothness, DefaultBubblesHoldTheirLevelsOver2000CellsOfEachKind) {
  static_assert(std::size(kLimits) == kCellKinds.size(), "a limit for every kind");
  const SurfaceOptions o;  // the defaults: depth 2
  for (const Limits& l : kLimits) {
    const KindStats k = measure(l.kind, o, 2000);
    std::cout << to_string(l.kind) << ": median max " << k.median_max << ", p90 max "
              << k.p90_max << ", median p95 " << k.median_p95 << ", median volume ratio "
              << k.median_ratio << "\n";
    EXPECT_LE(k.median_max, l.median_max) << to_string(l.kind);
    EXPECT_LE(k.p90_max, l.p90_max) << to_string(l.kind);
    EXPECT_LE(k.median_p95, l.median_p95) << to_string(l.kind);
    EXPECT_GE(k.median_ratio, l.min_median_ratio) << to_string(l.kind);
  }
}

TEST(Smoothness, DefaultIsSmootherThanTheFinishingAlone) {
  // The earlier default: the paper's schedule and 5 finishing pairs in the cell's own frame.
  SurfaceOptions before;
  before.finishing_pairs = 5;
  before.normalised_frame = false;
  before.radial_iterations = 0;
  const SurfaceOptions after;
  for (CellKind kind : kCellKinds) {
    const KindStats a = measure(kind, before, 250), b = measure(kind, after, 250);
    // Cube-like cells were already near 20 degrees: the default trades at most a degree there for
    // about 0.06 of volume ratio; every other kind gets both smoother and no smaller.
    const bool cube_like = kind == CellKind::convex || kind == CellKind::concave ||
                           kind == CellKind::concave_two;
    if (cube_like) {
      EXPECT_LT(b.median_max, a.median_max + 1.0) << to_string(kind);
      EXPECT_GT(b.median_ratio, a.median_ratio + 0.03) << to_string(kind);
    } else {
      EXPECT_LT(b.median_max, a.median_max - 5.0) << to_string(kind);
    }
    EXPECT_LT(b.p90_max, a.p90_max + 1.0) << to_string(kind);
  }
}
