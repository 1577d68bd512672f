// CGAL-verified containment and non-self-intersection of faired bubbles over many cells: the
// guarantee of docs/fairing.md, checked by the exact verifier, on the default bubbles (adaptive
// where they refine, each verified with its own triangles).
#include <gtest/gtest.h>

#include <iostream>

#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"

using namespace bubbles::geometry;

namespace {

struct Tally {
  int cells = 0, ok = 0, must_break = 0, invalid = 0, adaptive = 0;
};

Tally verify_many(CellKind kind, int n, std::uint64_t first_seed, const SurfaceOptions& o) {
  Tally t;
  SurfaceWorkspace w;
  Surface s;
  for (int i = 0; i < n; ++i) {
    const HexCell cell = random_cell(kind, first_seed + i);
    make_surface(cell, o, w, s);
    ++t.cells;
    if (s.status != SurfaceStatus::ok) {
      ++t.must_break;
      continue;
    }
    // Its own triangles for an adaptive surface (the default where it refines).
    const VerifyReport r = verify_surface(s.positions, surface_triangles(s), cell);
    t.adaptive += is_adaptive(s);
    if (r.valid()) {
      ++t.ok;
    } else {
      ++t.invalid;
      ADD_FAILURE() << to_string(kind) << " seed " << first_seed + i << ": " << r.verdict();
    }
  }
  return t;
}

}  // namespace

class Containment : public ::testing::TestWithParam<std::tuple<CellKind, FairingOperator>> {};

TEST_P(Containment, Depth2Over2500CellsOfEachKind) {
  // 4 kinds x 2500 = 10,000 cells for the paper's operator (and again for the umbrella).
  SurfaceOptions o;
  o.depth = 2;
  o.fairing = std::get<1>(GetParam());
  const Tally t = verify_many(std::get<0>(GetParam()), 2500, 1000, o);
  EXPECT_EQ(t.invalid, 0);
  // Every random cell of these kinds is star-shaped, so none may fall back.
  EXPECT_EQ(t.must_break, 0);
  EXPECT_EQ(t.ok, 2500);
}

INSTANTIATE_TEST_SUITE_P(KindsAndOperators, Containment,
                         ::testing::Combine(::testing::Values(CellKind::convex, CellKind::concave,
                                                              CellKind::thin, CellKind::twisted),
                                            ::testing::Values(FairingOperator::curvature_weighted,
                                                              FairingOperator::umbrella)));

TEST(Containment, Depth2NewKindsAndThePapersSchedule) {
  // The kinds added for the smoothness work (needles, sheared, reflex edges, 1% slabs, two
  // pushed corners), at the defaults and without the finishing: 4,000 bubbles.
  for (CellKind k : {CellKind::needle, CellKind::sheared, CellKind::reflex, CellKind::slab,
                     CellKind::concave_two}) {
    SurfaceOptions o;
    const Tally t = verify_many(k, 500, 300, o);
    EXPECT_EQ(t.ok, 500) << to_string(k);
    std::cout << to_string(k) << ": " << t.adaptive << " of 500 refined\n";
    // The refined surfaces are among those verified: these kinds bend above the threshold.
    if (k != CellKind::concave_two) {
      EXPECT_GT(t.adaptive, 50) << to_string(k);
    }
    o.finishing_pairs = 0;
    const Tally u = verify_many(k, 300, 300, o);
    EXPECT_EQ(u.ok, 300) << to_string(k) << " without finishing";
  }
}

TEST(Containment, LongFinishingStillContained) {
  // Many inflating lambda|mu pairs press the bubble against the bounding volume.
  SurfaceOptions o;
  o.finishing_pairs = 60;
  o.finishing_mu = -0.9;
  for (CellKind k : {CellKind::concave, CellKind::slab, CellKind::reflex}) {
    const Tally t = verify_many(k, 100, 11, o);
    EXPECT_EQ(t.ok, 100) << to_string(k);
  }
}

TEST(Containment, Depth3Sample) {
  SurfaceOptions o;
  o.depth = 3;
  for (CellKind k : {CellKind::convex, CellKind::concave, CellKind::thin, CellKind::twisted}) {
    const Tally t = verify_many(k, 50, 77, o);
    EXPECT_EQ(t.ok, 50) << to_string(k);
  }
}

TEST(Containment, ManyFinalPassesStillContained) {
  // A long fairing at the finest level pushes hard against the folds of concave cells.
  SurfaceOptions o;
  o.final_iterations = 30;
  const Tally t = verify_many(CellKind::concave, 200, 5, o);
  EXPECT_EQ(t.ok, 200);
  o.fairing = FairingOperator::umbrella;
  o.lambda = 0.9;
  const Tally u = verify_many(CellKind::thin, 200, 5, o);
  EXPECT_EQ(u.ok, 200);
}

TEST(Containment, UnfairedSplitSurfaceLiesOnTheBoundaryAndTheMarginPutsItInside) {
  // Without a margin the split-only surface is the boundary itself: the verifier reports it as
  // touching; with the default margin it is strictly inside.
  const HexCell cell = random_cell(CellKind::concave, 3);
  const auto& tris = surface_topology(2).finest().triangles;
  const VerifyReport on = verify_surface(refined_control_positions(cell, 2), tris, cell);
  EXPECT_FALSE(on.contained());
  EXPECT_GT(on.vertices_on_boundary + on.vertices_outside, 0);
  SurfaceOptions o;
  o.fairing = FairingOperator::none;
  const Surface s = make_surface(cell, o);
  EXPECT_TRUE(verify_surface(s.positions, tris, cell).valid());
}
