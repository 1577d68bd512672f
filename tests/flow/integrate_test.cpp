// Lock-step integrators against exact flow maps: convergence orders on a linear field, periods,
// the Burgers and vortical closed forms, volume conservation and growth, invalid samples.
#include "flow/integrate.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "flow/analytic.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

constexpr double kPi = 3.141592653589793;

// Advance all points `steps` steps of dt; expects every sample to be valid.
void run(const VectorField& f, Method m, double dt, int steps, std::vector<Vec3>& pts) {
  IntegratorWorkspace w;
  std::vector<Validity> s(pts.size());
  for (int i = 0; i < steps; ++i) {
    advance(f, m, dt, pts.data(), pts.size(), s.data(), w);
    for (const Validity v : s) ASSERT_EQ(v, Validity::valid);
  }
}

// The signed volume of a hexahedron with straight edges and each quad face split into 4
// triangles about its centroid (divergence theorem). Affine-covariant: under a linear map M it
// scales exactly by det M, so it measures a linear flow map's volume change without
// discretisation error. Corners are taken relative to corner 0, so that a small cell far from
// the origin keeps its digits.
double hex_volume(const std::array<Vec3, 8>& corners) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) c[i] = corners[i] - corners[0];
  double v = 0;
  for (const auto& f : geometry::kHexFaces) {
    const Vec3 m = 0.25 * (c[f[0]] + c[f[1]] + c[f[2]] + c[f[3]]);
    for (int e = 0; e < 4; ++e) v += m.dot(c[f[e]].cross(c[f[(e + 1) % 4]]));
  }
  return v / 6;
}

std::vector<Vec3> cube(const Vec3& centre, double size) {
  std::vector<Vec3> out;
  for (const Vec3& u : geometry::unit_cube().corners)
    out.push_back(centre + size * (u - Vec3::Constant(0.5)));
  return out;
}

double volume_of(const std::vector<Vec3>& p) {
  std::array<Vec3, 8> c;
  std::copy(p.begin(), p.end(), c.begin());
  return hex_volume(c);
}

// Relative volume change of a cube of `size` at `centre` advected for time T.
double volume_ratio(const VectorField& f, Method m, double dt, double T, const Vec3& centre,
                    double size) {
  std::vector<Vec3> p = cube(centre, size);
  const double v0 = volume_of(p);
  run(f, m, dt, static_cast<int>(std::lround(T / dt)), p);
  return volume_of(p) / v0;
}

LinearField non_normal_linear() {
  Linear l;
  l.A << 0.2, 1.0, 0.3, -0.8, -0.1, 0.5, 0.1, 0.4, 0.3;  // trace 0.4, not normal
  return LinearField(l);
}

// Max error at T = 1 against the exact flow map, from three start points.
double linear_error(const LinearField& f, Method m, int steps) {
  const Eigen::Matrix3d A = f.formula().A;
  const Eigen::Matrix3d E = Eigen::Matrix3d(A).exp();
  std::vector<Vec3> p = {Vec3(1, 0, 0), Vec3(0.3, -0.7, 1.2), Vec3(-2, 1, 0.5)};
  const std::vector<Vec3> p0 = p;
  run(f, m, 1.0 / steps, steps, p);
  double err = 0;
  for (std::size_t i = 0; i < p.size(); ++i) err = std::max(err, (p[i] - E * p0[i]).norm());
  return err;
}

}  // namespace

TEST(Integrate, ParseMethod) {
  EXPECT_EQ(parse_method("euler"), Method::euler);
  EXPECT_EQ(parse_method("rk2"), Method::rk2);
  EXPECT_EQ(parse_method("rk4"), Method::rk4);
  EXPECT_STREQ(to_string(Method::rk2), "rk2");
  EXPECT_EQ(order(Method::rk4), 4);
  try {
    parse_method("rk45");
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'rk45'"), std::string::npos) << e.what();
  }
}

