#include "geometry/hex_cell.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/verify.h"

namespace bubbles::geometry {
namespace {

// Reproducible uniform doubles from a 64-bit Mersenne twister (the standard distributions are
// not specified bit-for-bit across standard libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed * 0x9E3779B97F4A7C15ull + 0x243F6A8885A308D3ull) {}
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int index(int n) { return static_cast<int>(uniform() * n) % n; }
  Vec3 jitter(double a) { return Vec3(uniform(-a, a), uniform(-a, a), uniform(-a, a)); }
  Eigen::Matrix3d rotation() {
    // Uniform random rotation from a uniformly distributed unit quaternion (Shoemake).
    const double u1 = uniform(), u2 = uniform() * 2 * M_PI, u3 = uniform() * 2 * M_PI;
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    Eigen::Quaterniond q(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3));
    return q.normalized().toRotationMatrix();
  }

 private:
  std::mt19937_64 gen_;
};

Vec3 unit_corner(int i) {
  const auto& c = kUnitCubeCorners[static_cast<std::size_t>(i)];
  return Vec3(c[0], c[1], c[2]);
}

HexCell centred_box(const Vec3& size) {
  HexCell c;
  for (int i = 0; i < 8; ++i)
    c.corners[i] = (unit_corner(i) - Vec3(0.5, 0.5, 0.5)).cwiseProduct(size);
  return c;
}

// A jittered box flattened to thickness t along a random axis (thin and slab cells); the jitter
// along that axis is scaled with t so that the box stays valid.
HexCell flattened_box(Rng& rng, double t) {
  Vec3 size(1, 1, 1);
  const int axis = rng.index(3);
  size[axis] = t;
  HexCell c = centred_box(size);
  for (Vec3& p : c.corners) {
    Vec3 j = rng.jitter(0.1);
    j[axis] *= 2 * t;
    p += j;
  }
  return c;
}

void place(HexCell& c, Rng& rng) {
  const double s = std::exp(rng.uniform(std::log(0.5), std::log(2.0)));
  const Eigen::Matrix3d r = rng.rotation();
  const Vec3 t = rng.jitter(5.0);
  for (Vec3& p : c.corners) p = r * (s * p) + t;
}

Vec3 centre_of(const HexCell& c) {
  Vec3 m = Vec3::Zero();
  for (const Vec3& p : c.corners) m += p;
  return m / 8.0;
}

void twist_top(HexCell& c, double angle) {
  const double cs = std::cos(angle), sn = std::sin(angle);
  for (int i = 4; i < 8; ++i) {
    Vec3& p = c.corners[i];
    p = Vec3(cs * p.x() - sn * p.y(), sn * p.x() + cs * p.y(), p.z());
  }
}

}  // namespace

HexCell unit_cube() {
  HexCell c;
  for (int i = 0; i < 8; ++i) c.corners[i] = unit_corner(i);
  return c;
}

Vec3 trilinear(const HexCell& c, double u, double v, double w) {
  const std::array<double, 8> wt = trilinear_weights(u, v, w);
  Vec3 x = Vec3::Zero();
  for (std::size_t i = 0; i < 8; ++i) x += wt[i] * c.corners[i];
  return x;
}

Vec3 trilinear(const HexCell& c, const Vec3& uvw) {
  return trilinear(c, uvw.x(), uvw.y(), uvw.z());
}

TrilinearInverse invert_trilinear(const HexCell& cell, const Vec3& p, int max_iterations) {
  TrilinearInverse r;
  Vec3 uvw = Vec3::Constant(0.5);
  // The four edge vectors along each axis, at (v, w), (u, w) and (u, v) = (0, 0), (1, 0), (0, 1),
  // (1, 1); the Jacobian's columns blend them bilinearly.
  const auto& c = cell.corners;
  const Vec3 eu[4] = {c[1] - c[0], c[2] - c[3], c[5] - c[4], c[6] - c[7]};
  const Vec3 ev[4] = {c[3] - c[0], c[2] - c[1], c[7] - c[4], c[6] - c[5]};
  const Vec3 ew[4] = {c[4] - c[0], c[5] - c[1], c[7] - c[3], c[6] - c[2]};
  double last_step = INFINITY;
  for (int it = 0; it < max_iterations; ++it) {
    const double u = uvw.x(), v = uvw.y(), w = uvw.z();
    Eigen::Matrix3d J;
    J.col(0) =
        (1 - v) * (1 - w) * eu[0] + v * (1 - w) * eu[1] + (1 - v) * w * eu[2] + v * w * eu[3];
    J.col(1) =
        (1 - u) * (1 - w) * ev[0] + u * (1 - w) * ev[1] + (1 - u) * w * ev[2] + u * w * ev[3];
    J.col(2) =
        (1 - u) * (1 - v) * ew[0] + u * (1 - v) * ew[1] + (1 - u) * v * ew[2] + u * v * ew[3];
    const double det = J.determinant();
    const double scale = J.col(0).norm() * J.col(1).norm() * J.col(2).norm();
    // A (near-)singular Jacobian: the cell is degenerate here, Newton cannot be trusted.
    if (!(std::abs(det) > 1e-12 * scale)) break;
    const Vec3 residual = p - trilinear(cell, uvw);
    const Vec3 step = J.inverse() * residual;
    if (!step.allFinite()) break;
    // Keep iterates near the cell: far outside, the trilinear map folds and Newton wanders off,
    // while a cell walk only needs to know on which side the point is.
    uvw = (uvw + step).cwiseMax(-3.0).cwiseMin(4.0);
    last_step = step.lpNorm<Eigen::Infinity>();
    if (last_step <= 1e-13) {
      r.converged = true;
      break;
    }
  }
  // Slow (linear) convergence near a degenerate corner still gives a usable point.
  if (!r.converged && last_step <= 1e-9) r.converged = true;
  r.uvw = uvw;
  return r;
}

