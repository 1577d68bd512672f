#include "geometry/hex_cell.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"

using namespace bubbles::geometry;

namespace {

// Principal extents of the cell's bounding volume, longest first.
std::array<double, 3> extents_of(const HexCell& c) {
  return principal_axes(refined_control_positions(c, 0), surface_topology(0).levels[0].triangles)
      .extents;
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

Vec3 face_centre(const HexCell& c, int f) {
  Vec3 m = Vec3::Zero();
  for (int i : kHexFaces[f]) m += c.corners[i] / 4.0;
  return m;
}

// Outward (Newell) normal of hex face f.
Vec3 face_normal(const HexCell& c, int f) {
  Vec3 n = Vec3::Zero();
  for (int k = 0; k < 4; ++k) {
    n += c.corners[kHexFaces[f][k]].cross(c.corners[kHexFaces[f][(k + 1) % 4]]);
  }
  return n.normalized();
}

// Interior dihedral angle of the cell at hex edge e, measured between its two faces through
// their centres (above 180 degrees: a reflex, valley edge).
double interior_dihedral_deg(const HexCell& c, int e) {
  const int a = kHexEdges[e][0], b = kHexEdges[e][1];
  int faces[2], n = 0;
  for (int f = 0; f < 6; ++f) {
    const auto& q = kHexFaces[f];
    if (std::count(q.begin(), q.end(), a) && std::count(q.begin(), q.end(), b)) faces[n++] = f;
  }
  const Vec3 m = 0.5 * (c.corners[a] + c.corners[b]);
  const Vec3 axis = (c.corners[b] - c.corners[a]).normalized();
  const auto across = [&](int f) {
    const Vec3 d = face_centre(c, f) - m;
    return Vec3(d - d.dot(axis) * axis);
  };
  const double phi = angle_deg(across(faces[0]), across(faces[1]));
  const bool reflex = (face_centre(c, faces[1]) - m).dot(face_normal(c, faces[0])) > 0;
  return reflex ? 360 - phi : phi;
}

// Distances of the 8 corners to their centroid, divided by the median one, ascending: a corner
// pushed toward the centre is nearer than the others.
std::array<double, 8> corner_distance_ratios(const HexCell& c) {
  Vec3 m = Vec3::Zero();
  for (const Vec3& q : c.corners) m += q / 8.0;
  std::array<double, 8> d;
  for (int i = 0; i < 8; ++i) d[i] = (c.corners[i] - m).norm();
  std::sort(d.begin(), d.end());
  const double median = 0.5 * (d[3] + d[4]);
  for (double& x : d) x /= median;
  return d;
}

}  // namespace

TEST(HexCell, UnitCubeIsValidWithVolumeOne) {
  const CellCheck c = check_cell(unit_cube());
  EXPECT_TRUE(c.ok()) << c.message;
  EXPECT_NEAR(c.volume, 1.0, 1e-15);
}

TEST(HexCell, BoundingVolumeIsTighterThanTheConvexHullForConcaveCells) {
  // Corner 6 pushed to the centre: the hull of the 8 corners is the cube minus a corner
  // tetrahedron; the control polyhedron is smaller still.
  HexCell c = unit_cube();
  c.corners[6] = Vec3(0.5, 0.5, 0.5);
  const double hull = 1.0 - 1.0 / 6.0 * 0.5;  // not exact: any value below the cube's
  EXPECT_LT(bounding_volume(c), hull);
  EXPECT_GT(bounding_volume(c), 0.5);
}

TEST(HexCell, DefectsAreDetectedAndNamed) {
  HexCell flat = unit_cube();
  for (Vec3& p : flat.corners) p.z() = 0.5;
  EXPECT_EQ(check_cell(flat).defect, CellDefect::degenerate);

  HexCell inverted = unit_cube();
  for (Vec3& p : inverted.corners) p.x() = -p.x();  // a mirror image
  const CellCheck ci = check_cell(inverted);
  EXPECT_EQ(ci.defect, CellDefect::inverted);
  EXPECT_NE(ci.message.find("inverted"), std::string::npos);

  // Corner 6 pushed through the bottom face: the side faces pass through each other while the
  // signed volume stays positive. (A twisted prism stays a valid polyhedron up to a half turn.)
  HexCell twisted = unit_cube();
  twisted.corners[6] = Vec3(1, 1, -0.5);
  const CellCheck ct = check_cell(twisted);
  EXPECT_EQ(ct.defect, CellDefect::twisted) << ct.message;
  EXPECT_THROW(require_valid_cell(twisted), bubbles::InvalidCell);

  HexCell nan = unit_cube();
  nan.corners[3].x() = NAN;
  const CellCheck cn = check_cell(nan);
  EXPECT_EQ(cn.defect, CellDefect::degenerate);
  EXPECT_NE(cn.message.find("corner 3"), std::string::npos);
}

TEST(HexCell, RandomCellsOfEveryKindAreValidAndReproducible) {
  for (CellKind k : kCellKinds) {
    for (std::uint64_t s = 0; s < 500; ++s) {
      const HexCell a = random_cell(k, s), b = random_cell(k, s);
      for (int i = 0; i < 8; ++i) ASSERT_EQ(a.corners[i], b.corners[i]);
      const CellCheck c = check_cell(a);
      ASSERT_TRUE(c.ok()) << to_string(k) << " seed " << s << ": " << c.message;
    }
  }
  EXPECT_NE(random_cell(CellKind::convex, 1).corners[0],
            random_cell(CellKind::convex, 2).corners[0]);
}

TEST(HexCell, PresetsAndParsing) {
  for (const char* name : {"cube", "concave", "twisted", "thin", "random"}) {
    EXPECT_TRUE(check_cell(preset_cell(name, 3)).ok()) << name;
  }
  EXPECT_THROW(preset_cell("sphere"), bubbles::InvalidInput);
  const HexCell c = parse_cell("0 0 0, 1 0 0, 1 1 0, 0 1 0, 0 0 1, 1 0 1, 1 1 1, 0 1 1", "--cell");
  for (int i = 0; i < 8; ++i) EXPECT_EQ(c.corners[i], unit_cube().corners[i]);
  try {
    parse_cell("0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 x 1 0 1 1", "--cell");
    FAIL();
  } catch (const bubbles::InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--cell"), std::string::npos);
    EXPECT_NE(m.find("number 20"), std::string::npos);
    // The token is described, never quoted (the input may be any file).
    EXPECT_NE(m.find("(a 1-character token) is not a number"), std::string::npos) << m;
    EXPECT_EQ(m.find("'x'"), std::string::npos) << m;
  }
  EXPECT_THROW(parse_cell("1 2 3", "f"), bubbles::InvalidInput);
  EXPECT_THROW(parse_cell("0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 inf", "f"),
               bubbles::InvalidInput);
}

// The table, unit_cube_corner and unit_cube agree, and the table is the diagram's order: the
// edges and faces join corners one axis apart.
TEST(HexCell, UnitCubeCornerTableIsVtkOrder) {
  const HexCell cube = unit_cube();
  for (int i = 0; i < 8; ++i) {
    const auto& b = kUnitCubeCorners[static_cast<std::size_t>(i)];
    EXPECT_EQ(unit_cube_corner(b[0], b[1], b[2]), i);
    EXPECT_EQ(cube.corners[i], Vec3(b[0], b[1], b[2]));
  }
  static_assert(unit_cube_corner(1, 1, 0) == 2 && unit_cube_corner(0, 1, 1) == 7);
  EXPECT_EQ(unit_cube_corner(2, 0, 0), -1);
  for (const auto& e : kHexEdges) {
    const auto& a = kUnitCubeCorners[static_cast<std::size_t>(e[0])];
    const auto& b = kUnitCubeCorners[static_cast<std::size_t>(e[1])];
    EXPECT_EQ(std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]), 1);
  }
}

