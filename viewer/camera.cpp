#include "viewer/camera.h"

#include <algorithm>
#include <cmath>

namespace bubbles::viewer {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

Vec3 Camera::forward() const {
  const double a = azimuth * kDeg, e = elevation * kDeg;
  // Eye direction from the target: azimuth 0 puts the eye on -y.
  const Vec3 to_eye(std::sin(a) * std::cos(e), -std::cos(a) * std::cos(e), std::sin(e));
  return -to_eye;
}

Vec3 Camera::eye() const {
  return target - distance * forward();
}

Mat4 Camera::view() const {
  const Vec3 f = forward();
  // Right-handed: s = f x up. At the clamped elevation f is never parallel to z.
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  const Vec3 u = s.cross(f);
  const Vec3 e = eye();
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Mat4 Camera::projection(double aspect) const {
  // Near and far bracket the scene sphere; near never collapses to zero when zoomed inside.
  const double r = std::max(scene_radius, 1e-9);
  const double n = std::max(distance - 2 * r, distance * 1e-3);
  const double f = distance + 4 * r;
  const double t = 1.0 / std::tan(0.5 * fov * kDeg);
  Mat4 p = Mat4::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2 * f * n / (n - f);
  p(3, 2) = -1;
  return p;
}

Camera fit_camera(const Box& box, double azimuth, double elevation, double fov) {
  Box b = box;
  if (b.empty()) {
    b.lo = Vec3::Constant(-0.5);
    b.hi = Vec3::Constant(0.5);
  }
  Camera c;
  c.target = 0.5 * (b.lo + b.hi);
  c.azimuth = azimuth;
  c.elevation = std::clamp(elevation, -89.0, 89.0);
  c.fov = fov;
  c.scene_radius = std::max(0.5 * (b.hi - b.lo).norm(), 1e-6);
  // The vertical fov is the smaller one for landscape viewports.
  c.distance = 1.05 * c.scene_radius / std::sin(0.5 * fov * kDeg);
  return c;
}

Camera frame_box(const Box& box, double aspect, double azimuth, double elevation, double fov,
                 double margin) {
  Camera c = fit_camera(box, azimuth, elevation, fov);
  Box b = box;
  if (b.empty()) {
    b.lo = Vec3::Constant(-0.5);
    b.hi = Vec3::Constant(0.5);
  }
  const Vec3 f = c.forward();
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  const Vec3 u = s.cross(f);
  const double keep = std::clamp(1 - 2 * margin, 0.05, 1.0);
  const double ty = std::tan(0.5 * fov * kDeg) * keep;
  const double tx = ty * (aspect > 0 && std::isfinite(aspect) ? aspect : 1.0);
  // Corner k at depth d + z_k in front of the eye is inside when |x_k| <= (d + z_k) tx and
  // |y_k| <= (d + z_k) ty: the smallest such d, kept in front of every corner.
  double d = 0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(),
                 (k & 4) ? b.hi.z() : b.lo.z());
    const Vec3 r = p - c.target;
    const double z = r.dot(f);
    d = std::max({d, std::abs(r.dot(s)) / tx - z, std::abs(r.dot(u)) / ty - z,
                  -z + 1e-3 * c.scene_radius});
  }
  c.distance = std::max(d, 1e-6);
  return c;
}

void hold_in_depth(Camera& camera, const Box& drawn) {
  if (drawn.empty()) return;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p((k & 1) ? drawn.hi.x() : drawn.lo.x(), (k & 2) ? drawn.hi.y() : drawn.lo.y(),
                 (k & 4) ? drawn.hi.z() : drawn.lo.z());
    camera.scene_radius = std::max(camera.scene_radius, (p - camera.target).norm());
  }
}

void orbit(Camera& camera, double d_azimuth, double d_elevation) {
  camera.azimuth = std::fmod(camera.azimuth + d_azimuth, 360.0);
  camera.elevation = std::clamp(camera.elevation + d_elevation, -89.0, 89.0);
}

void pan(Camera& camera, double dx, double dy) {
  const Vec3 f = camera.forward();
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  const Vec3 u = s.cross(f);
  const double h = 2 * camera.distance * std::tan(0.5 * camera.fov * kDeg);
  camera.target += (-dx * s + dy * u) * h;
}

void zoom(Camera& camera, double factor) {
  if (factor > 0 && std::isfinite(factor)) camera.distance /= factor;
}

void zoom_at(Camera& camera, int width, int height, double x, double y, double factor) {
  if (!(factor > 0) || !std::isfinite(factor) || width < 1 || height < 1) return;
  Vec3 o, dir;
  pixel_ray(camera, width, height, x, y, o, dir);
  const Vec3 f = camera.forward();
  // The point under the cursor on the plane through the target facing the eye; scaling the eye
  // and the target about it keeps the ray from the eye to it, hence its pixel.
  const Vec3 p = o + dir * (camera.distance / std::max(dir.dot(f), 1e-9));
  camera.target = p + (camera.target - p) / factor;
  camera.distance /= factor;
}

std::optional<Eigen::Vector2d> project(const Camera& camera, int width, int height, const Vec3& p) {
  const Eigen::Vector4d clip =
      camera.projection(double(width) / height) * camera.view() * p.homogeneous();
  if (clip.w() <= 0) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return Eigen::Vector2d((x + 1) * 0.5 * width, (1 - y) * 0.5 * height);
}

void pixel_ray(const Camera& camera, int width, int height, double x, double y, Vec3& origin,
               Vec3& direction) {
  const double ndc_x = 2 * x / width - 1, ndc_y = 1 - 2 * y / height;
  const double t = std::tan(0.5 * camera.fov * kDeg);
  const Vec3 f = camera.forward();
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  const Vec3 u = s.cross(f);
  origin = camera.eye();
  direction = (f + ndc_x * t * double(width) / height * s + ndc_y * t * u).normalized();
}

}  // namespace bubbles::viewer
