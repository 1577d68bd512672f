#pragma once
// Analytic steady fields with exact properties, for tests and demos (docs/flow.md).
//
// Each field is a small `Formula` struct: its parameters are public members with documented
// defaults, `eval` gives the velocity at one point and is inlined into the batch loop of
// `AnalyticField<Formula>`, so a batch costs one virtual call, never one per point. Set the
// parameters, then wrap: `RankineVortex r; r.core_radius = 0.5; RankineVortexField f(r);`.
// Scene files build them by name instead: `make_analytic_field("rankine", {{"core_radius", .5}})`.
//
// Conventions: a field is defined everywhere (unbounded bounds()) except inside the sphere of
// the two flows past a sphere, where every point is Validity::inside_obstacle with zero velocity
// (r < radius strictly; the surface itself is valid so that boundary conditions can be checked).
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "flow/field.h"

namespace bubbles::flow {

using Mat3 = Eigen::Matrix3d;

/// One named parameter of an analytic field, as the factory and describe() see it.
struct FieldParameter {
  std::string name;
  double value = 0;
};

/// What every analytic field offers beyond VectorField: its exact divergence and parameters.
class AnalyticVectorField : public VectorField {
 public:
  /// The factory name ("rankine", ...).
  virtual const char* name() const = 0;
  /// True when div v = 0 everywhere the field is valid, for the parameters it was built with.
  virtual bool divergence_free() const = 0;
  /// The exact divergence at `p` (meaningful where the field is valid).
  virtual double divergence(const Vec3& p) const = 0;
  /// The parameters in factory order, as used (e.g. the rotation axis after normalisation).
  virtual std::vector<FieldParameter> parameters() const = 0;
  /// One point, for tests and tools; hot paths use sample().
  Validity velocity(const Vec3& p, Vec3& v) const {
    Validity s;
    sample(&p, 1, &v, &s);
    return s;
  }
};

/// The batch loop around one formula. `Formula` provides:
///   static constexpr const char* kName;
///   void prepare();                                  // validate (throw InvalidInput), precompute
///   Validity eval(const Vec3& p, Vec3& v) const;     // v = 0 when not valid
///   double divergence(const Vec3& p) const;
///   bool divergence_free() const;
///   template <class Fn> void visit(Fn&& fn);          // fn(const char* name, double& value)
template <class Formula>
class AnalyticField final : public AnalyticVectorField {
 public:
  /// Throws InvalidInput when a parameter is out of range (the message names it).
  explicit AnalyticField(Formula formula = {}) : f_(std::move(formula)) { f_.prepare(); }

  void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
              std::int64_t* /*hints*/ = nullptr) const override {
    const Formula f = f_;  // a local copy: the parameters stay in registers, no aliasing
    for (std::size_t i = 0; i < n; ++i) validity[i] = f.eval(points[i], velocity[i]);
  }
  std::string describe() const override;
  const char* name() const override { return Formula::kName; }
  bool divergence_free() const override { return f_.divergence_free(); }
  double divergence(const Vec3& p) const override { return f_.divergence(p); }
  std::vector<FieldParameter> parameters() const override {
    std::vector<FieldParameter> out;
    Formula copy = f_;  // visit() hands out references, so visit a copy
    copy.visit([&](const char* n, double& v) { out.push_back({n, v}); });
    return out;
  }
  const Formula& formula() const { return f_; }

 private:
  Formula f_;
};

/// Describe any analytic field as "name(p1=v1, p2=v2, ...)".
std::string describe_analytic(const AnalyticVectorField& field);

template <class Formula>
std::string AnalyticField<Formula>::describe() const {
  return describe_analytic(*this);
}

// ---- The formulas ------------------------------------------------------------------------------

/// v = velocity. Divergence-free.
struct Uniform {
  static constexpr const char* kName = "uniform";
  Vec3 velocity = Vec3(1, 0, 0);  ///< velocity_x, velocity_y, velocity_z