// At each corner of the unit cube the map is that corner, exactly (weights 1 and 0), for cells
// of every kind; the weights are those of the map and sum to 1.
TEST(HexCell, TrilinearMapHitsTheCornersExactly) {
  for (CellKind kind : kCellKinds) {
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const HexCell c = random_cell(kind, seed);
      for (int i = 0; i < 8; ++i) {
        const auto& b = kUnitCubeCorners[static_cast<std::size_t>(i)];
        EXPECT_EQ(trilinear(c, b[0], b[1], b[2]), c.corners[i]) << to_string(kind) << " " << i;
        EXPECT_EQ(trilinear(c, Vec3(b[0], b[1], b[2])), c.corners[i]);
        const auto w = trilinear_weights(b[0], b[1], b[2]);
        for (int j = 0; j < 8; ++j) EXPECT_EQ(w[static_cast<std::size_t>(j)], i == j ? 1.0 : 0.0);
      }
    }
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  const HexCell c = random_cell(CellKind::twisted, 5);
  for (int s = 0; s < 100; ++s) {
    const Vec3 uvw(u(rng), u(rng), u(rng));
    const auto w = trilinear_weights(uvw.x(), uvw.y(), uvw.z());
    Vec3 x = Vec3::Zero();
    double sum = 0;
    for (std::size_t i = 0; i < 8; ++i) {
      x += w[i] * c.corners[i];
      sum += w[i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_EQ(trilinear(c, uvw), x);  // the same sum in the same order
  }
}

// invert_trilinear is the inverse of trilinear on mildly distorted cells (jittered, rotated,
// scaled unit cubes), inside the cell and a little outside it.
TEST(HexCell, InvertTrilinearRecoversCellCoordinates) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u01(0, 1), near(-0.2, 1.2);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const HexCell c = random_cell(CellKind::convex, seed);
    for (int s = 0; s < 20; ++s) {
      const Vec3 uvw =
          s < 15 ? Vec3(u01(rng), u01(rng), u01(rng)) : Vec3(near(rng), near(rng), near(rng));
      const TrilinearInverse r = invert_trilinear(c, trilinear(c, uvw));
      ASSERT_TRUE(r.converged) << seed << " " << uvw.transpose();
      EXPECT_LT((r.uvw - uvw).lpNorm<Eigen::Infinity>(), 1e-10) << seed << " " << uvw.transpose();
    }
    // The corners themselves and the centre.
    for (int i = 0; i < 8; ++i) {
      const auto& b = kUnitCubeCorners[static_cast<std::size_t>(i)];
      const TrilinearInverse r = invert_trilinear(c, c.corners[i]);
      ASSERT_TRUE(r.converged);
      EXPECT_LT((r.uvw - Vec3(b[0], b[1], b[2])).lpNorm<Eigen::Infinity>(), 1e-10);
    }
  }
  // A point far outside: not inside [0, 1]^3 whatever Newton did, and a NaN point never
  // converges.
  const HexCell cube = unit_cube();
  const TrilinearInverse far = invert_trilinear(cube, Vec3(10, 0.5, 0.5));
  EXPECT_GT(far.uvw.x(), 1);
  EXPECT_FALSE(invert_trilinear(cube, Vec3::Constant(NAN)).converged);
  // A degenerate (flat) cell: the Jacobian is singular, so no convergence.
  HexCell flat = unit_cube();
  for (Vec3& p : flat.corners) p.z() = 0;
  EXPECT_FALSE(invert_trilinear(flat, Vec3(0.5, 0.5, 0)).converged);
}