TEST(Integrate, LinearFieldConvergesAtTheMethodsOrder) {
  // The error against e^{tA} x0 at t = 1, as dt halves twice; observed order = log2 of the ratio.
  const LinearField f = non_normal_linear();
  struct Case {
    Method m;
    int steps;
  };
  for (const Case c : {Case{Method::euler, 200}, Case{Method::rk2, 100}, Case{Method::rk4, 20}}) {
    const double e1 = linear_error(f, c.m, c.steps);
    const double e2 = linear_error(f, c.m, 2 * c.steps);
    const double e3 = linear_error(f, c.m, 4 * c.steps);
    const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
    EXPECT_NEAR(p1, order(c.m), 0.1) << to_string(c.m) << " errors " << e1 << " " << e2;
    EXPECT_NEAR(p2, order(c.m), 0.1) << to_string(c.m) << " errors " << e2 << " " << e3;
  }
  EXPECT_LT(linear_error(f, Method::rk4, 80), 1e-8);
}

TEST(Integrate, AffineFieldMatchesTheAugmentedExponential) {
  // v = A x + b: (x, 1) evolves by the exponential of [[A, b], [0, 0]].
  Linear l;
  l.A << -0.3, 0.9, 0, -0.9, -0.3, 0.2, 0, 0.1, 0.25;
  l.b = Vec3(0.5, -0.2, 1);
  const LinearField f(l);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.topLeftCorner<3, 3>() = l.A;
  M.topRightCorner<3, 1>() = l.b;
  const double T = 2;
  const Eigen::Matrix4d E = (T * M).exp();
  std::vector<Vec3> p = {Vec3(1, 2, -1)};
  run(f, Method::rk4, 0.01, 200, p);
  EXPECT_NEAR((p[0] - (E * Eigen::Vector4d(1, 2, -1, 1)).head<3>()).norm(), 0, 1e-9);
}

TEST(Integrate, RigidRotationReturnsAfterOnePeriodAndKeepsItsRadius) {
  const auto f = make_analytic_field("rotation", {{"axis_x", 1},
                                                  {"axis_y", -2},
                                                  {"axis_z", 2},
                                                  {"omega", 0.5},
                                                  {"centre_x", 0.3},
                                                  {"centre_y", -1},
                                                  {"centre_z", 2}});
  const Vec3 axis = Vec3(1, -2, 2).normalized(), centre(0.3, -1, 2);
  const auto radius = [&](const Vec3& p) { return (p - centre).cross(axis).norm(); };
  std::vector<Vec3> p = {Vec3(1, 1, 1), Vec3(-2, 0.5, 3), Vec3(0, 0, 0)};
  const std::vector<Vec3> p0 = p;
  const int steps = 400;
  const double dt = 2 * kPi / 0.5 / steps;
  IntegratorWorkspace w;
  std::vector<Validity> s(p.size());
  for (int k = 0; k < steps; ++k) {
    advance(*f, Method::rk4, dt, p.data(), p.size(), s.data(), w);
    for (std::size_t i = 0; i < p.size(); ++i)
      ASSERT_NEAR(radius(p[i]), radius(p0[i]), 1e-9 * (1 + radius(p0[i])));
  }
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR((p[i] - p0[i]).norm(), 0, 1e-8);
}

TEST(Integrate, BurgersParticlesFollowTheClosedForm) {
  // r(t) = r0 e^{-alpha t / 2}, z(t) = z0 e^{alpha t}.
  const double alpha = 0.8;
  const auto f = make_analytic_field("burgers", {{"strain", alpha}, {"viscosity", 0.2}});
  std::vector<Vec3> p = {Vec3(1.5, 0, 0.1), Vec3(0.2, -0.4, -0.3), Vec3(0, 0, 0.5)};
  const std::vector<Vec3> p0 = p;
  const double T = 2;
  run(*f, Method::rk4, 0.005, 400, p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r0 = std::hypot(p0[i].x(), p0[i].y()), r = std::hypot(p[i].x(), p[i].y());
    EXPECT_NEAR(r, r0 * std::exp(-alpha * T / 2), 1e-9);
    EXPECT_NEAR(p[i].z(), p0[i].z() * std::exp(alpha * T), 1e-9);
  }
}

