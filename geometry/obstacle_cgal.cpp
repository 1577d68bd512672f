// Obstacle (obstacle.h): validation, and queries on a CGAL AABB tree over a Surface_mesh.
//
// The Surface_mesh is built with vertices and faces in input order, so a face descriptor's index
// is the triangle index of the input and messages and ClosestPoint::triangle refer to it.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/obstacle.h"
#include "geometry/obstacle_checks.h"
#include "geometry/topology.h"

namespace bubbles::geometry {
namespace {

using obstacle_checks::check_degenerate;
using obstacle_checks::check_edges;
using obstacle_checks::check_indices_and_points;
using obstacle_checks::check_vertex_fans;
using obstacle_checks::fail;
using obstacle_checks::wall_edges;
using obstacle_checks::wall_triangles;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;
using Mesh = CGAL::Surface_mesh<Point>;
using FaceIndex = Mesh::Face_index;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K, CGAL::Default, Tree>;

Point to_point(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}

struct Foot {
  Vec3 point;
  ClosestFeature feature;
  int index;
};

/// Closest point of triangle abc to p and the feature it lies on (Ericson, Real-Time Collision
/// Detection, 5.1.5): the Voronoi region tests give the feature directly.
Foot closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, ClosestFeature::vertex, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, ClosestFeature::vertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    return {a + (d1 / (d1 - d3)) * ab, ClosestFeature::edge, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, ClosestFeature::vertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    return {a + (d2 / (d2 - d6)) * ac, ClosestFeature::edge, 2};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), ClosestFeature::edge, 1};
  }
  const double denom = 1.0 / (va + vb + vc);
  return {a + (vb * denom) * ab + (vc * denom) * ac, ClosestFeature::face, 0};
}

bool boxes_overlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  return (alo.array() <= bhi.array()).all() && (blo.array() <= ahi.array()).all();
}

}  // namespace

struct Obstacle::Impl {
  std::string name;
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  ObstacleBounds bounds;
  double volume = 0;
  bool reoriented = false;
  bool wall = false;
  std::vector<char> rim_vertex;  // walls: on an edge without a neighbour
  std::vector<Vec3> face_normal;
  std::vector<std::array<int, 3>> neighbour;  // across edge k
  std::vector<Vec3> vertex_normal;            // angle-weighted pseudo-normals
  struct Component {
    int vertex;  // any vertex of it
    Vec3 lo, hi;
  };
  std::vector<Component> components;
  Mesh mesh;
  Tree tree;  // refers to `mesh`; Impl lives on the heap and never moves
  std::unique_ptr<Side> side;

  void build_closed(const ObstacleOptions& options);
  void build_wall();

  bool inside(const Vec3& p) const {
    if (!wall) return (*side)(to_point(p)) != CGAL::ON_UNBOUNDED_SIDE;
    const ClosestPoint c = closest(p);
    const Tri& f = triangles[c.triangle];
    if (c.feature == ClosestFeature::face)  // exact, also where the distance underflows
      return CGAL::orientation(to_point(positions[f[0]]), to_point(positions[f[1]]),
                               to_point(positions[f[2]]), to_point(p)) != CGAL::POSITIVE;
    if (c.distance == 0) return true;
    switch (c.feature) {
      case ClosestFeature::face:
        break;
      case ClosestFeature::edge:
        if (neighbour[c.triangle][c.feature_index] < 0) return false;
        break;
      case ClosestFeature::vertex:
        if (rim_vertex[f[c.feature_index]]) return false;
        break;
    }
    return (p - c.point).dot(c.normal) <= 0;
  }

  ClosestPoint closest(const Vec3& p) const {
    const auto hit = tree.closest_point_and_primitive(to_point(p));
    const int t = static_cast<int>(hit.second.idx());
    const Tri& f = triangles[t];
    const Foot foot = closest_on_triangle(p, positions[f[0]], positions[f[1]], positions[f[2]]);
    ClosestPoint r;
    r.point = foot.point;
    r.triangle = t;
    r.feature = foot.feature;
    r.feature_index = foot.index;
    r.distance = (p - foot.point).norm();
    switch (foot.feature) {
      case ClosestFeature::face:
        r.normal = face_normal[t];
        break;
      case ClosestFeature::edge: {
        const int other = neighbour[t][foot.index];
        if (other < 0) {  // a wall's rim
          r.normal = face_normal[t];
          break;
        }
        const Vec3 sum = face_normal[t] + face_normal[other];
        // Opposite normals would mean a zero-angle fold, which validation excludes.
        r.normal = sum.norm() > 0 ? sum.normalized() : face_normal[t];
        break;
      }
      case ClosestFeature::vertex:
        r.normal = vertex_normal[f[foot.index]];
        break;
    }
    return r;
  }

  bool segment_hits(const Vec3& a, const Vec3& b) const {
    if (a == b) return wall ? tree.squared_distance(to_point(a)) == 0
                            : (*side)(to_point(a)) == CGAL::ON_BOUNDARY;
    return tree.do_intersect(Segment(to_point(a), to_point(b)));
  }
};

