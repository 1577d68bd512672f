// Exact properties of the analytic fields: divergence, boundary conditions, continuity, the
// Beltrami property, batch = point-by-point, and the factory's errors.
#include "flow/analytic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/exceptions.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

constexpr double kPi = 3.141592653589793;

Vec3 velocity_at(const AnalyticVectorField& f, const Vec3& p) {
  Vec3 v;
  EXPECT_EQ(f.velocity(p, v), Validity::valid) << f.describe() << " at " << p.transpose();
  return v;
}

// Jacobian by central differences (error O(h^2) times the third derivatives).
Eigen::Matrix3d jacobian(const AnalyticVectorField& f, const Vec3& p, double h) {
  Eigen::Matrix3d J;
  for (int c = 0; c < 3; ++c) {
    const Vec3 d = h * Vec3::Unit(c);
    J.col(c) = (velocity_at(f, p + d) - velocity_at(f, p - d)) / (2 * h);
  }
  return J;
}

Vec3 curl(const Eigen::Matrix3d& J) {
  return Vec3(J(2, 1) - J(1, 2), J(0, 2) - J(2, 0), J(1, 0) - J(0, 1));
}

// Random points in [-2, 2]^3 away from the surfaces where a field is only C^0 (the Rankine core,
// Hill's sphere), from the inside of the obstacle spheres and from the axis singularity of
// nothing else: every field is smooth elsewhere.
std::vector<Vec3> smooth_points(const std::string& name, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < count) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double r = p.norm(), s = std::hypot(p.x(), p.y());
    if (name == "rankine" && std::abs(s - 1) < 0.01) continue;
    if (name == "hill" && std::abs(r - 1) < 0.01) continue;
    if ((name == "potential_sphere" || name == "stokes_sphere") && r < 1.01) continue;
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST(AnalyticFields, FactoryBuildsEveryFieldWithItsDefaults) {
  ASSERT_EQ(analytic_field_names().size(), 12u);
  for (const auto& name : analytic_field_names()) {
    const auto f = make_analytic_field(name);
    EXPECT_EQ(f->name(), name);
    EXPECT_EQ(f->describe().rfind(name + "(", 0), 0u) << f->describe();
    EXPECT_EQ(f->parameters().size(), analytic_field_defaults(name).size());
  }
}

TEST(AnalyticFields, NumericalDivergenceMatchesTheExactOne) {
  // Fields flagged divergence-free must give ~0; the others (default linear: trace 0.1,
  // Lorenz: -(sigma + 1 + beta), vortical with an expansion) their stated divergence.
  int flagged = 0;
  for (const auto& name : analytic_field_names()) {
    const auto f = make_analytic_field(name);
    flagged += f->divergence_free();
    for (const Vec3& p : smooth_points(name, 200, 7)) {
      const Eigen::Matrix3d J = jacobian(*f, p, 1e-4);
      const double scale = 1 + J.cwiseAbs().maxCoeff();
      EXPECT_NEAR(J.trace(), f->divergence(p), 1e-6 * scale)
          << f->describe() << " at " << p.transpose();
      if (f->divergence_free()) {
        EXPECT_EQ(f->divergence(p), 0);
      }
    }
  }
  EXPECT_EQ(flagged, 10);  // all but the default linear field and Lorenz
  const auto v = make_analytic_field("vortical", {{"expansion", 0.3}});
  EXPECT_FALSE(v->divergence_free());
  for (const Vec3& p : smooth_points("vortical", 50, 8))
    EXPECT_NEAR(jacobian(*v, p, 1e-4).trace(), 0.3, 1e-8);
  // A differential swirl keeps the divergence: the azimuthal speed depends on s alone.
  const auto swirl = make_analytic_field("vortical", {{"swirl_decay", 1.0}, {"expansion", 0.3}});
  for (const Vec3& p : smooth_points("vortical", 50, 9)) {
    EXPECT_NEAR(jacobian(*swirl, p, 1e-4).trace(), 0.3, 1e-8);
    Vec3 w;
    Validity ok;
    swirl->sample(&p, 1, &w, &ok);
    const double s2 = p.x() * p.x() + p.y() * p.y();
    // Angular speed omega / (1 + s^2) about z (omega = 1): v . (-y, x) / s^2.
    EXPECT_NEAR((w.y() * p.x() - w.x() * p.y()) / s2, 1.0 / (1 + s2), 1e-12);
  }
  EXPECT_THROW(make_analytic_field("vortical", {{"swirl_decay", -1.0}}), InvalidInput);
  const auto saddle = make_analytic_field("saddle", {{"rate_z", 0.5}});
  EXPECT_FALSE(saddle->divergence_free());
  EXPECT_NEAR(jacobian(*saddle, Vec3(0.3, -0.2, 1), 1e-4).trace(), 0.5, 1e-10);
}