std::string_view to_string(CellKind kind) {
  switch (kind) {
    case CellKind::convex:
      return "convex";
    case CellKind::concave:
      return "concave";
    case CellKind::thin:
      return "thin";
    case CellKind::twisted:
      return "twisted";
    case CellKind::needle:
      return "needle";
    case CellKind::sheared:
      return "sheared";
    case CellKind::reflex:
      return "reflex";
    case CellKind::slab:
      return "slab";
    case CellKind::concave_two:
      return "concave-two";
  }
  return "?";
}

CellKind parse_cell_kind(std::string_view name) {
  for (CellKind k : kCellKinds) {
    if (name == to_string(k)) return k;
  }
  std::string names;
  for (CellKind k : kCellKinds) names += (names.empty() ? "" : ", ") + std::string(to_string(k));
  throw InvalidInput("unknown cell kind '" + std::string(name) + "': expected one of " + names);
}

HexCell random_cell(CellKind kind, std::uint64_t seed) {
  Rng rng(seed ^ (static_cast<std::uint64_t>(kind) << 56));
  HexCell c;
  switch (kind) {
    case CellKind::convex: {
      c = centred_box(Vec3(1, 1, 1));
      for (Vec3& p : c.corners) p += rng.jitter(0.15);
      break;
    }
    case CellKind::concave: {
      c = centred_box(Vec3(1, 1, 1));
      for (Vec3& p : c.corners) p += rng.jitter(0.1);
      const Vec3 m = centre_of(c);
      const int n = 1 + rng.index(2);
      const int first = rng.index(8);
      for (int k = 0; k < n; ++k) {
        const int i = k == 0 ? first : (first + 1 + rng.index(7)) % 8;
        c.corners[i] += rng.uniform(0.25, 0.45) * (m - c.corners[i]);
      }
      break;
    }
    case CellKind::thin: {
      const double t = rng.uniform(0.03, 0.10);
      c = flattened_box(rng, t);
      break;
    }
    case CellKind::twisted: {
      c = centred_box(Vec3(1, 1, 1));
      const double angle = rng.uniform(25, 70) * M_PI / 180 * (rng.uniform() < 0.5 ? -1 : 1);
      twist_top(c, angle);
      for (Vec3& p : c.corners) p += rng.jitter(0.05);
      break;
    }
    case CellKind::needle: {
      Vec3 size(1, 1, 1);
      size[rng.index(3)] = rng.uniform(20, 50);
      c = centred_box(size);
      for (Vec3& p : c.corners) p += rng.jitter(0.05);
      break;
    }
    case CellKind::sheared: {
      c = centred_box(Vec3(1, 1, 1));
      const double shear = std::tan(rng.uniform(30, 60) * M_PI / 180);
      const double dir = rng.uniform(0, 2 * M_PI);
      for (Vec3& p : c.corners) {
        p.x() += shear * std::cos(dir) * p.z();
        p.y() += shear * std::sin(dir) * p.z();
        p += rng.jitter(0.05);
      }
      break;
    }
    case CellKind::reflex: {
      // Both corners of one hex edge move along minus the sum of its two faces' outward normals
      // until they pass the plane through the neighbouring edges: a dart cross-section whose
      // interior angle at the edge is `angle` (> 180 degrees).
      c = centred_box(Vec3(1, 1, 1));
      const int e = rng.index(12);
      const double angle = rng.uniform(190, 210) * M_PI / 180;
      const int a = kHexEdges[e][0], b = kHexEdges[e][1];
      Vec3 inward = Vec3::Zero();
      for (const auto& f : kHexFaces) {
        const bool has_a = std::find(f.begin(), f.end(), a) != f.end();
        const bool has_b = std::find(f.begin(), f.end(), b) != f.end();
        if (!has_a || !has_b) continue;
        Vec3 centre = Vec3::Zero();
        for (int i : f) centre += c.corners[i];
        inward -= 2 * centre / 4.0;  // the unit outward normal of the box face
      }
      // The corner sits at distance sqrt(1/2) from the diagonal plane through its neighbours;
      // past it by t, the interior angle is 360 - 2 atan(sqrt(1/2) / t).
      const double half_diagonal = std::sqrt(0.5);
      const double t = half_diagonal / std::tan(M_PI - angle / 2);
      for (int i : {a, b}) c.corners[i] += (half_diagonal + t) * inward.normalized();
      for (Vec3& p : c.corners) p += rng.jitter(0.03);
      break;
    }
    case CellKind::slab: {
      const double t = rng.uniform(0.01, 0.05);
      c = flattened_box(rng, t);
      break;
    }
    case CellKind::concave_two: {
      c = centred_box(Vec3(1, 1, 1));
      for (Vec3& p : c.corners) p += rng.jitter(0.05);
      const Vec3 m = centre_of(c);
      const int first = rng.index(8);
      const int second = (first + 1 + rng.index(7)) % 8;
      for (int i : {first, second}) c.corners[i] += rng.uniform(0.2, 0.6) * (m - c.corners[i]);
      break;
    }
  }
  place(c, rng);
  return c;
}