// A closed mesh: every check of obstacle.h, then the CGAL mesh in input order.
void Obstacle::Impl::build_closed(const ObstacleOptions& options) {
  Impl& m = *this;
  check_degenerate(m.name, m.positions, m.triangles);
  m.neighbour = check_edges(m.name, m.triangles);
  check_vertex_fans(m.name, m.triangles);

  // Orientation is global once the edges are consistent, so the sign of the volume decides it.
  m.volume = enclosed_volume(m.positions, m.triangles);
  if (m.volume < 0 && options.reorient) {
    for (Tri& f : m.triangles) std::swap(f[1], f[2]);
    m.volume = -m.volume;
    m.reoriented = true;
    m.neighbour = check_edges(m.name, m.triangles);  // edge k now names other corners
  }

  for (const Vec3& p : m.positions) m.mesh.add_vertex(to_point(p));
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Tri& f = m.triangles[t];
    using VI = Mesh::Vertex_index;
    const FaceIndex fi = m.mesh.add_face(VI(f[0]), VI(f[1]), VI(f[2]));
    // Cannot happen after the edge and fan checks; kept so a CGAL surprise is not silent.
    if (fi == Mesh::null_face() || static_cast<std::size_t>(fi.idx()) != t) {
      fail(m.name, "triangle " + std::to_string(t) + " could not be added to the mesh");
    }
  }

  if (options.check_self_intersection &&
      CGAL::Polygon_mesh_processing::does_self_intersect(m.mesh)) {
    std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(m.mesh, std::back_inserter(pairs));
    std::string what = "the surface self-intersects";
    if (!pairs.empty()) {
      auto [f, g] = pairs.front();
      if (g.idx() < f.idx()) std::swap(f, g);
      what = "triangle " + std::to_string(f.idx()) + " and triangle " + std::to_string(g.idx()) +
             " intersect: the surface self-intersects (" + std::to_string(pairs.size()) +
             " intersecting pairs)";
    }
    fail(m.name, what);
  }
  if (m.volume < 0) {
    std::ostringstream s;
    s << "the enclosed volume " << m.volume
      << " is negative: the triangles are oriented inward (flip them, or set "
         "ObstacleOptions::reorient)";
    fail(m.name, s.str());
  }
  if (!(m.volume > 0)) fail(m.name, "the enclosed volume is zero");

}

// A wall: the triangles with an area, as a soup (each triangle its own three CGAL vertices), so
// that seams, folds and flipped pairs of grid faces need no halfedge structure.
void Obstacle::Impl::build_wall() {
  wall = true;
  triangles = wall_triangles(name, positions, triangles);
  neighbour = wall_edges(triangles);
  rim_vertex.assign(positions.size(), 0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (neighbour[t][k] < 0) rim_vertex[triangles[t][k]] = rim_vertex[triangles[t][(k + 1) % 3]] = 1;
  using VI = Mesh::Vertex_index;
  for (const Tri& f : triangles) {
    const VI a = mesh.add_vertex(to_point(positions[f[0]]));
    const VI b = mesh.add_vertex(to_point(positions[f[1]]));
    const VI c = mesh.add_vertex(to_point(positions[f[2]]));
    mesh.add_face(a, b, c);
  }
}

Obstacle::Obstacle(std::string name, std::vector<Vec3> positions, std::vector<Tri> triangles,
                   const ObstacleOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.name = std::move(name);
  m.positions = std::move(positions);
  m.triangles = std::move(triangles);
  check_indices_and_points(m.name, m.positions, m.triangles);
  if (options.surface == ObstacleSurface::wall)
    m.build_wall();
  else
    m.build_closed(options);

  // Normals. A triangle that is not exactly collinear can still have a cross product that
  // rounds to zero; it has no usable normal, so it is rejected like a degenerate one.
  const std::size_t nt = m.triangles.size();
  m.face_normal.resize(nt);
  m.vertex_normal.assign(m.positions.size(), Vec3::Zero());
  for (std::size_t t = 0; t < nt; ++t) {
    const Tri& f = m.triangles[t];
    const Vec3 n =
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
    if (!(n.norm() > 0) || !n.allFinite()) {
      fail(m.name, "triangle " + std::to_string(t) + " is numerically degenerate (no normal)");
    }
    m.face_normal[t] = n.normalized();
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.positions[f[k]];
      const Vec3 e1 = m.positions[f[(k + 1) % 3]] - p, e2 = m.positions[f[(k + 2) % 3]] - p;
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      m.vertex_normal[f[k]] += angle * m.face_normal[t];
    }
  }
  for (Vec3& n : m.vertex_normal) {
    if (n.norm() > 0) n.normalize();
  }

  // Bounds and connected components (union-find over vertices), for intersects_hex.
  std::vector<int> parent(m.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<char> used(m.positions.size(), 0);
  for (const Tri& f : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      used[f[k]] = 1;
      parent[find(f[k])] = find(f[(k + 1) % 3]);
    }
  }
  std::vector<int> component_of(m.positions.size(), -1);
  bool first = true;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (!used[v]) continue;
    const Vec3& p = m.positions[v];
    if (first) m.bounds = {p, p};
    first = false;
    m.bounds.lo = m.bounds.lo.cwiseMin(p);
    m.bounds.hi = m.bounds.hi.cwiseMax(p);
    const int root = find(static_cast<int>(v));
    if (component_of[root] < 0) {
      component_of[root] = static_cast<int>(m.components.size());
      m.components.push_back({static_cast<int>(v), p, p});
    }
    Impl::Component& c = m.components[component_of[root]];
    c.lo = c.lo.cwiseMin(p);
    c.hi = c.hi.cwiseMax(p);
  }

  // Built eagerly so that concurrent const queries never trigger a lazy (locked) build.
  m.tree.rebuild(faces(m.mesh).first, faces(m.mesh).second, m.mesh);
  m.tree.accelerate_distance_queries();
  if (!m.wall) m.side = std::make_unique<Side>(m.tree);
}

