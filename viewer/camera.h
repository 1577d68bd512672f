#pragma once
// The viewer's orbit camera: a target point, an azimuth and elevation about the z axis (z up)
// and a distance. Pure math, no OpenGL, so headless renders, picking and tests share it.
#include <Eigen/Dense>
#include <optional>

#include "flow/field.h"
#include "geometry/types.h"

namespace bubbles::viewer {

using geometry::Vec3;
using Mat4 = Eigen::Matrix4d;

struct Camera {
  Vec3 target = Vec3::Zero();
  /// Degrees about +z. 0 looks along +y (from -y: x to the right, z up); 90 looks along -x.
  double azimuth = 30;
  /// Degrees above the xy plane, clamped to (-89, 89) by orbit().
  double elevation = 20;
  double distance = 5;      ///< from the eye to the target, > 0
  double fov = 35;          ///< vertical field of view, degrees
  double scene_radius = 1;  ///< radius of the fitted bounds; sets the near and far planes

  Vec3 eye() const;
  /// Unit vector from the eye to the target.
  Vec3 forward() const;
  Mat4 view() const;
  /// Perspective projection for a viewport of the given aspect ratio (width / height).
  Mat4 projection(double aspect) const;
};

/// Axis-aligned bounds, empty when lo > hi.
struct Box {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  bool empty() const { return !(lo.array() <= hi.array()).all(); }
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    if (b.empty()) return;
    add(b.lo);
    add(b.hi);
  }
};

/// A camera looking at the centre of `box` from (azimuth, elevation), far enough back that the
/// box's bounding sphere fills the smaller field of view with a 5% margin. An empty box gives the
/// unit cube around the origin.
Camera fit_camera(const Box& box, double azimuth = 30, double elevation = 20, double fov = 35);

/// The nearest camera from (azimuth, elevation) looking at the centre of `box` that shows all 8
/// of its corners inside the viewport (aspect = width / height) less a `margin` (fraction of the
/// width and of the height) on every side: the box fills the viewport as far as its shape
/// allows. An empty box gives the unit cube around the origin. scene_radius is the box's.
Camera frame_box(const Box& box, double aspect, double azimuth = 30, double elevation = 20,
                 double fov = 35, double margin = 0.05);

/// Widens camera.scene_radius (which sets the near and far planes) so that everything in `drawn`
/// lies between them, without moving the camera. An empty box changes nothing.
void hold_in_depth(Camera& camera, const Box& drawn);

/// Mouse controls. orbit: degrees; pan: fractions of the view height; zoom: factor (> 1 nearer).
void orbit(Camera& camera, double d_azimuth, double d_elevation);
void pan(Camera& camera, double dx, double dy);
void zoom(Camera& camera, double factor);
/// Wheel zoom toward the cursor: the eye and the target move by `factor` (> 1 nearer) toward the
/// point under pixel (x, y) at the target's depth, so that point stays under the cursor.
/// A factor that is not finite and positive changes nothing.
void zoom_at(Camera& camera, int width, int height, double x, double y, double factor);

/// Pixel coordinates (x to the right, y down, pixel centres at +0.5) of `p` in a width x height
/// viewport, or nothing when p is behind the eye.
std::optional<Eigen::Vector2d> project(const Camera& camera, int width, int height, const Vec3& p);

/// The eye ray through pixel (x, y) (same convention as project()): origin and unit direction.
void pixel_ray(const Camera& camera, int width, int height, double x, double y, Vec3& origin,
               Vec3& direction);

}  // namespace bubbles::viewer