TEST(Integrate, VorticalFieldRotatesAndStretchesAnOffAxisBubble) {
  // Each corner: azimuth phi0 + omega t, radius s0 e^{-a t / 2} and, with K = b s0^2 / (2a),
  // z = (z0 + w0 / a + K) e^{a t} - w0 / a - K e^{-a t} (a = stretch, b = shear, div 0).
  const double omega = 1.2, w0 = 0.1, a = 0.3, b = 0.2, T = 4;
  const auto f =
      make_analytic_field("vortical", {{"omega", omega}, {"w0", w0}, {"stretch", a}, {"shear", b}});
  std::vector<Vec3> p = cube(Vec3(1, 0, 0), 0.2);
  const std::vector<Vec3> p0 = p;
  run(*f, Method::rk4, 0.01, 400, p);
  double zmin0 = 1e9, zmax0 = -1e9, zmin = 1e9, zmax = -1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double s0 = std::hypot(p0[i].x(), p0[i].y()), K = b * s0 * s0 / (2 * a);
    const double phi = std::atan2(p0[i].y(), p0[i].x()) + omega * T;
    const double s = s0 * std::exp(-a * T / 2);
    const double z = (p0[i].z() + w0 / a + K) * std::exp(a * T) - w0 / a - K * std::exp(-a * T);
    EXPECT_NEAR((p[i] - Vec3(s * std::cos(phi), s * std::sin(phi), z)).norm(), 0, 1e-8);
    zmin0 = std::min(zmin0, p0[i].z()), zmax0 = std::max(zmax0, p0[i].z());
    zmin = std::min(zmin, p[i].z()), zmax = std::max(zmax, p[i].z());
  }
  EXPECT_GT(zmax - zmin, 3 * (zmax0 - zmin0));  // stretched along z (e^{aT} = 3.3)
  EXPECT_NEAR(volume_of(p) / volume_of(p0), 1, 1e-3);
}

TEST(Integrate, LinearDivergenceFreeFlowMapsConserveVolumeWithErrorFallingWithDt) {
  // Their RK4 step is a linear map, so the hexahedron's volume error is the integrator's alone.
  Linear l;
  l.A << 0.5, 1, 0, -2, 0, 0.3, 0.1, 0.2, -0.5;  // trace 0
  const LinearField lin(l);
  const auto rot = make_analytic_field("rotation", {{"axis_x", 1}, {"axis_y", 1}, {"omega", 2}});
  const auto saddle = make_analytic_field("saddle");
  for (const VectorField* f :
       {static_cast<const VectorField*>(&lin), static_cast<const VectorField*>(rot.get()),
        static_cast<const VectorField*>(saddle.get())}) {
    const double e1 =
        std::abs(volume_ratio(*f, Method::rk4, 0.1, 2, Vec3(0.4, -0.3, 0.2), 0.5) - 1);
    const double e2 =
        std::abs(volume_ratio(*f, Method::rk4, 0.05, 2, Vec3(0.4, -0.3, 0.2), 0.5) - 1);
    EXPECT_TRUE(e2 < e1 / 8 || e2 < 1e-13) << f->describe() << ": " << e1 << " -> " << e2;
    EXPECT_LT(e2, 1e-5) << f->describe();
  }
}

