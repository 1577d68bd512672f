// The normalised frame and the radial smoothing of make_surface (docs/fairing.md): what each
// promises beyond the containment that containment_test.cpp verifies exactly, at uniform depth
// (adaptive subdivision off; its own radial smoothing is in adaptive_refine_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geometry/fairing_pass.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"
#include "tests/support/uniform_options.h"

using namespace bubbles::geometry;
using bubbles::testing::uniform_options;

namespace {

double cell_size(const HexCell& c) {
  Vec3 lo = c.corners[0], hi = c.corners[0];
  for (const Vec3& p : c.corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace

TEST(RadialSmoothing, MovesEveryVertexAlongItsRayFromTheKernelPointOnly) {
  // The refinishing's finishing passes move vertices sideways on purpose: off here.
  SurfaceOptions on = uniform_options();
  on.refinish_rounds = 0;
  SurfaceOptions off = on;
  off.radial_iterations = 0;
  const auto roles_of = [&](const HexCell& cell) { return vertex_roles(cell, on); };
  int moved = 0, hard_seen = 0;
  for (CellKind kind : kCellKinds) {
    for (int i = 0; i < 20; ++i) {
      const HexCell cell = random_cell(kind, 300 + i);
      const Surface a = make_surface(cell, off), b = make_surface(cell, on);
      ASSERT_EQ(a.status, SurfaceStatus::ok);
      ASSERT_EQ(b.status, SurfaceStatus::ok);
      EXPECT_EQ(a.kernel_point, b.kernel_point);
      const auto roles = roles_of(cell);
      for (std::size_t v = 0; v < a.positions.size(); ++v) {
        const Vec3 da = a.positions[v] - a.kernel_point, db = b.positions[v] - b.kernel_point;
        // Same direction to rounding (the sine of the angle between them; the moves themselves
        // are of the order of 1e-2 of the distance).
        EXPECT_LT(da.cross(db).norm(), 1e-9 * da.norm() * db.norm())
            << to_string(kind) << " seed " << 300 + i << " vertex " << v;
        EXPECT_GT(da.dot(db), 0);
        // No closer to the kernel point than a fifth of the way to the cone's outer face.
        EXPECT_GT(db.norm(), 0.19 * da.norm());
        if (roles[v] == 1) {
          // A hard vertex starts on the boundary (at its margin): it can only go inward.
          EXPECT_LE(db.norm(), da.norm() * (1 + 1e-12));
          ++hard_seen;
        }
        moved += (db - da).norm() > 1e-6 * cell_size(cell);
      }
    }
  }
  EXPECT_GT(moved, 10000);
  EXPECT_GT(hard_seen, 100);  // the reflex kind has hard vertices
}

TEST(RadialSmoothing, Avx2AndPortableKernelsGiveTheSameBubbles) {
  // The AVX2 kernels of the energy and its slope do the portable code's operations in the same
  // order and without fused multiply-adds, so a bubble does not depend on the processor: the
  // same bits, not only close ones. Depths 1 to 3, every kind.
  namespace in = bubbles::geometry::internal;
  struct Restore {
    ~Restore() { in::set_radial_kernels(in::RadialKernels::automatic); }
  } restore;
  const bool avx2 = in::radial_kernels_avx2();
  SurfaceWorkspace w;
  Surface a, b;
  int moved = 0;
  for (int depth : {1, 2, 3}) {
    SurfaceOptions o = uniform_options();
    o.depth = depth;
    SurfaceOptions off = o;
    off.radial_iterations = 0;
    for (CellKind kind : kCellKinds) {
      for (int i = 0; i < (depth == 2 ? 10 : 3); ++i) {
        const HexCell cell = random_cell(kind, 900 + i);
        in::set_radial_kernels(in::RadialKernels::portable);
        ASSERT_FALSE(in::radial_kernels_avx2());
        make_surface(cell, o, w, a);
        in::set_radial_kernels(in::RadialKernels::automatic);
        make_surface(cell, o, w, b);
        EXPECT_EQ(a.positions, b.positions)
            << to_string(kind) << " seed " << 900 + i << " depth " << depth;
        // The comparison is of smoothed bubbles: the radial step moved them.
        moved += make_surface(cell, off).positions != a.positions;
      }
    }
  }
  EXPECT_EQ(moved, 9 * (10 + 3 + 3));
  if (!avx2) GTEST_SKIP() << "no AVX2 on this processor: only the portable kernels ran";
}

TEST(RadialSmoothing, LowersTheLargestAngleOfEveryKind) {
  SurfaceOptions off = uniform_options();
  off.radial_iterations = 0;
  const SurfaceOptions on = uniform_options();
  const auto& tris = surface_topology(on.depth).finest().triangles;
  for (CellKind kind : kCellKinds) {
    double sum_off = 0, sum_on = 0;
    for (int i = 0; i < 30; ++i) {
      const HexCell cell = random_cell(kind, 700 + i);
      sum_off += smoothness(make_surface(cell, off).positions, tris).max_dihedral_deg;
      sum_on += smoothness(make_surface(cell, on).positions, tris).max_dihedral_deg;
    }
    EXPECT_LT(sum_on, sum_off) << to_string(kind);
  }
}

TEST(NormalisedFrame, AnAffineImageOfACellHasTheAffineImageOfItsBubble) {
  // Without the radial smoothing (angles are not affine invariants), the bubble of M(cell) is
  // M(bubble of cell): both cells are faired in the same normalised frame, up to a rotation.
  SurfaceOptions o = uniform_options();
  o.radial_iterations = 0;
  SurfaceOptions own = o;
  own.normalised_frame = false;
  const Eigen::Matrix3d r1 = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d r2 =
      Eigen::AngleAxisd(-1.1, Vec3(3, -1, 2).normalized()).toRotationMatrix();
  const Eigen::Matrix3d m = r1 * Vec3(1.0, 0.6, 0.03).asDiagonal() * r2;  // a slab
  const Vec3 t(0.3, -2.0, 5.0);
  double worst = 0, own_gap = 0;
  for (CellKind kind : {CellKind::convex, CellKind::concave, CellKind::sheared}) {
    for (int i = 0; i < 10; ++i) {
      const HexCell cell = random_cell(kind, 40 + i);
      HexCell image;
      for (int k = 0; k < 8; ++k) image.corners[k] = m * cell.corners[k] + t;
      const Surface a = make_surface(cell, o), b = make_surface(image, o);
      const Surface c = make_surface(image, own);
      const double size = cell_size(image);
      for (std::size_t v = 0; v < a.positions.size(); ++v) {
        const Vec3 mapped = m * a.positions[v] + t;
        worst = std::max(worst, (b.positions[v] - mapped).norm() / size);
        own_gap = std::max(own_gap, (c.positions[v] - mapped).norm() / size);
      }
    }
  }
  EXPECT_LT(worst, 1e-9);
  // Fairing the slab in its own frame gives another bubble (the reason for the frame).
  EXPECT_GT(own_gap, 1e-2);
}

TEST(NormalisedFrame, TheCubeIsFairedInItsOwnFrame) {
  // Isotropic moments: the map would be a multiple of the identity and only add rounding, so the
  // cube's bubble is bit for bit that of the cell's own frame.
  SurfaceOptions own = uniform_options();
  own.normalised_frame = false;
  EXPECT_EQ(make_surface(unit_cube()).positions, make_surface(unit_cube(), own).positions);
}

// A cell whose hard rule pins vertices (a reflex hex edge) is pushed by
// radial_volume_weight_hard, every other cell by radial_volume_weight (docs/fairing.md,
// "Reflex edges' volume"): swapping the weight a cell does not use changes nothing, bit for bit,
// and the one it uses changes its bubble. Uniform and adaptive alike.
TEST(RadialSmoothing, CellsWithHardVerticesTakeTheirOwnPush) {
  for (const bool adaptive : {false, true}) {
    SurfaceOptions o = uniform_options();
    o.adaptive.enabled = adaptive;
    for (const CellKind kind : {CellKind::reflex, CellKind::convex, CellKind::thin}) {
      const HexCell cell = random_cell(kind, 41);
      const auto roles = vertex_roles(cell, o);
      const bool hard = std::any_of(roles.begin(), roles.end(), [](auto r) { return r == 1; });
      EXPECT_EQ(hard, kind == CellKind::reflex) << to_string(kind);
      SurfaceOptions unused = o, used = o;
      (hard ? unused.radial_volume_weight : unused.radial_volume_weight_hard) = 0.3;
      (hard ? used.radial_volume_weight_hard : used.radial_volume_weight) = 0.3;
      const Surface a = make_surface(cell, o), b = make_surface(cell, unused),
                    c = make_surface(cell, used);
      EXPECT_EQ(a.positions, b.positions) << to_string(kind) << " adaptive " << adaptive;
      EXPECT_NE(a.positions, c.positions) << to_string(kind) << " adaptive " << adaptive;
    }
  }
}