Obstacle::~Obstacle() = default;
Obstacle::Obstacle(Obstacle&&) noexcept = default;
Obstacle& Obstacle::operator=(Obstacle&&) noexcept = default;

const std::string& Obstacle::name() const {
  return impl_->name;
}
const std::vector<Vec3>& Obstacle::positions() const {
  return impl_->positions;
}
const std::vector<Tri>& Obstacle::triangles() const {
  return impl_->triangles;
}
ObstacleBounds Obstacle::bounds() const {
  return impl_->bounds;
}
double Obstacle::volume() const {
  return impl_->volume;
}
bool Obstacle::reoriented() const {
  return impl_->reoriented;
}
bool Obstacle::is_wall() const {
  return impl_->wall;
}

bool Obstacle::inside(const Vec3& p) const {
  return impl_->inside(p);
}
void Obstacle::inside(const Vec3* p, std::size_t n, std::uint8_t* out) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = impl_->inside(p[i]) ? 1 : 0;
}

double Obstacle::distance(const Vec3& p) const {
  return std::sqrt(impl_->tree.squared_distance(to_point(p)));
}
void Obstacle::distance(const Vec3* p, std::size_t n, double* out) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = distance(p[i]);
}

double Obstacle::signed_distance(const Vec3& p) const {
  const double d = distance(p);
  if (d == 0) return 0;
  return impl_->inside(p) ? -d : d;
}
void Obstacle::signed_distance(const Vec3* p, std::size_t n, double* out) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = signed_distance(p[i]);
}

ClosestPoint Obstacle::closest(const Vec3& p) const {
  return impl_->closest(p);
}
void Obstacle::closest(const Vec3* p, std::size_t n, ClosestPoint* out) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = impl_->closest(p[i]);
}

bool Obstacle::segment_hits(const Vec3& a, const Vec3& b) const {
  return impl_->segment_hits(a, b);
}

bool Obstacle::intersects_hex(const std::array<Vec3, 8>& corners) const {
  const Impl& m = *impl_;
  Vec3 cp[kControlVertices];
  control_positions(corners, cp);
  Vec3 lo = cp[0], hi = cp[0];
  for (const Vec3& p : cp) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!boxes_overlap(lo, hi, m.bounds.lo, m.bounds.hi)) return false;

  // 1. Do the surfaces touch or cross? Exact triangle-triangle tests through the tree.
  const std::vector<Tri>& control = surface_topology(0).levels[0].triangles;
  for (const Tri& f : control) {
    const Point a = to_point(cp[f[0]]), b = to_point(cp[f[1]]), c = to_point(cp[f[2]]);
    const Triangle tri(a, b, c);
    if (!tri.is_degenerate()) {
      if (m.tree.do_intersect(tri)) return true;
      continue;
    }
    // A degenerate triangle is the union of its edges (or a point).
    for (int k = 0; k < 3; ++k) {
      if (m.segment_hits(cp[f[k]], cp[f[(k + 1) % 3]])) return true;
    }
  }
  // 2. Disjoint surfaces: each is wholly inside or wholly outside the other solid, so one
  //    point of each decides. The cell inside the obstacle (a wall has no inside to hold it):
  if (!m.wall && m.inside(corners[0])) return true;
  // 3. A component of the obstacle inside the cell (only possible within the cell's box).
  Mesh cell;
  bool built = false;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, K>> cell_side;
  for (const Impl::Component& c : m.components) {
    if (!((lo.array() <= c.lo.array()).all() && (c.hi.array() <= hi.array()).all())) continue;
    if (!built) {
      for (const Vec3& p : cp) cell.add_vertex(to_point(p));
      for (const Tri& f : control) {
        using VI = Mesh::Vertex_index;
        cell.add_face(VI(f[0]), VI(f[1]), VI(f[2]));
      }
      cell_side = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, K>>(cell);
      built = true;
    }
    if ((*cell_side)(to_point(m.positions[c.vertex])) != CGAL::ON_UNBOUNDED_SIDE) return true;
  }
  return false;
}

}  // namespace bubbles::geometry