TEST(Integrate, VolumeGrowsAsTheExponentialOfTheDivergence) {
  // Linear fields: V(t) = V0 e^{t trace A}, to the integrator's accuracy.
  Saddle s;
  s.rate = Vec3(1, -0.5, 0.3);
  const SaddleField saddle(s);
  const LinearField lin = non_normal_linear();
  for (const AnalyticVectorField* f : {static_cast<const AnalyticVectorField*>(&saddle),
                                       static_cast<const AnalyticVectorField*>(&lin)}) {
    const double T = 1.5, expected = std::exp(T * f->divergence(Vec3::Zero()));
    EXPECT_NEAR(volume_ratio(*f, Method::rk4, 0.01, T, Vec3(0.2, 0.1, -0.3), 1) / expected, 1, 1e-9)
        << f->describe();
  }
  // Lorenz is nonlinear: the straight-edged hexahedron follows the true volume
  // V0 e^{-(sigma + 1 + beta) t} up to O(size^2) (measured 4e-7 at size 0.01).
  const auto lorenz = make_analytic_field("lorenz");
  const double T = 0.2, expected = std::exp(T * lorenz->divergence(Vec3::Zero()));
  EXPECT_NEAR(volume_ratio(*lorenz, Method::rk4, 0.001, T, Vec3(1, 1, 20), 1e-2) / expected, 1,
              2e-6);
}

TEST(Integrate, NonlinearDivergenceFreeFieldsConserveBubbleVolume) {
  // ABC and the inside of Hill's vortex over t = 2. The true deformed region keeps its volume; the
  // straight-edged hexahedron of the advected corners departs from it by O(size^2) (measured:
  // 2.5e-3 and 6.0e-3 at size 0.05, the same for dt = 0.02 ... 0.005, so the integrator's share is
  // negligible). Stated tolerance: below 2.5 size^2, falling 4x as the size halves.
  const auto abc = make_analytic_field("abc");
  const auto hill = make_analytic_field("hill");
  for (const auto& [f, centre] :
       {std::pair{abc.get(), Vec3(0.5, 1, -0.5)}, std::pair{hill.get(), Vec3(0.5, 0, 0.1)}}) {
    const double e1 = std::abs(volume_ratio(*f, Method::rk4, 0.01, 2, centre, 0.05) - 1);
    const double e2 = std::abs(volume_ratio(*f, Method::rk4, 0.01, 2, centre, 0.025) - 1);
    EXPECT_LT(e1, 2.5 * 0.05 * 0.05) << f->describe();
    EXPECT_NEAR(e1 / e2, 4, 0.3) << f->describe();
  }
}

namespace {

// Uniform (1, 0, 0), blanked on (1, 1.15], outside the domain beyond 1.15; counts its calls in
// the hints.
class Wall final : public VectorField {
 public:
  void sample(const Vec3* p, std::size_t n, Vec3* v, Validity* s,
              std::int64_t* hints) const override {
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = p[i].x() > 1.15  ? Validity::outside_domain
             : p[i].x() > 1.0 ? Validity::blanked
                              : Validity::valid;
      v[i] = s[i] == Validity::valid ? Vec3(1, 0, 0) : Vec3::Zero();
      if (hints) ++hints[i];
    }
  }
  std::string describe() const override { return "wall"; }
};

}  // namespace

TEST(Integrate, AnInvalidStageLeavesThePointInPlaceAndReportsTheFirstReason) {
  const Wall f;
  IntegratorWorkspace w;
  // dt 0.4 from x = 0.9: RK4 stages at 0.9, 1.1 (blanked), 1.1, 1.3 (outside); from 0 all valid;
  // from 2 the first sample is already outside.
  std::vector<Vec3> p = {Vec3(0.9, 0, 0), Vec3(0, 1, 2), Vec3(2, 0, 0)};
  std::vector<Validity> s(3, Validity::valid);
  std::vector<std::int64_t> hints(3, 0);
  advance(f, Method::rk4, 0.4, p.data(), p.size(), s.data(), w, hints.data());
  EXPECT_EQ(s[0], Validity::blanked);
  EXPECT_EQ(p[0], Vec3(0.9, 0, 0));
  EXPECT_EQ(s[1], Validity::valid);
  EXPECT_NEAR((p[1] - Vec3(0.4, 1, 2)).norm(), 0, 1e-15);
  EXPECT_EQ(s[2], Validity::outside_domain);
  EXPECT_EQ(p[2], Vec3(2, 0, 0));
  for (const auto h : hints) EXPECT_EQ(h, 4);  // every stage saw the hints
  // RK2's midpoint 1.1 is blanked too; Euler samples only the start and moves.
  p = {Vec3(0.9, 0, 0)};
  advance(f, Method::rk2, 0.4, p.data(), 1, s.data(), w);
  EXPECT_EQ(s[0], Validity::blanked);
  EXPECT_EQ(p[0], Vec3(0.9, 0, 0));
  advance(f, Method::euler, 0.4, p.data(), 1, s.data(), w);
  EXPECT_EQ(s[0], Validity::valid);
  EXPECT_NEAR(p[0].x(), 1.3, 1e-15);
}

