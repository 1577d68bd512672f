// Regression test of the bubbles' smoothness (largest and 95th-percentile angle between the
// normals of neighbouring triangles) and volume ratio, over 2,250 random cells of the nine kinds
// at the default settings, against the levels docs/fairing-study.md reports. Containment of the
// same kinds is checked exactly in containment_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "geometry/metrics.h"
#include "geometry/surface.h"

using namespace bubbles::geometry;

namespace {

struct KindStats {
  double median_max = 0, worst_max = 0, median_p95 = 0, median_ratio = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

constexpr int kCellsPerKind = 250;
constexpr std::uint64_t kFirstSeed = 5000;

KindStats measure(CellKind kind, const SurfaceOptions& o) {
  SurfaceWorkspace w;
  Surface s;
  const auto& tris = surface_topology(o.depth).finest().triangles;
  std::vector<double> maxes, p95s, ratios;
  for (int i = 0; i < kCellsPerKind; ++i) {
    const HexCell cell = random_cell(kind, kFirstSeed + i);
    make_surface(cell, o, w, s);
    EXPECT_EQ(s.status, SurfaceStatus::ok) << to_string(kind) << " seed " << kFirstSeed + i;
    const SurfaceMetrics m = surface_metrics(s.positions, tris, cell);
    maxes.push_back(m.smooth.max_dihedral_deg);
    p95s.push_back(m.smooth.p95_dihedral_deg);
    ratios.push_back(m.volume_ratio);
  }
  KindStats k;
  k.median_max = median(maxes);
  k.worst_max = *std::max_element(maxes.begin(), maxes.end());
  k.median_p95 = median(p95s);
  k.median_ratio = median(ratios);
  return k;
}

// The levels reached at the default settings (docs/fairing-study.md, "after"), rounded up by a
// few percent. The targets of docs/fairing.md (20 degrees on cube-like cells, 30 on slabs, needles
// and reflex edges, volume ratio 0.8) are met only where a limit below says so; see docs/fairing.md
// for what is missing.
struct Limits {
  CellKind kind;
  double median_max, median_p95, min_median_ratio;
};
constexpr Limits kLimits[] = {
    {CellKind::convex, 20.0, 16.0, 0.755},      {CellKind::concave, 20.0, 16.5, 0.755},
    {CellKind::concave_two, 23.0, 17.0, 0.755}, {CellKind::sheared, 38.0, 23.0, 0.78},
    {CellKind::twisted, 50.0, 20.5, 0.74},      {CellKind::needle, 57.0, 51.0, 0.95},
    {CellKind::thin, 115.0, 62.0, 0.93},        {CellKind::slab, 150.0, 78.0, 0.95},
    {CellKind::reflex, 130.0, 45.0, 0.77},
};

}  // namespace

TEST(Smoothness, DefaultBubblesHoldTheirLevelsOver2250Cells) {
  static_assert(std::size(kLimits) == kCellKinds.size(), "a limit for every kind");
  const SurfaceOptions o;  // the defaults: depth 2, the paper's schedule and the finishing
  for (const Limits& l : kLimits) {
    const KindStats k = measure(l.kind, o);
    EXPECT_LE(k.median_max, l.median_max) << to_string(l.kind);
    EXPECT_LE(k.median_p95, l.median_p95) << to_string(l.kind);
    EXPECT_GE(k.median_ratio, l.min_median_ratio) << to_string(l.kind);
    // No triangle turns over: a fold of 180 degrees would be a flipped triangle.
    EXPECT_LT(k.worst_max, 179.0) << to_string(l.kind);
  }
}

TEST(Smoothness, FinishingIsSmootherThanThePapersScheduleWithoutShrinking) {
  SurfaceOptions paper;
  paper.finishing_pairs = 0;
  const SurfaceOptions finished;
  for (CellKind kind : kCellKinds) {
    const KindStats a = measure(kind, paper), b = measure(kind, finished);
    // The 95th percentile drops on every kind, the largest angle on every kind but the twisted
    // one, whose face-centre saddles the finishing sharpens (docs/fairing.md).
    EXPECT_LT(b.median_p95, a.median_p95 - 1.0) << to_string(kind);
    if (kind != CellKind::twisted) EXPECT_LT(b.median_max, a.median_max) << to_string(kind);
    // Taubin's lambda|mu pairs do not shrink the bubble more than rounding noise.
    EXPECT_GT(b.median_ratio, a.median_ratio - 0.015) << to_string(kind);
  }
}