TEST(HexCell, KindNamesRoundTrip) {
  for (CellKind k : kCellKinds) EXPECT_EQ(parse_cell_kind(to_string(k)), k);
  try {
    parse_cell_kind("blob");
    FAIL();
  } catch (const bubbles::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'blob'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("concave-two"), std::string::npos);
  }
}

// Each kind has the property its name claims, measured on 500 cells.
TEST(HexCell, NeedlesAre20To50TimesLongerThanWide) {
  double lo = 1e9, hi = 0;
  for (std::uint64_t s = 0; s < 500; ++s) {
    const auto x = extents_of(random_cell(CellKind::needle, s));
    lo = std::min(lo, x[0] / x[1]);
    hi = std::max(hi, x[0] / x[1]);
    EXPECT_LT(x[1] / x[2], 1.3) << "seed " << s << ": the cross-section is square";
  }
  EXPECT_GT(lo, 18);
  EXPECT_LT(lo, 21);
  EXPECT_GT(hi, 48);
  EXPECT_LT(hi, 53);
}

TEST(HexCell, SlabsAreOneToFivePercentThickAndThinCellsThreeToTen) {
  const auto range = [](CellKind k) {
    double lo = 1e9, hi = 0;
    for (std::uint64_t s = 0; s < 500; ++s) {
      const auto x = extents_of(random_cell(k, s));
      lo = std::min(lo, x[2] / x[1]);
      hi = std::max(hi, x[2] / x[1]);
    }
    return std::pair<double, double>(lo, hi);
  };
  const auto [slab_lo, slab_hi] = range(CellKind::slab);
  // Thickness over width of the solid; the in-plane jitter moves it by up to about 30%.
  EXPECT_GT(slab_lo, 0.007);
  EXPECT_LT(slab_lo, 0.012);
  EXPECT_GT(slab_hi, 0.045);
  EXPECT_LT(slab_hi, 0.065);
  const auto [thin_lo, thin_hi] = range(CellKind::thin);
  EXPECT_GT(thin_lo, 0.025);
  EXPECT_LT(thin_hi, 0.14);
}