  void prepare() {}
  Validity eval(const Vec3&, Vec3& v) const {
    v = velocity;
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("velocity_x", velocity.x());
    fn("velocity_y", velocity.y());
    fn("velocity_z", velocity.z());
  }
};

/// Rigid rotation v = omega * axis x (p - centre): period 2 pi / |omega|, radius about the axis
/// conserved. Divergence-free. `axis` is normalised by prepare() and must not be zero.
struct RigidRotation {
  static constexpr const char* kName = "rotation";
  Vec3 axis = Vec3(0, 0, 1);              ///< axis_x, axis_y, axis_z (any length but zero)
  double omega = 1;                       ///< angular speed, rad per time unit (right-hand rule)
  Vec3 centre = Vec3::Zero();             ///< centre_x, centre_y, centre_z: a point on the axis
  Vec3 angular_velocity_ = Vec3::Zero();  // derived: omega * unit axis

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    v = angular_velocity_.cross(p - centre);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("axis_x", axis.x());
    fn("axis_y", axis.y());
    fn("axis_z", axis.z());
    fn("omega", omega);
    fn("centre_x", centre.x());
    fn("centre_y", centre.y());
    fn("centre_z", centre.z());
  }
};

/// Affine v = A p + b, exact flow map x(t) = e^{tA} x0 + (integral_0^t e^{sA} ds) b, volumes
/// scale as e^{t trace(A)}. Default: a spiral in x-y (rate -0.1, angular speed 1) that expands
/// along z at rate 0.3, trace 0.1. Divergence-free exactly when trace(A) = 0.
struct Linear {
  static constexpr const char* kName = "linear";
  Mat3 A = (Mat3() << -0.1, -1, 0, 1, -0.1, 0, 0, 0, 0.3).finished();  ///< a11 ... a33 (row, col)
  Vec3 b = Vec3::Zero();                                               ///< b1, b2, b3

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    v.noalias() = A * p + b;
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return A.trace(); }
  bool divergence_free() const { return A.trace() == 0; }
  template <class Fn>
  void visit(Fn&& fn) {
    static constexpr const char* kNames[3][3] = {
        {"a11", "a12", "a13"}, {"a21", "a22", "a23"}, {"a31", "a32", "a33"}};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) fn(kNames[r][c], A(r, c));
    fn("b1", b.x());
    fn("b2", b.y());
    fn("b3", b.z());
  }
};

/// Saddle (hyperbolic stagnation point) v_i = rate_i (p_i - centre_i): stretched along the axes
/// with positive rate, compressed along the others. Default (1, -1, 0): the classic planar saddle,
/// divergence-free; divergence = rate_x + rate_y + rate_z.
struct Saddle {
  static constexpr const char* kName = "saddle";
  Vec3 rate = Vec3(1, -1, 0);  ///< rate_x, rate_y, rate_z (1 / time unit)
  Vec3 centre = Vec3::Zero();  ///< centre_x, centre_y, centre_z: the stagnation point

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    v = rate.cwiseProduct(p - centre);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return rate.sum(); }
  bool divergence_free() const { return rate.sum() == 0; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("rate_x", rate.x());
    fn("rate_y", rate.y());
    fn("rate_z", rate.z());
    fn("centre_x", centre.x());
    fn("centre_y", centre.y());
    fn("centre_z", centre.z());
  }
};

/// Rankine vortex about the z axis: solid-body rotation inside the core (v_theta = G r /
/// (2 pi R^2)), irrotational outside (v_theta = G / (2 pi r)); continuous at r = R, no radial or
/// axial velocity. Divergence-free.
struct RankineVortex {
  static constexpr const char* kName = "rankine";
  double core_radius = 1;                   ///< R > 0
  double circulation = 6.283185307179586;   ///< G (2 pi: v_theta = 1 at the core radius)
  double inner_rate_ = 0, r2_ = 0, k_ = 0;  // derived: G/(2 pi R^2), R^2, G/(2 pi)

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    const double r2 = p.x() * p.x() + p.y() * p.y();
    // v = s (-y, x, 0) with s = v_theta / r.
    const double s = r2 <= r2_ ? inner_rate_ : k_ / r2;
    v = Vec3(-s * p.y(), s * p.x(), 0);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("core_radius", core_radius);
    fn("circulation", circulation);
  }
};

