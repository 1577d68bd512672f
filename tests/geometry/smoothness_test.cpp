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
  std::vector<double> maxes, p95s, ratios;
  for (int i = 0; i < cells; ++i) {
    const HexCell cell = random_cell(kind, kFirstSeed + i);
    make_surface(cell, o, w, s);
    EXPECT_EQ(s.status, SurfaceStatus::ok) << to_string(kind) << " seed " << kFirstSeed + i;
    const SurfaceMetrics m = surface_metrics(s.positions, surface_triangles(s), cell);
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

// The levels reached at the default settings (adaptive subdivision on) over these 2,000 cells a
// kind, with a margin of about 5%, or the target of docs/fairing.md ("Result": a largest angle
// of 20 degrees on concave, sheared and twisted cells, 30 on thin cells, slabs, needles and
// reflex edges) where that is tighter: medians of the largest angle and of the 95th percentile,
// the 90th percentile of the largest angle, and the median volume ratio (less 0.01-0.015).
// Measured 2026-12-18 with the refinishing round on surfaces bending above 20 degrees and the
// volume floor (largest angle median / p90, p95 median, volume ratio): convex 18.0 / 18.7 / 16.0
// / 0.844, concave 18.1 / 18.9 / 16.2 / 0.844, concave-two 18.1 / 19.5 / 16.3 / 0.843, sheared
// 19.6 / 20.0 / 16.6 / 0.823, twisted 19.5 / 21.3 / 16.0 / 0.803, needle 19.2 / 20.4 / 13.4 /
// 0.833, thin 20.2 / 24.0 / 14.2 / 0.833, slab 27.8 / 56.5 / 17.1 / 0.832, reflex 25.1 / 59.7 /
// 18.1 / 0.865. Without those two stages (the default before): twisted 19.6 / 21.3 / 15.8 /
// 0.797, needle 18.4 / 19.9 / 12.9 / 0.824, thin 20.1 / 27.0 / 14.2 / 0.833, slab 30.1 / 56.0 /
// 18.7 / 0.832, reflex 25.6 / 84.5 / 18.1 / 0.859, the other kinds the same to 0.1. At uniform
// depth (the default until 2026-12) the same cells reached sheared 20.3, twisted 23.6, needle
// 28.0, thin 31.6, slab 49.4 and reflex 33.0, with volume ratios twisted 0.776, slab 0.768 and
// reflex 0.751. So every median meets its target, and so does every median volume ratio; the
// twisted cells' ratio is held at the target itself, 0.8.
struct Limits {
  CellKind kind;
  double median_max, p90_max, median_p95, min_median_ratio;
};
constexpr Limits kLimits[] = {
    {CellKind::convex, 19.0, 19.7, 17.0, 0.83},      {CellKind::concave, 19.0, 19.9, 17.0, 0.83},
    {CellKind::concave_two, 19.0, 20.6, 17.2, 0.83}, {CellKind::sheared, 20.0, 21.0, 17.4, 0.81},
    {CellKind::twisted, 20.0, 22.3, 16.8, 0.80},     {CellKind::needle, 20.2, 21.4, 14.0, 0.82},
    {CellKind::thin, 21.2, 25.2, 15.0, 0.82},        {CellKind::slab, 29.2, 59.3, 18.0, 0.82},
    {CellKind::reflex, 26.3, 62.7, 19.0, 0.85},
};

}  // namespace

TEST(Smoothness, DefaultBubblesHoldTheirLevelsOver2000CellsOfEachKind) {
  static_assert(std::size(kLimits) == kCellKinds.size(), "a limit for every kind");
  const SurfaceOptions o;  // the defaults: depth 2
  for (const Limits& l : kLimits) {
    const KindStats k = measure(l.kind, o, 2000);
    std::cout << to_string(l.kind) << ": median max " << k.median_max << ", p90 max " << k.p90_max
              << ", median p95 " << k.median_p95 << ", median volume ratio " << k.median_ratio
              << "\n";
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
  before.adaptive.enabled = false;
  const SurfaceOptions after;
  for (CellKind kind : kCellKinds) {
    const KindStats a = measure(kind, before, 250), b = measure(kind, after, 250);
    // Cube-like cells were already near 20 degrees: the default trades at most a degree there for
    // about 0.06 of volume ratio; every other kind gets both smoother and no smaller.
    const bool cube_like =
        kind == CellKind::convex || kind == CellKind::concave || kind == CellKind::concave_two;
    if (cube_like) {
      EXPECT_LT(b.median_max, a.median_max + 1.0) << to_string(kind);
      EXPECT_GT(b.median_ratio, a.median_ratio + 0.03) << to_string(kind);
    } else {
      EXPECT_LT(b.median_max, a.median_max - 5.0) << to_string(kind);
    }
    EXPECT_LT(b.p90_max, a.p90_max + 1.0) << to_string(kind);
  }
}