HexCell preset_cell(std::string_view name, std::uint64_t seed) {
  if (name == "cube") return unit_cube();
  if (name == "concave") {
    // The paper's Fig. 1-2 situation: a cell deformed to a concave volume (two corners pushed in).
    HexCell c = unit_cube();
    const Vec3 m(0.5, 0.5, 0.5);
    c.corners[6] += 0.4 * (m - c.corners[6]);
    c.corners[1] += 0.3 * (m - c.corners[1]);
    return c;
  }
  if (name == "twisted") {
    HexCell c = centred_box(Vec3(1, 1, 1));
    twist_top(c, 60 * M_PI / 180);
    for (Vec3& p : c.corners) p += Vec3(0.5, 0.5, 0.5);
    return c;
  }
  if (name == "thin") {
    HexCell c = unit_cube();
    for (Vec3& p : c.corners) p.z() *= 0.05;
    return c;
  }
  if (name == "random") {
    const CellKind kinds[4] = {CellKind::convex, CellKind::concave, CellKind::thin,
                               CellKind::twisted};
    return random_cell(kinds[seed % 4], seed);
  }
  throw InvalidInput("unknown cell preset '" + std::string(name) +
                     "': expected cube, concave, twisted, thin or random");
}

HexCell parse_cell(std::string_view text, std::string_view source) {
  std::vector<double> values;
  std::string token;
  int index = 0;
  auto flush = [&] {
    if (token.empty()) return;
    ++index;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    // The token is described, not quoted: a scene may name any file the user can read.
    if (end == token.c_str() || *end != '\0') {
      throw InvalidInput(std::string(source) + ": number " + std::to_string(index) + " (a " +
                         std::to_string(token.size()) + "-character token) is not a number");
    }
    if (!std::isfinite(v)) {
      throw InvalidInput(std::string(source) + ": number " + std::to_string(index) +
                         " is not finite");
    }
    values.push_back(v);
    token.clear();
  };
  for (char ch : text) {
    if (ch == ',' || std::isspace(static_cast<unsigned char>(ch))) {
      flush();
    } else {
      token.push_back(ch);
    }
  }
  flush();
  if (values.size() != 24) {
    throw InvalidInput(std::string(source) + ": expected 24 numbers (8 corners x y z in VTK " +
                       "hexahedron order), found " + std::to_string(values.size()));
  }
  HexCell c;
  for (int i = 0; i < 8; ++i)
    c.corners[i] = Vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
  return c;
}

CellCheck check_cell(const HexCell& cell, const CellCheckOptions& options) {
  CellCheck r;
  for (int i = 0; i < 8; ++i) {
    if (!cell.corners[i].allFinite()) {
      r.defect = CellDefect::degenerate;
      r.message = "corner " + std::to_string(i) + " has a non-finite coordinate";
      return r;
    }
  }
  Vec3 lo = cell.corners[0], hi = cell.corners[0];
  for (const Vec3& p : cell.corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  r.volume = bounding_volume(cell);
  std::ostringstream msg;
  if (!(std::abs(r.volume) >= options.degenerate_tolerance * diag * diag * diag) || diag == 0) {
    r.defect = CellDefect::degenerate;
    msg << "degenerate cell: bounding volume " << r.volume << " is below "
        << options.degenerate_tolerance << " x diagonal^3 (diagonal " << diag << ")";
  } else if (r.volume < 0) {
    r.defect = CellDefect::inverted;
    msg << "inverted cell: negative orientation (bounding volume " << r.volume
        << "); corners must follow the VTK hexahedron order, 0-1-2-3 counter-clockwise seen "
           "from corner 4";
  } else if (control_mesh_self_intersects(cell)) {
    r.defect = CellDefect::twisted;
    msg << "twisted cell: its faces intersect each other (the bounding volume is not a valid "
           "polyhedron); break the cell down";
  }
  r.message = msg.str();
  return r;
}

void require_valid_cell(const HexCell& cell, const CellCheckOptions& options) {
  const CellCheck c = check_cell(cell, options);
  if (!c.ok()) throw InvalidCell(c.message);
}

}  // namespace bubbles::geometry