TEST(Integrate, NoAllocationOnceTheWorkspaceIsWarm) {
  const auto f = make_analytic_field("abc");
  std::vector<Vec3> p(1000, Vec3(0.1, 0.2, 0.3));
  std::vector<Validity> s(p.size());
  IntegratorWorkspace w;
  advance(*f, Method::rk4, 0.01, p.data(), p.size(), s.data(), w);
  const Vec3* k = w.k.data();
  const Vec3* sum = w.sum.data();
  const Vec3* stage = w.stage.data();
  const Validity* sv = w.stage_validity.data();
  for (std::size_t n : {1000, 10, 999}) {
    for (const Method m : {Method::euler, Method::rk2, Method::rk4})
      advance(*f, m, 0.01, p.data(), n, s.data(), w);
    EXPECT_EQ(w.k.data(), k);
    EXPECT_EQ(w.sum.data(), sum);
    EXPECT_EQ(w.stage.data(), stage);
    EXPECT_EQ(w.stage_validity.data(), sv);
  }
}

TEST(Integrate, BatchAdvanceEqualsOnePointAtATime) {
  const auto f = make_analytic_field("lorenz");
  std::vector<Vec3> batch = {Vec3(1, 1, 1), Vec3(-3, 2, 20), Vec3(0.1, 0, 5), Vec3(7, 7, 27)};
  std::vector<Vec3> single = batch;
  std::vector<Validity> s(batch.size());
  IntegratorWorkspace w;
  for (int k = 0; k < 50; ++k) {
    advance(*f, Method::rk4, 0.002, batch.data(), batch.size(), s.data(), w);
    for (auto& q : single) advance(*f, Method::rk4, 0.002, &q, 1, s.data(), w);
  }
  for (std::size_t i = 0; i < batch.size(); ++i) EXPECT_EQ(batch[i], single[i]);  // bit for bit
}

TEST(Integrate, RankineOrbitsDriftInRadiusAtFourthOrder) {
  // Outside the core the Rankine vortex has v_theta = G / (2 pi r): circular orbits of period
  // 4 pi^2 r^2 / G. Inside it is a rigid rotation. Stated bound: after one period RK4's radial
  // drift is below 1e-6 r at 100 steps a period, and falls at least 12x (order 4: 16x) when the
  // step halves.
  const auto f = make_analytic_field("rankine", {{"circulation", 2.0}, {"core_radius", 0.5}});
  for (const double r0 : {0.3, 1.5}) {
    const double v = r0 <= 0.5 ? 2.0 * r0 / (2 * M_PI * 0.25) : 2.0 / (2 * M_PI * r0);
    const double period = 2 * M_PI * r0 / v;
    double drift[2];
    for (int k = 0; k < 2; ++k) {
      const int steps = 100 << k;
      std::vector<Vec3> p = {Vec3(r0, 0, 0.2)};
      run(*f, Method::rk4, period / steps, steps, p);
      drift[k] = std::abs(std::hypot(p[0].x(), p[0].y()) - r0) / r0;
      EXPECT_NEAR(p[0].z(), 0.2, 1e-15);
    }
    EXPECT_LT(drift[0], 1e-6) << "r0 " << r0;
    EXPECT_TRUE(drift[1] < drift[0] / 12 || drift[1] < 1e-14)
        << "r0 " << r0 << ": " << drift[0] << " -> " << drift[1];
  }
}
