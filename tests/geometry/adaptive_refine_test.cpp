// Adaptive subdivision (SurfaceOptions::adaptive, geometry/adaptive_refine.cpp): conforming
// refinement within the budget, the uniform vertices kept at their indices, texture coordinates
// continuous inside every control triangle's chart, exact containment and no self-intersection
// over random cells of every kind, and smoother bubbles than the uniform ones where they bend.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"
#include "tests/support/uniform_options.h"

using namespace bubbles::geometry;
using bubbles::testing::uniform_options;

namespace {

SurfaceOptions adaptive_options() {
  SurfaceOptions o;
  o.adaptive.enabled = true;
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Every directed edge appears once and its reverse once: a closed, consistently oriented
// two-manifold, which a T-junction (a vertex inside a neighbour's side) would break.
void expect_closed_manifold(const Surface& s, const std::string& what) {
  std::map<std::pair<int, int>, int> directed;
  for (const Tri& t : surface_triangles(s)) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [e, n] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0) << what;
  // Euler characteristic of a sphere.
  const long v = static_cast<long>(s.positions.size());
  const long f = static_cast<long>(surface_triangles(s).size());
  EXPECT_EQ(v - static_cast<long>(directed.size()) / 2 + f, 2) << what;
}

}  // namespace

TEST(AdaptiveRefine, RandomCellsOfEveryKindAreContainedConformingAndWithinTheBudget) {
  const SurfaceOptions o = adaptive_options();
  const int uniform_vertices = vertex_count(o.depth);
  int refined = 0, cells = 0;
  for (CellKind kind : kCellKinds) {
    SurfaceWorkspace w;
    Surface s;
    for (int i = 0; i < 40; ++i) {
      const HexCell cell = random_cell(kind, 77000 + i);
      make_surface(cell, o, w, s);
      const std::string what = std::string(to_string(kind)) + " seed " + std::to_string(77000 + i);
      ASSERT_EQ(s.status, SurfaceStatus::ok) << what;
      ++cells;
      if (!is_adaptive(s)) {
        EXPECT_EQ(static_cast<int>(s.positions.size()), uniform_vertices) << what;
        continue;
      }
      ++refined;
      EXPECT_LE(static_cast<int>(s.triangles.size()), 2 * triangle_count(o.depth)) << what;
      EXPECT_GT(s.triangles.size(), static_cast<std::size_t>(triangle_count(o.depth))) << what;
      EXPECT_EQ(s.tex_coords.size(), s.triangles.size()) << what;
      expect_closed_manifold(s, what);
      const VerifyReport r = verify_surface(s.positions, s.triangles, cell);
      EXPECT_TRUE(r.valid()) << what << ": " << r.verdict();
    }
  }
  // The kinds that bend above the threshold get refined: most cells, not a few.
  EXPECT_GT(refined, cells / 2) << refined << " of " << cells;
}

TEST(AdaptiveRefine, KeepsTheUniformVerticesAtTheirIndicesAndEveryVertexInItsCone) {
  // With no smoothing after the split, the uniform vertices are exactly the uniform bubble's and
  // every added vertex is the midpoint of an edge between two earlier ones.
  SurfaceOptions o = adaptive_options();
  o.adaptive.radial_iterations = 0;
  SurfaceOptions uniform = o;
  uniform.adaptive.enabled = false;
  const HexCell cell = random_cell(CellKind::thin, 4242);
  const Surface a = make_surface(cell, o);
  const Surface u = make_surface(cell, uniform);
  ASSERT_TRUE(is_adaptive(a));
  for (std::size_t v = 0; v < u.positions.size(); ++v) {
    ASSERT_EQ(a.positions[v], u.positions[v]) << v;
  }
  std::vector<std::vector<int>> earlier(a.positions.size());
  for (const Tri& t : a.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int x = t[k], y = t[(k + 1) % 3];
      earlier[std::max(x, y)].push_back(std::min(x, y));
    }
  }
  for (std::size_t v = u.positions.size(); v < a.positions.size(); ++v) {
    bool midpoint = false;
    for (int p : earlier[v]) {
      for (int q : earlier[v]) {
        if (p < q && (0.5 * (a.positions[p] + a.positions[q]) - a.positions[v]).norm() == 0) {
          midpoint = true;
        }
      }
    }
    EXPECT_TRUE(midpoint) << "vertex " << v;
  }
  EXPECT_TRUE(verify_surface(a.positions, a.triangles, cell).valid());
}