TEST(AnalyticFields, BatchSamplingEqualsPointByPoint) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Vec3> pts(257);
  for (auto& p : pts) p = Vec3(u(rng), u(rng), u(rng));
  for (const auto& name : analytic_field_names()) {
    const auto f = make_analytic_field(name);
    std::vector<Vec3> v(pts.size());
    std::vector<Validity> s(pts.size());
    f->sample(pts.data(), pts.size(), v.data(), s.data());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Vec3 vi;
      Validity si;
      f->sample(&pts[i], 1, &vi, &si);
      ASSERT_EQ(s[i], si) << name;
      ASSERT_EQ(v[i], vi) << name;  // bit for bit
      if (si != Validity::valid) {
        EXPECT_EQ(vi, Vec3::Zero()) << name;
      }
    }
  }
}

TEST(AnalyticFields, PotentialFlowSlipsOnTheSphereAndIsTheFreeStreamFarAway) {
  const auto f = make_analytic_field("potential_sphere", {{"radius", 0.7}, {"speed", 2}});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int i = 0; i < 500; ++i) {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 v = velocity_at(*f, 0.7 * (1 + 1e-12) * n);
    EXPECT_NEAR(v.dot(n), 0, 1e-9);
    // The exact surface speed is (3/2) U sin(theta).
    EXPECT_NEAR(v.norm(), 1.5 * 2 * std::sqrt(1 - n.x() * n.x()), 1e-9);
    const Vec3 far = velocity_at(*f, 1e3 * n);
    EXPECT_NEAR((far - Vec3(2, 0, 0)).norm(), 0, 1e-8);
    Vec3 in;
    EXPECT_EQ(f->velocity(0.7 * (1 - 1e-9) * n, in), Validity::inside_obstacle);
    EXPECT_EQ(in, Vec3::Zero());
  }
  Vec3 c;
  EXPECT_EQ(f->velocity(Vec3::Zero(), c), Validity::inside_obstacle);
}

TEST(AnalyticFields, StokesFlowHasNoSlipOnTheSphere) {
  const auto f = make_analytic_field("stokes_sphere", {{"radius", 1.3}, {"speed", 0.5}});
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g;
  for (int i = 0; i < 500; ++i) {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    EXPECT_NEAR(velocity_at(*f, 1.3 * (1 + 1e-12) * n).norm(), 0, 1e-11);
    // The free stream is reached only as 1/r: the defect is the Stokeslet's
    // -(3a/4r) U (e + (e.n) n) up to O((a/r)^3).
    const Vec3 defect = velocity_at(*f, 1.3e4 * n) - Vec3(0.5, 0, 0);
    const Vec3 stokeslet = -0.75e-4 * 0.5 * (Vec3(1, 0, 0) + n.x() * n);
    EXPECT_NEAR((defect - stokeslet).norm(), 0, 1e-11);
    Vec3 in;
    EXPECT_EQ(f->velocity(1.3 * (1 - 1e-9) * n, in), Validity::inside_obstacle);
  }
  // On the axis upstream the exact speed is U (1 - 3a/(2r) + a^3/(2r^3)).
  const double r = 3;
  const double a = 1.3;
  EXPECT_NEAR(velocity_at(*f, Vec3(-r, 0, 0)).x(),
              0.5 * (1 - 1.5 * a / r + 0.5 * std::pow(a / r, 3)), 1e-14);
}

TEST(AnalyticFields, RankineIsSolidBodyInsideOneOverROutsideAndContinuous) {
  const double R = 0.8, G = 3.0;
  const auto f = make_analytic_field("rankine", {{"core_radius", R}, {"circulation", G}});
  const double omega = G / (2 * kPi * R * R);
  for (double s : {0.0, 0.1, 0.5, 0.79}) {
    for (double phi : {0.0, 1.0, 2.5}) {
      const Vec3 p(s * std::cos(phi), s * std::sin(phi), 0.3);
      EXPECT_NEAR((velocity_at(*f, p) - omega * Vec3(0, 0, 1).cross(p)).norm(), 0, 1e-14);
    }
  }
  for (double s : {0.81, 1.0, 3.0, 100.0}) {
    const Vec3 p(s * std::cos(0.7), s * std::sin(0.7), -1);
    const Vec3 v = velocity_at(*f, p);
    EXPECT_NEAR(v.norm() * s, G / (2 * kPi), 1e-12);
    EXPECT_NEAR(v.dot(p), 0, 1e-12);
    EXPECT_EQ(v.z(), 0);
  }
  for (double phi = 0; phi < 6.3; phi += 0.5) {
    const Vec3 dir(std::cos(phi), std::sin(phi), 0);
    const Vec3 in = velocity_at(*f, R * (1 - 1e-10) * dir),
               out = velocity_at(*f, R * (1 + 1e-10) * dir);
    EXPECT_NEAR((in - out).norm(), 0, 1e-9);
  }
}

