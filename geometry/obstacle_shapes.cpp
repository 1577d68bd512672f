// Procedural closed meshes (obstacle_shapes.h).
#include "geometry/obstacle_shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::geometry {

ShapeMesh icosphere(const Vec3& centre, double radius, int subdivisions) {
  if (!centre.allFinite()) throw InvalidInput("icosphere: centre is not finite");
  if (!std::isfinite(radius) || radius <= 0) {
    throw InvalidInput("icosphere: radius " + std::to_string(radius) +
                       " is not finite and positive");
  }
  if (subdivisions < 0 || subdivisions > 8) {
    throw InvalidInput("icosphere: subdivisions " + std::to_string(subdivisions) +
                       " is outside 0..8");
  }
  // The unit icosahedron from the three golden rectangles; faces counter-clockwise from outside.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> unit = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                            {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                            {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : unit) p.normalize();
  std::vector<Tri> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    // One midpoint per edge, shared by both triangles so the mesh stays watertight.
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      unit.push_back((unit[a] + unit[b]).normalized());
      const int id = static_cast<int>(unit.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Tri> next;
    next.reserve(4 * tris.size());
    for (const Tri& f : tris) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({ab, f[1], bc});
      next.push_back({ca, bc, f[2]});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  ShapeMesh m;
  m.positions.reserve(unit.size());
  for (const Vec3& u : unit) m.positions.push_back(centre + radius * u);
  m.triangles = std::move(tris);
  return m;
}

double icosphere_inner_radius(const ShapeMesh& mesh, const Vec3& centre) {
  // The foot of the centre on each face plane lies inside the face (the faces are nearly
  // equilateral and their normals point away from the centre), so plane distance is face distance.
  double inner = std::numeric_limits<double>::infinity();
  for (const Tri& f : mesh.triangles) {
    const Vec3& a = mesh.positions[f[0]];
    const Vec3 n = (mesh.positions[f[1]] - a).cross(mesh.positions[f[2]] - a).normalized();
    inner = std::min(inner, std::abs(n.dot(a - centre)));
  }
  return inner;
}

ShapeMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  if (!lo.allFinite() || !hi.allFinite() || !(lo.array() < hi.array()).all()) {
    throw InvalidInput("box_mesh: need finite corners with lo < hi in every coordinate");
  }
  ShapeMesh m;
  // Corner i has x from bit 0, y from bit 1, z from bit 2.
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                             (i & 4) ? hi.z() : lo.z());
  }
  // Two triangles per face, counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  return m;
}

ShapeMesh cylinder_mesh(const Vec3& base, const Vec3& top, double radius, int segments) {
  if (!base.allFinite() || !top.allFinite()) throw InvalidInput("cylinder_mesh: non-finite axis");
  const Vec3 axis = top - base;
  if (!(axis.norm() > 0)) throw InvalidInput("cylinder_mesh: base and top coincide");
  if (!std::isfinite(radius) || radius <= 0) {
    throw InvalidInput("cylinder_mesh: radius " + std::to_string(radius) +
                       " is not finite and positive");
  }
  if (segments < 3) {
    throw InvalidInput("cylinder_mesh: segments " + std::to_string(segments) + " is below 3");
  }
  // An orthonormal frame (u, v, w) with w along the axis, right-handed so that increasing angle
  // runs counter-clockwise seen from the top.
  const Vec3 w = axis.normalized();
  const Vec3 helper = std::abs(w.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = w.cross(helper).normalized();
  const Vec3 v = w.cross(u);
  ShapeMesh m;
  const int n = segments;
  // 0..n-1 bottom rim, n..2n-1 top rim, 2n bottom centre, 2n+1 top centre.
  for (int ring = 0; ring < 2; ++ring) {
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * M_PI * i / n;
      m.positions.push_back((ring ? top : base) + radius * (std::cos(phi) * u + std::sin(phi) * v));
    }
  }
  m.positions.push_back(base);
  m.positions.push_back(top);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});  // side, outward
    m.triangles.push_back({i, n + j, n + i});
    m.triangles.push_back({2 * n, j, i});              // bottom cap, facing -w
    m.triangles.push_back({2 * n + 1, n + i, n + j});  // top cap, facing +w
  }
  return m;
}

}  // namespace bubbles::geometry