TEST(AdaptiveRefine, TextureCoordinatesAreContinuousInsideEveryChart) {
  // Two triangles sharing an edge inside one control triangle's patch give its ends the same
  // texture coordinates: each patch is one affine piece of the atlas.
  const SurfaceOptions o = adaptive_options();
  for (CellKind kind : {CellKind::thin, CellKind::twisted, CellKind::slab}) {
    const HexCell cell = random_cell(kind, 99);
    const Surface s = make_surface(cell, o);
    ASSERT_TRUE(is_adaptive(s)) << to_string(kind);
    // The patch of each triangle is not exposed; a corner's uv is compared with every other
    // corner of the same vertex whose triangle shares an edge with it.
    std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> sides;  // edge -> (tri, side)
    const auto& tris = s.triangles;
    for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t][k], b = tris[t][(k + 1) % 3];
        sides[{std::min(a, b), std::max(a, b)}].push_back({t, k});
      }
    }
    int agreeing = 0, disagreeing = 0;
    for (const auto& [e, two] : sides) {
      ASSERT_EQ(two.size(), 2u);
      const auto uv_at = [&](int t, int v) {
        for (int k = 0; k < 3; ++k)
          if (tris[t][k] == v) return s.tex_coords[t][k];
        return Vec2(-1, -1);
      };
      const bool same =
          (uv_at(two[0].first, e.first) - uv_at(two[1].first, e.first)).norm() < 1e-12 &&
          (uv_at(two[0].first, e.second) - uv_at(two[1].first, e.second)).norm() < 1e-12;
      (same ? agreeing : disagreeing) += 1;
    }
    // Seams run only along hex edges and chart borders: far fewer edges than the rest.
    EXPECT_GT(agreeing, 8 * disagreeing) << to_string(kind);
    // And the uniform surface has the same seams, split: its share of seam edges is not smaller.
    const auto& ut = surface_topology(o.depth).finest();
    int useam = 0;
    std::map<std::pair<int, int>, std::vector<int>> usides;
    for (int t = 0; t < static_cast<int>(ut.triangles.size()); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int a = ut.triangles[t][k], b = ut.triangles[t][(k + 1) % 3];
        usides[{std::min(a, b), std::max(a, b)}].push_back(t);
      }
    }
    for (const auto& [e, two] : usides) {
      const auto uv_at = [&](int t, int v) {
        for (int k = 0; k < 3; ++k)
          if (ut.triangles[t][k] == v) return ut.tex_coords[t][k];
        return Vec2(-1, -1);
      };
      if ((uv_at(two[0], e.first) - uv_at(two[1], e.first)).norm() > 1e-12 ||
          (uv_at(two[0], e.second) - uv_at(two[1], e.second)).norm() > 1e-12)
        ++useam;
    }
    EXPECT_LE(disagreeing, 8 * useam) << to_string(kind);
    EXPECT_GE(disagreeing, useam) << to_string(kind);
  }
}

TEST(AdaptiveRefine, RespectsASmallBudgetAndLeavesSmoothBubblesUniform) {
  SurfaceOptions o = adaptive_options();
  o.adaptive.max_triangles = 900;
  const HexCell thin = random_cell(CellKind::thin, 7);
  const Surface s = make_surface(thin, o);
  ASSERT_TRUE(is_adaptive(s));
  EXPECT_LE(s.triangles.size(), 900u);
  // The unit cube's uniform bubble bends by 18.4 degrees at most, below the threshold of 20.
  const Surface cube = make_surface(unit_cube(), adaptive_options());
  EXPECT_FALSE(is_adaptive(cube));
  EXPECT_EQ(cube.positions.size(), static_cast<std::size_t>(vertex_count(2)));
  EXPECT_EQ(&surface_triangles(cube), &surface_topology(2).finest().triangles);
}

// Adaptive subdivision is the default; at depth 0 the surface is the control mesh, which it does
// not refine, so the default depth-0 bubble is the uniform one, vertex for vertex.
TEST(AdaptiveRefine, IsTheDefaultAndLeavesDepthZeroUniform) {
  EXPECT_TRUE(SurfaceOptions{}.adaptive.enabled);
  const HexCell cell = random_cell(CellKind::thin, 3);
  SurfaceOptions o = adaptive_options();
  o.depth = 0;
  const Surface a = make_surface(cell, o);
  o.adaptive.enabled = false;
  const Surface u = make_surface(cell, o);
  EXPECT_FALSE(is_adaptive(a));
  ASSERT_EQ(a.positions.size(), static_cast<std::size_t>(vertex_count(0)));
  for (std::size_t i = 0; i < a.positions.size(); ++i) EXPECT_EQ(a.positions[i], u.positions[i]);
  // The same thin cell at depth 2 does refine by default.
  EXPECT_TRUE(is_adaptive(make_surface(cell, SurfaceOptions{})));
}

