// Cells with a nearly collapsed hex edge (docs/fairing.md, "Collapsed hex edges"): the bubble of
// the Fig. 12 scene's worst cell and random cells whose edge is shrunk to 1e-6..1e-2 of its
// length, at the default settings: the largest neighbour angle stays bounded and the surface is
// exactly contained and free of self-intersection (geometry::verify_surface). Without the
// treatment (sliver_edge_ratio = 0) the same cells fold by 150-180 degrees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"
#include "tests/support/uniform_options.h"

using namespace bubbles::geometry;
using bubbles::testing::uniform_options;

namespace {

double largest_angle(const Surface& s) {
  return smoothness(s.positions, surface_triangles(s)).max_dihedral_deg;
}

void expect_exact(const Surface& s, const HexCell& cell, const std::string& what) {
  ASSERT_EQ(s.status, SurfaceStatus::ok) << what;
  const VerifyReport r = verify_surface(s.positions, surface_triangles(s), cell);
  EXPECT_TRUE(r.valid()) << what << ": " << r.verdict();
}

// Bubble 14 of data/scenes/fig12-wing.json at step 44 (the corners of the Python binding's
// Simulation.corners, the same flow library as `bubbles run`): a prism 0.0076 x 0.022 x 0.040
// whose corners 2 and 3, and 6 and 7, are 1.5e-5 apart, so face 3 is a strip 1.5e-5 wide along
// an 18-degree knife edge.
HexCell fig12_bubble14_step44() {
  HexCell c;
  c.corners = {{
      {-0.002396407111477569, -0.019155087667834046, -0.02055906100848066},
      {0.004825583814517992, -0.02128974947039305, -0.020607960431475725},
      {-0.002638094112549042, 0.0010094000821655822, -0.020522679597772913},
      {-0.0026484558400351717, 0.0010206425313799051, -0.020522597189727893},
      {-0.0025852559012843864, -0.019088376089213304, 0.019707177574505904},
      {0.004650526434265462, -0.021244181996056738, 0.019655535477623602},
      {-0.0027150511530889005, 0.0010699902450417873, 0.019709194551759353},
      {-0.002725461349316012, 0.0010812978600896151, 0.019709284180294835},
  }};
  return c;
}

// Shrinks hex edge `e` of `c` about its midpoint to `ratio` of its length.
void collapse(HexCell& c, int e, double ratio) {
  Vec3& a = c.corners[kHexEdges[e][0]];
  Vec3& b = c.corners[kHexEdges[e][1]];
  const Vec3 mid = 0.5 * (a + b), half = 0.5 * ratio * (b - a);
  a = mid - half;
  b = mid + half;
}

// The hex edge opposite `e` on one of its faces: collapsing both makes that face a segment.
int opposite_on_a_face(int e) {
  for (const auto& f : kHexFaces) {
    for (int k = 0; k < 4; ++k) {
      const int u = f[k], v = f[(k + 1) % 4];
      const auto& he = kHexEdges[e];
      if (!((u == he[0] && v == he[1]) || (u == he[1] && v == he[0]))) continue;
      const int p = f[(k + 2) % 4], q = f[(k + 3) % 4];
      for (int o = 0; o < 12; ++o) {
        const auto& h = kHexEdges[o];
        if ((h[0] == p && h[1] == q) || (h[0] == q && h[1] == p)) return o;
      }
    }
  }
  return -1;
}

}  // namespace

TEST(CollapsedEdge, Fig12Bubble14IsContainedAndNoLongerFolds) {
  const HexCell cell = fig12_bubble14_step44();
  ASSERT_EQ(check_cell(cell).defect, CellDefect::none);
  // At uniform depth, where the treatment acts (adaptive surfaces: the test further down).
  SurfaceOptions off = uniform_options();
  off.sliver_edge_ratio = 0;
  const Surface before = make_surface(cell, off);
  const Surface after = make_surface(cell, uniform_options());
  expect_exact(before, cell, "without the treatment");
  expect_exact(after, cell, "default");
  // Measured: 179.9 degrees without (36 edges above 60), 90.5 with (13 edges above 60, all at
  // the 18-degree knife edge along the collapsed face and beside the strips; docs/fairing.md).
  std::cout << "bubble 14: largest angle " << largest_angle(before) << " without, "
            << largest_angle(after) << " with\n";
  EXPECT_GT(largest_angle(before), 170);
  EXPECT_LT(largest_angle(after), 100);
}

struct NamedCell {
  HexCell cell;
  std::string what;
};

// Cells of the cube-like kinds with one hex edge (or, one cell in three, two opposite edges of a
// face: a prism like Fig. 12's) shrunk to 10^U(-6, -2) of its length, 50 of each kind.
std::vector<NamedCell> collapsed_cells() {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> exponent(-6, -2);
  const CellKind kinds[] = {CellKind::convex, CellKind::concave, CellKind::sheared,
                            CellKind::twisted};
  std::vector<NamedCell> cells;
  for (CellKind kind : kinds) {
    for (int i = 0; i < 50; ++i) {
      HexCell cell = random_cell(kind, 7000 + i);
      const int e = static_cast<int>(rng() % 12);
      const double ratio = std::pow(10.0, exponent(rng));
      collapse(cell, e, ratio);
      if (i % 3 == 2) collapse(cell, opposite_on_a_face(e), ratio);
      cells.push_back({cell, std::string(to_string(kind)) + " seed " + std::to_string(7000 + i) +
                                 " edge " + std::to_string(e) + " ratio " + std::to_string(ratio)});
    }
  }
  return cells;
}