TEST(AnalyticFields, HillsVortexIsContinuousOnItsSphereAndUniformFarAway) {
  const double a = 1.5, U = 0.7;
  const auto f = make_analytic_field("hill", {{"radius", a}, {"speed", U}});
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g;
  for (int i = 0; i < 500; ++i) {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 in = velocity_at(*f, a * (1 - 1e-10) * n),
               out = velocity_at(*f, a * (1 + 1e-10) * n);
    EXPECT_NEAR((in - out).norm(), 0, 1e-8);
    EXPECT_NEAR(in.dot(n), 0, 1e-8);  // the sphere is a stream surface
    EXPECT_NEAR((velocity_at(*f, 1e3 * n) - Vec3(0, 0, U)).norm(), 0, 1e-8);
  }
  // At the centre the flow runs against the free stream, at 3U/2.
  EXPECT_NEAR((velocity_at(*f, Vec3::Zero()) - Vec3(0, 0, -1.5 * U)).norm(), 0, 1e-15);
}

TEST(AnalyticFields, ABCIsABeltramiField) {
  const auto f = make_analytic_field("abc", {{"A", 1.1}, {"B", 0.4}, {"C", -0.9}});
  for (const Vec3& p : smooth_points("abc", 300, 17)) {
    const Vec3 c = curl(jacobian(*f, p, 1e-4));
    EXPECT_NEAR((c - velocity_at(*f, p)).norm(), 0, 1e-7) << p.transpose();
  }
}

TEST(AnalyticFields, BurgersVortexHasItsStatedComponents) {
  const double G = 2.0, nu = 0.1, alpha = 0.6;
  const auto f =
      make_analytic_field("burgers", {{"circulation", G}, {"viscosity", nu}, {"strain", alpha}});
  for (double s : {0.0, 1e-9, 0.2, 1.0, 4.0}) {
    const double phi = 0.4, z = -0.7;
    const Vec3 er(std::cos(phi), std::sin(phi), 0), et(-std::sin(phi), std::cos(phi), 0);
    const Vec3 v = velocity_at(*f, s * er + Vec3(0, 0, z));
    EXPECT_NEAR(v.dot(er), -0.5 * alpha * s, 1e-14);
    EXPECT_NEAR(v.z(), alpha * z, 1e-14);
    // Near the axis 1 - e^{-q} loses its digits: use its Taylor term there.
    const double q = s * s * alpha / (4 * nu);
    const double vt =
        s < 1e-6 ? G / (2 * kPi) * s * alpha / (4 * nu) : G / (2 * kPi * s) * (1 - std::exp(-q));
    EXPECT_NEAR(v.dot(et), vt, 1e-12);
  }
}

TEST(AnalyticFields, RotationAxisIsNormalisedAndZeroAxisRejected) {
  const auto f = make_analytic_field(
      "rotation", {{"axis_x", 0}, {"axis_y", 0}, {"axis_z", 5}, {"omega", 2}, {"centre_x", 1}});
  EXPECT_NEAR((velocity_at(*f, Vec3(2, 0, 0)) - Vec3(0, 2, 0)).norm(), 0, 1e-15);
  EXPECT_THROW(make_analytic_field("rotation", {{"axis_z", 0}}), InvalidInput);
}

TEST(AnalyticFields, FactoryErrorsNameTheFieldAndTheParameter) {
  try {
    make_analytic_field("tornado");
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'tornado'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rankine"), std::string::npos) << e.what();
  }
  try {
    make_analytic_field("rankine", {{"core_radius", 1}, {"radius", 2}});
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'radius'"), std::string::npos) << m;
    EXPECT_NE(m.find("'rankine'"), std::string::npos) << m;
    EXPECT_NE(m.find("core_radius"), std::string::npos) << m;  // lists the valid ones
  }
  try {
    make_analytic_field("hill", {{"radius", -1}});
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("hill"), std::string::npos) << m;
    EXPECT_NE(m.find("'radius'"), std::string::npos) << m;
  }
  EXPECT_THROW(make_analytic_field("uniform", {{"velocity_x", NAN}}), InvalidInput);
  EXPECT_THROW(analytic_field_defaults("nope"), InvalidInput);
}

TEST(AnalyticFields, TypedConstructionMatchesTheFactory) {
  RankineVortex r;
  r.core_radius = 0.5;
  const RankineVortexField typed(r);
  const auto named = make_analytic_field("rankine", {{"core_radius", 0.5}});
  const Vec3 p(0.3, 0.9, 0.1);
  EXPECT_EQ(velocity_at(typed, p), velocity_at(*named, p));
  EXPECT_EQ(typed.describe(), named->describe());
  EXPECT_THROW(RankineVortexField(RankineVortex{0.0}), InvalidInput);
}
