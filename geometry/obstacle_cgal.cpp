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
#include "geometry/topology.h"

namespace bubbles::geometry {
namespace {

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

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw InvalidInput("obstacle '" + name + "': " + what);
}

std::string edge_text(int a, int b) {
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

void check_indices_and_points(const std::string& name, const std::vector<Vec3>& pos,
                              const std::vector<Tri>& tris) {
  if (tris.empty()) fail(name, "the mesh has no triangles");
  const int nv = static_cast<int>(pos.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = tris[t][k];
      if (v < 0 || v >= nv) {
        fail(name, "triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                       " out of range (" + std::to_string(nv) + " vertices)");
      }
      if (!pos[v].allFinite()) {
        fail(name, "vertex " + std::to_string(v) + " (of triangle " + std::to_string(t) +
                       ") has a non-finite coordinate");
      }
    }
  }
}

void check_degenerate(const std::string& name, const std::vector<Vec3>& pos,
                      const std::vector<Tri>& tris) {
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& f = tris[t];
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) {
      fail(name, "triangle " + std::to_string(t) +
                     " is degenerate (a repeated vertex: " + std::to_string(f[0]) + ", " +
                     std::to_string(f[1]) + ", " + std::to_string(f[2]) + ")");
    }
    // Exact: a zero-area triangle has no normal and breaks the side and split tests.
    if (CGAL::collinear(to_point(pos[f[0]]), to_point(pos[f[1]]), to_point(pos[f[2]]))) {
      fail(name, "triangle " + std::to_string(t) + " is degenerate (its vertices " +
                     std::to_string(f[0]) + ", " + std::to_string(f[1]) + ", " +
                     std::to_string(f[2]) + " are collinear)");
    }
  }
}

/// Checks that every edge is used by exactly two triangles traversing it in opposite
/// directions, and returns for each triangle the neighbour across edge k = (corner k, k+1).
std::vector<std::array<int, 3>> check_edges(const std::string& name, const std::vector<Tri>& tris) {
  struct Half {
    int lo, hi, tri, k;
    bool forward;  // traversed from lo to hi
  };
  std::vector<Half> halves;
  halves.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      halves.push_back({std::min(a, b), std::max(a, b), static_cast<int>(t), k, a < b});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.tri < y.tri;
  });
  std::vector<std::array<int, 3>> neighbour(tris.size(), {-1, -1, -1});
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
    const Half& h = halves[i];
    const std::size_t count = j - i;
    if (count == 1) {
      fail(name, edge_text(h.lo, h.hi) + " of triangle " + std::to_string(h.tri) +
                     " is a boundary edge (no other triangle uses it): the mesh is not closed");
    }
    if (count > 2) {
      std::string list;
      for (std::size_t m = i; m < j; ++m) {
        list += (m > i ? ", " : "") + std::to_string(halves[m].tri);
      }
      fail(name, edge_text(h.lo, h.hi) + " is shared by " + std::to_string(count) + " triangles (" +
                     list + "): non-manifold edge");
    }
    const Half& g = halves[i + 1];
    if (h.forward == g.forward) {
      const int from = h.forward ? h.lo : h.hi, to = h.forward ? h.hi : h.lo;
      fail(name, "triangle " + std::to_string(h.tri) + " and triangle " + std::to_string(g.tri) +
                     " both traverse " + edge_text(from, to) + " from " + std::to_string(from) +
                     " to " + std::to_string(to) +
                     ": inconsistent orientation (one of them is flipped)");
    }
    neighbour[h.tri][h.k] = g.tri;
    neighbour[g.tri][g.k] = h.tri;
    i = j;
  }
  return neighbour;
}

/// With every edge manifold and consistently oriented, a vertex is manifold when its triangles
/// form a single fan: the map "next neighbour around v" is one cycle.
void check_vertex_fans(const std::string& name, const std::vector<Tri>& tris) {
  struct Corner {
    int v, a, b;  // triangle (v, a, b), rotated so that v comes first
  };
  std::vector<Corner> corners;
  corners.reserve(3 * tris.size());
  for (const Tri& f : tris) {
    for (int k = 0; k < 3; ++k) corners.push_back({f[k], f[(k + 1) % 3], f[(k + 2) % 3]});
  }
  auto less = [](const Corner& x, const Corner& y) { return x.v != y.v ? x.v < y.v : x.a < y.a; };
  std::sort(corners.begin(), corners.end(), less);
  std::vector<char> seen(corners.size(), 0);
  for (std::size_t s = 0; s < corners.size();) {
    std::size_t e = s;
    while (e < corners.size() && corners[e].v == corners[s].v) ++e;
    int fans = 0;
    for (std::size_t i = s; i < e; ++i) {
      if (seen[i]) continue;
      ++fans;
      std::size_t j = i;
      do {
        seen[j] = 1;
        const Corner key{corners[j].v, corners[j].b, 0};
        j = static_cast<std::size_t>(
            std::lower_bound(corners.begin() + s, corners.begin() + e, key, less) -
            corners.begin());
      } while (j != i && j < e && !seen[j]);
    }
    if (fans > 1) {
      fail(name, "vertex " + std::to_string(corners[s].v) +
                     " is non-manifold: its triangles form " + std::to_string(fans) +
                     " separate fans (the surface is pinched there)");
    }
    s = e;
  }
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

  bool inside(const Vec3& p) const { return (*side)(to_point(p)) != CGAL::ON_UNBOUNDED_SIDE; }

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
        const Vec3 sum = face_normal[t] + face_normal[neighbour[t][foot.index]];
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
    if (a == b) return (*side)(to_point(a)) == CGAL::ON_BOUNDARY;
    return tree.do_intersect(Segment(to_point(a), to_point(b)));
  }
};

Obstacle::Obstacle(std::string name, std::vector<Vec3> positions, std::vector<Tri> triangles,
                   const ObstacleOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.name = std::move(name);
  m.positions = std::move(positions);
  m.triangles = std::move(triangles);
  check_indices_and_points(m.name, m.positions, m.triangles);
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
  m.side = std::make_unique<Side>(m.tree);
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
  //    point of each decides. The cell inside the obstacle:
  if (m.inside(corners[0])) return true;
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