/// Burgers vortex about the z axis, an exact steady Navier-Stokes solution: axial strain
/// v_r = -strain r / 2, v_z = strain z, and swirl v_theta = G / (2 pi r) (1 - e^{-r^2 / d^2}),
/// d^2 = 4 viscosity / strain. A particle's r(t) = r0 e^{-strain t / 2}, z(t) = z0 e^{strain t}.
/// Divergence-free. Defaults give a core radius d = 1.
struct BurgersVortex {
  static constexpr const char* kName = "burgers";
  double circulation = 6.283185307179586;  ///< G
  double viscosity = 0.25;                 ///< nu > 0
  double strain = 1;                       ///< alpha > 0 (1 / time unit)
  double k_ = 0, inv_d2_ = 0;              // derived: G / (2 pi), 1 / d^2

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    const double r2 = p.x() * p.x() + p.y() * p.y();
    const double q = r2 * inv_d2_;
    // s = v_theta / r = k (1 - e^{-q}) / r^2, its limit k / d^2 on the axis; expm1 keeps it
    // accurate near the axis.
    const double s = q > 1e-300 ? -k_ * std::expm1(-q) / r2 : k_ * inv_d2_;
    const double h = -0.5 * strain;
    v = Vec3(h * p.x() - s * p.y(), h * p.y() + s * p.x(), strain * p.z());
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("circulation", circulation);
    fn("viscosity", viscosity);
    fn("strain", strain);
  }
};

/// Arnold-Beltrami-Childress flow v = (A sin z + C cos y, B sin x + A cos z, C sin y + B cos x):
/// a Beltrami field (curl v = v), chaotic streamlines, 2 pi periodic. Divergence-free.
struct ABCFlow {
  static constexpr const char* kName = "abc";
  double A = 1.7320508075688772;  ///< sqrt(3)
  double B = 1.4142135623730951;  ///< sqrt(2)
  double C = 1;

  void prepare() {}
  Validity eval(const Vec3& p, Vec3& v) const {
    const double sx = std::sin(p.x()), cx = std::cos(p.x());
    const double sy = std::sin(p.y()), cy = std::cos(p.y());
    const double sz = std::sin(p.z()), cz = std::cos(p.z());
    v = Vec3(A * sz + C * cy, B * sx + A * cz, C * sy + B * cx);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("A", A);
    fn("B", B);
    fn("C", C);
  }
};

/// Hill's spherical vortex of radius a centred at the origin, axis z, seen in the frame that
/// moves with it: a uniform stream `speed` along +z at infinity (a vortex travelling along -z in
/// still fluid). With s^2 = x^2 + y^2 and r^2 = s^2 + z^2, the Stokes stream function is
///   inside  psi = -(3/4) U s^2 (1 - r^2 / a^2)   (the vortical core: a ring of closed orbits)
///   outside psi =  (1/2) U s^2 (1 - a^3 / r^3)   (potential flow past the sphere)
/// with v_z = psi_s / s, v_s = -psi_z / s. Velocity is continuous at r = a (the sphere is a
/// stream surface). Divergence-free.
struct HillsVortex {
  static constexpr const char* kName = "hill";
  double radius = 1;                ///< a > 0
  double speed = 1;                 ///< U
  double a2_ = 0, a3_ = 0, c_ = 0;  // derived: a^2, a^3, 3 U / (2 a^2)

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    const double s2 = p.x() * p.x() + p.y() * p.y();
    const double r2 = s2 + p.z() * p.z();
    if (r2 < a2_) {
      // v_s / s = -(3U/2) z / a^2 ; v_z = -(3U/2)(1 - (2 s^2 + z^2) / a^2)
      const double q = -c_ * p.z();
      v = Vec3(q * p.x(), q * p.y(), -1.5 * speed + c_ * (2 * s2 + p.z() * p.z()));
    } else {
      // v_s / s = -(3/2) U a^3 z / r^5 ; v_z = U (1 - a^3 / r^3) + (3/2) U a^3 s^2 / r^5
      const double r = std::sqrt(r2);
      const double ar3 = a3_ / (r2 * r), ar5 = ar3 / r2;
      const double q = -1.5 * speed * ar5 * p.z();
      v = Vec3(q * p.x(), q * p.y(), speed * (1 - ar3) + 1.5 * speed * ar5 * s2);
    }
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("radius", radius);
    fn("speed", speed);
  }
};