// The 200 cells of collapsed_cells(). Measured over them: largest angle median 27.4, max 73.1 (one
// cell above 60: sheared seed 7014); 199 of them fold by more than 90 degrees without the
// treatment.
TEST(CollapsedEdge, RandomCellsWithACollapsedEdgeStayBelowTheCap) {
  SurfaceWorkspace w;
  Surface s;
  std::vector<double> angles;
  int n = 0, folded_without = 0, above_cap = 0;
  SurfaceOptions off = uniform_options();
  off.sliver_edge_ratio = 0;
  for (const auto& [cell, what] : collapsed_cells()) {
    ++n;
    make_surface(cell, uniform_options(), w, s);
    expect_exact(s, cell, what);
    const double a = largest_angle(s);
    EXPECT_LT(a, 80) << what;
    above_cap += a > 60;
    angles.push_back(a);
    make_surface(cell, off, w, s);
    folded_without += largest_angle(s) > 90;
  }
  std::sort(angles.begin(), angles.end());
  std::cout << "collapsed-edge cells: " << n << ", largest angle median " << angles[n / 2]
            << ", max " << angles.back()
            << "; above 90 degrees without the treatment: " << folded_without << "\n";
  EXPECT_LT(angles[n / 2], 32);
  EXPECT_LE(above_cap, n / 100);
  // The cause is real: without the treatment nearly all of them fold.
  EXPECT_GT(folded_without, 0.9 * n);
}

// Adaptive subdivision on the same cells keeps a refined surface only when its largest angle is
// not above the uniform one's (docs/adaptive-subdivision.md, "Kept only when smoother"): refined,
// the sliver strips' radii fold on about one cell in eight (26 of these 200 above 60 degrees,
// up to 180, measured before the rule), where the uniform surface does not.
TEST(CollapsedEdge, AdaptiveSurfacesAreNeverRougherThanUniformOnes) {
  SurfaceOptions adaptive;
  adaptive.adaptive.enabled = true;
  SurfaceWorkspace w;
  Surface uniform, s;
  int kept = 0, n = 0, above_cap = 0;
  double worst = 0;
  for (const auto& [cell, what] : collapsed_cells()) {
    ++n;
    make_surface(cell, uniform_options(), w, uniform);
    make_surface(cell, adaptive, w, s);
    expect_exact(s, cell, what);
    const double a = largest_angle(s);
    EXPECT_LE(a, largest_angle(uniform) + 1e-6) << what;
    if (is_adaptive(s)) {
      ++kept;
    } else {
      EXPECT_EQ(s.positions, uniform.positions) << what;
    }
    worst = std::max(worst, a);
    above_cap += a > 60;
  }
  std::cout << "collapsed-edge cells, adaptive: " << kept << " of " << n
            << " kept refined, largest angle " << worst << ", above 60: " << above_cap << "\n";
  EXPECT_LE(above_cap, n / 100);
  // Most of them are refined and kept: the rule is not a way of turning adaptivity off.
  EXPECT_GT(kept, n / 2);
}

// Refinishing (SurfaceOptions::refinish_rounds) runs the finishing again in the cell's frame,
// with the sliver vertices held to the cell frame's own rays: the same 200 cells, every one
// refinished (threshold 0), stay exact and below the 80-degree bound of the uniform test above.
TEST(CollapsedEdge, RefinishedBubblesStayExactAndBelowTheBound) {
  SurfaceOptions o;
  o.refinish_rounds = 1;
  o.refinish_threshold_deg = 0;
  SurfaceWorkspace w;
  Surface s;
  for (const auto& [cell, what] : collapsed_cells()) {
    make_surface(cell, o, w, s);
    expect_exact(s, cell, what);
    EXPECT_LT(largest_angle(s), 80) << what;
  }
}

TEST(CollapsedEdge, CellsWithoutSliversGiveTheSameBubbles) {
  // The treatment only touches cells with a control triangle whose shortest side is below 5% of
  // its longest: every bubble of the study's kinds here is bit for bit the one without it.
  SurfaceOptions off;
  off.sliver_edge_ratio = 0;
  SurfaceWorkspace w;
  Surface a, b;
  for (CellKind kind : kCellKinds) {
    for (int i = 0; i < 25; ++i) {
      const HexCell cell = random_cell(kind, 9100 + i);
      make_surface(cell, SurfaceOptions{}, w, a);
      make_surface(cell, off, w, b);
      ASSERT_EQ(a.positions, b.positions) << to_string(kind) << " seed " << 9100 + i;
    }
  }
}