TEST(HexCell, ShearedCellsLeanBy30To60Degrees) {
  double lo = 180, hi = 0;
  for (std::uint64_t s = 0; s < 500; ++s) {
    const HexCell c = random_cell(CellKind::sheared, s);
    Vec3 up = Vec3::Zero();
    for (int i = 0; i < 4; ++i) up += c.corners[i + 4] - c.corners[i];
    const double lean = angle_deg(up, -face_normal(c, 4));  // face 4 is the bottom, outward down
    lo = std::min(lo, lean);
    hi = std::max(hi, lean);
  }
  EXPECT_GT(lo, 25);
  EXPECT_LT(lo, 34);
  EXPECT_GT(hi, 56);
  EXPECT_LT(hi, 65);
}

TEST(HexCell, ReflexCellsHaveExactlyOneValleyEdge) {
  double lo = 360, hi = 0;
  for (std::uint64_t s = 0; s < 500; ++s) {
    const HexCell c = random_cell(CellKind::reflex, s);
    int valleys = 0;
    for (int e = 0; e < 12; ++e) {
      const double a = interior_dihedral_deg(c, e);
      if (a > 180) {
        ++valleys;
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
    }
    EXPECT_EQ(valleys, 1) << "seed " << s;
  }
  EXPECT_GT(lo, 182);  // 190 before the corners' jitter
  EXPECT_LT(hi, 218);
  // A box has none.
  for (int e = 0; e < 12; ++e) EXPECT_NEAR(interior_dihedral_deg(unit_cube(), e), 90, 1e-9);
}

TEST(HexCell, ConcaveTwoCellsHaveTwoCornersPulledIn) {
  // Means over 500 cells: the jitter blurs single cells, the means separate clearly.
  const auto means = [](CellKind k) {
    double two_nearest = 0, third = 0;
    for (std::uint64_t s = 0; s < 500; ++s) {
      const auto d = corner_distance_ratios(random_cell(k, s));
      two_nearest += (d[0] + d[1]) / 1000;
      third += d[2] / 500;
      if (k == CellKind::concave_two) {
        EXPECT_LT(d[1], 0.95) << "seed " << s;
      }
    }
    return std::pair<double, double>(two_nearest, third);
  };
  const auto [pushed, rest] = means(CellKind::concave_two);
  EXPECT_LT(pushed, 0.72);
  EXPECT_GT(rest, 0.9);
  const auto [cube_two, cube_rest] = means(CellKind::convex);
  EXPECT_GT(cube_two, 0.85);
  EXPECT_GT(cube_rest, 0.9);
}