/// Inviscid potential flow past a sphere of radius a at the origin, free stream `speed` along
/// +x: v = U [e (1 + a^3 / (2 r^3)) - (3/2) a^3 (e . p) p / r^5]. Zero normal velocity on the
/// sphere (it slips), v -> U e far away. Inside the sphere: Validity::inside_obstacle.
/// Divergence-free.
struct PotentialSphere {
  static constexpr const char* kName = "potential_sphere";
  double radius = 1;        ///< a > 0
  double speed = 1;         ///< U, along +x
  double a2_ = 0, a3_ = 0;  // derived

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    const double r2 = p.squaredNorm();
    if (r2 < a2_) {
      v.setZero();
      return Validity::inside_obstacle;
    }
    const double r = std::sqrt(r2);
    const double ar3 = a3_ / (r2 * r);
    const double q = -1.5 * speed * ar3 * p.x() / r2;
    v = q * p;
    v.x() += speed * (1 + 0.5 * ar3);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("radius", radius);
    fn("speed", speed);
  }
};

/// Stokes (creeping) flow past a sphere of radius a at the origin, free stream `speed` along +x:
/// v = U e - (3a/4) (U e / r + (U e . p) p / r^3) - (a^3/4) (U e / r^3 - 3 (U e . p) p / r^5).
/// No slip (v = 0) on the sphere; v -> U e only as 1/r. Inside: Validity::inside_obstacle.
/// Divergence-free.
struct StokesSphere {
  static constexpr const char* kName = "stokes_sphere";
  double radius = 1;  ///< a > 0
  double speed = 1;   ///< U, along +x
  double a2_ = 0;     // derived

  void prepare();
  Validity eval(const Vec3& p, Vec3& v) const {
    const double r2 = p.squaredNorm();
    if (r2 < a2_) {
      v.setZero();
      return Validity::inside_obstacle;
    }
    const double r = std::sqrt(r2);
    const double a = radius, ar = a / r, ar3 = ar * ar * ar;
    // Along e: U (1 - 3a/(4r) - a^3/(4r^3)); along p: U x (-3a/(4 r^3) + 3 a^3 / (4 r^5)).
    const double q = speed * p.x() * 0.75 * (ar3 - ar) / r2;
    v = q * p;
    v.x() += speed * (1 - 0.75 * ar - 0.25 * ar3);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return 0; }
  bool divergence_free() const { return true; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("radius", radius);
    fn("speed", speed);
  }
};

/// The Lorenz system as a steady field v = (sigma (y - x), x (rho - z) - y, x y - beta z):
/// constant divergence -(sigma + 1 + beta), so volumes shrink as e^{-(sigma + 1 + beta) t}.
/// Defaults: the classic chaotic parameters.
struct Lorenz {
  static constexpr const char* kName = "lorenz";
  double sigma = 10;
  double rho = 28;
  double beta = 2.6666666666666665;  ///< 8/3

  void prepare() {}
  Validity eval(const Vec3& p, Vec3& v) const {
    v = Vec3(sigma * (p.y() - p.x()), p.x() * (rho - p.z()) - p.y(), p.x() * p.y() - beta * p.z());
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return -(sigma + 1 + beta); }
  bool divergence_free() const { return sigma + 1 + beta == 0; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("sigma", sigma);
    fn("rho", rho);
    fn("beta", beta);
  }
};