TEST(AdaptiveRefine, RejectsOptionsOutsideTheirRanges) {
  const HexCell cell = unit_cube();
  SurfaceOptions o = adaptive_options();
  o.adaptive.max_triangles = triangle_count(2) - 1;
  EXPECT_THROW(make_surface(cell, o), bubbles::InvalidInput);
  o.adaptive.max_triangles = -1;
  EXPECT_THROW(make_surface(cell, o), bubbles::InvalidInput);
  o = adaptive_options();
  o.adaptive.rounds = 0;
  EXPECT_THROW(make_surface(cell, o), bubbles::InvalidInput);
  o = adaptive_options();
  o.adaptive.angle_threshold_deg = 180;
  EXPECT_THROW(make_surface(cell, o), bubbles::InvalidInput);
  o = adaptive_options();
  o.adaptive.radial_iterations = -1;
  EXPECT_THROW(make_surface(cell, o), bubbles::InvalidInput);
}

// The public check is the one make_surface runs: the same values rejected with adaptive on, the
// adaptive values ignored with it off, and the uniform options checked either way.
TEST(AdaptiveRefine, ValidateSurfaceOptionsChecksTheAdaptiveValuesOnlyWhenEnabled) {
  EXPECT_NO_THROW(validate_surface_options(SurfaceOptions{}));
  EXPECT_NO_THROW(validate_surface_options(adaptive_options()));
  SurfaceOptions o = adaptive_options();
  o.adaptive.rounds = 0;
  EXPECT_THROW(validate_surface_options(o), bubbles::InvalidInput);
  o.adaptive.enabled = false;
  EXPECT_NO_THROW(validate_surface_options(o));
  o = adaptive_options();
  o.depth = 0;
  EXPECT_NO_THROW(validate_surface_options(o));  // depth 0 stays uniform (surface.h)
  o.adaptive.max_triangles = triangle_count(0) - 1;
  EXPECT_THROW(validate_surface_options(o), bubbles::InvalidInput);
  o = SurfaceOptions{};
  o.radial_threshold_deg = 90;
  EXPECT_THROW(validate_surface_options(o), bubbles::InvalidInput);
  o.depth = kMaxDepth + 1;
  EXPECT_THROW(validate_surface_options(o), bubbles::InvalidInput);
}

// The smoothness the adaptive surfaces reach, over 250 cells of each kind (2,250 cells, each
// verified exactly), against the levels docs/fairing.md reports, and against the uniform default
// on the same cells.
TEST(AdaptiveRefine, IsSmootherThanUniformAndHoldsTheLevelsOfDocsFairing) {
  struct Level {
    CellKind kind;
    double median_max;  // the target where it is met, docs/fairing.md's level otherwise
  };
  const Level levels[] = {
      {CellKind::convex, 20},  {CellKind::concave, 20}, {CellKind::concave_two, 20},
      {CellKind::sheared, 20}, {CellKind::twisted, 20}, {CellKind::needle, 30},
      {CellKind::thin, 30},    {CellKind::slab, 40},    {CellKind::reflex, 30},
  };
  const SurfaceOptions a = adaptive_options();
  const SurfaceOptions u = uniform_options();
  for (const Level& l : levels) {
    SurfaceWorkspace w;
    Surface s;
    std::vector<double> adaptive_max, uniform_max, adaptive_ratio;
    for (int i = 0; i < 250; ++i) {
      const HexCell cell = random_cell(l.kind, 88000 + i);
      make_surface(cell, a, w, s);
      const SurfaceMetrics m = surface_metrics(s.positions, surface_triangles(s), cell);
      if (!verify_surface(s.positions, surface_triangles(s), cell, {0, true}).valid()) {
        ADD_FAILURE() << to_string(l.kind) << " seed " << 88000 + i << " is not valid";
      }
      adaptive_max.push_back(m.smooth.max_dihedral_deg);
      adaptive_ratio.push_back(m.volume_ratio);
      make_surface(cell, u, w, s);
      uniform_max.push_back(
          surface_metrics(s.positions, surface_triangles(s), cell).smooth.max_dihedral_deg);
    }
    const double ma = median(adaptive_max), mu = median(uniform_max);
    std::cout << to_string(l.kind) << ": median largest angle adaptive " << ma << ", uniform " << mu
              << ", volume ratio " << median(adaptive_ratio) << "\n";
    EXPECT_LE(ma, l.median_max) << to_string(l.kind);
    EXPECT_LE(ma, mu + 1e-9) << to_string(l.kind);
    EXPECT_GE(median(adaptive_ratio), 0.77) << to_string(l.kind);
  }
}