/// The vortical field of the paper's Fig. 13-15: swirl about the z axis with an axial speed that
/// grows along z and away from the axis, so an off-axis bubble rotates, is stretched along z and
/// sheared (its outer side rises faster). With s^2 = x^2 + y^2:
///   v = (-w y - c x, w x - c y, w0 + stretch z + shear s^2),
///   c = (stretch - expansion) / 2,  w = omega / (1 + swirl_decay s^2).
/// The radial inflow -c (x, y) balances the axial stretching, so div v = `expansion` exactly:
/// the default 0 gives a divergence-free field (a swirling Burgers-like strain); a positive value
/// makes bubbles grow as e^{expansion t}.
struct Vortical {
  static constexpr const char* kName = "vortical";
  double omega = 1;      ///< swirl angular speed about z
  double w0 = 0.1;       ///< axial speed on the axis at z = 0
  double stretch = 0.2;  ///< axial growth along z (d v_z / d z)
  double shear = 0.1;    ///< axial growth away from the axis (v_z gains shear * s^2)
  double expansion = 0;  ///< the constant div v
  /// Differential swirl: the angular speed is omega / (1 + swirl_decay s^2), so that a bubble
  /// is also drawn out along its helical path (0: rigid swirl). An azimuthal velocity that
  /// depends on s alone is divergence-free, so div v stays `expansion`.
  double swirl_decay = 0;
  double c_ = 0;  // derived: radial inflow rate

  void prepare();  ///< throws InvalidInput for a negative swirl_decay
  Validity eval(const Vec3& p, Vec3& v) const {
    const double s2 = p.x() * p.x() + p.y() * p.y();
    const double w = omega / (1 + swirl_decay * s2);
    v = Vec3(-w * p.y() - c_ * p.x(), w * p.x() - c_ * p.y(), w0 + stretch * p.z() + shear * s2);
    return Validity::valid;
  }
  double divergence(const Vec3&) const { return expansion; }
  bool divergence_free() const { return expansion == 0; }
  template <class Fn>
  void visit(Fn&& fn) {
    fn("omega", omega);
    fn("w0", w0);
    fn("stretch", stretch);
    fn("shear", shear);
    fn("expansion", expansion);
    fn("swirl_decay", swirl_decay);
  }
};

using UniformField = AnalyticField<Uniform>;
using RigidRotationField = AnalyticField<RigidRotation>;
using LinearField = AnalyticField<Linear>;
using SaddleField = AnalyticField<Saddle>;
using RankineVortexField = AnalyticField<RankineVortex>;
using BurgersVortexField = AnalyticField<BurgersVortex>;
using ABCField = AnalyticField<ABCFlow>;
using HillsVortexField = AnalyticField<HillsVortex>;
using PotentialSphereField = AnalyticField<PotentialSphere>;
using StokesSphereField = AnalyticField<StokesSphere>;
using LorenzField = AnalyticField<Lorenz>;
using VorticalField = AnalyticField<Vortical>;

// ---- By name (scene files) ---------------------------------------------------------------------

/// The factory names, in a fixed order: uniform, rotation, linear, saddle, rankine, burgers, abc,
/// hill, potential_sphere, stokes_sphere, lorenz, vortical.
const std::vector<std::string>& analytic_field_names();

/// The parameters of field `name` with their defaults, in factory order. Throws InvalidInput for
/// an unknown name.
std::vector<FieldParameter> analytic_field_defaults(const std::string& name);

/// Build field `name`; parameters not given keep their defaults. Throws InvalidInput naming the
/// field when it is unknown (listing the known ones), naming the parameter and the field when a
/// parameter is unknown (listing the field's parameters) or out of range, e.g. a zero radius.
std::unique_ptr<AnalyticVectorField> make_analytic_field(
    const std::string& name, const std::map<std::string, double>& params = {});

}  // namespace bubbles::flow
