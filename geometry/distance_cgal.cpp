// Hausdorff distance between two triangle surfaces (metrics.h), with CGAL AABB trees.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"

namespace bubbles::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using TriangleList = std::vector<Triangle>;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleList::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point to_point(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}

void check_surface(const std::vector<Vec3>& pos, const std::vector<Tri>& tris, const char* name) {
  if (tris.empty()) {
    throw InvalidInput(std::string("hausdorff_distance: surface ") + name + " has no triangles");
  }
  const int nv = static_cast<int>(pos.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (tris[t][k] < 0 || tris[t][k] >= nv) {
        throw InvalidInput(std::string("hausdorff_distance: surface ") + name + " triangle " +
                           std::to_string(t) + " has vertex index " + std::to_string(tris[t][k]) +
                           " out of range (" + std::to_string(nv) + " vertices)");
      }
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (!pos[v].allFinite()) {
      throw InvalidInput(std::string("hausdorff_distance: surface ") + name + " vertex " +
                         std::to_string(v) + " has a non-finite coordinate");
    }
  }
}

/// Non-degenerate triangles of a surface (a degenerate triangle adds no point that its
/// segments, edges of its neighbours, do not already cover; CGAL's point-triangle distance
/// expects proper triangles). Falls back to all triangles if every one is degenerate.
TriangleList triangle_list(const std::vector<Vec3>& pos, const std::vector<Tri>& tris) {
  TriangleList out;
  out.reserve(tris.size());
  for (const Tri& t : tris) {
    const Triangle tri(to_point(pos[t[0]]), to_point(pos[t[1]]), to_point(pos[t[2]]));
    if (!tri.is_degenerate()) out.push_back(tri);
  }
  if (out.empty()) {
    for (const Tri& t : tris) {
      out.emplace_back(to_point(pos[t[0]]), to_point(pos[t[1]]), to_point(pos[t[2]]));
    }
  }
  return out;
}

/// Largest squared distance from the samples of surface (pos, tris) to `tree`: every vertex
/// used by a triangle, every triangle centroid and every edge midpoint.
double max_squared_distance(const std::vector<Vec3>& pos, const std::vector<Tri>& tris,
                            const Tree& tree) {
  double worst = 0;
  auto sample = [&](const Vec3& p) { worst = std::max(worst, tree.squared_distance(to_point(p))); };
  std::vector<char> used(pos.size(), 0);
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * tris.size());
  for (const Tri& t : tris) {
    for (int k = 0; k < 3; ++k) {
      used[t[k]] = 1;
      const int a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
    sample((pos[t[0]] + pos[t[1]] + pos[t[2]]) / 3.0);
  }
  for (std::size_t v = 0; v < pos.size(); ++v) {
    if (used[v]) sample(pos[v]);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) sample(0.5 * (pos[a] + pos[b]));
  return worst;
}

}  // namespace

double hausdorff_distance(const std::vector<Vec3>& pos_a, const std::vector<Tri>& tri_a,
                          const std::vector<Vec3>& pos_b, const std::vector<Tri>& tri_b) {
  check_surface(pos_a, tri_a, "a");
  check_surface(pos_b, tri_b, "b");
  const TriangleList list_a = triangle_list(pos_a, tri_a);
  const TriangleList list_b = triangle_list(pos_b, tri_b);
  Tree tree_a(list_a.begin(), list_a.end());
  Tree tree_b(list_b.begin(), list_b.end());
  tree_a.accelerate_distance_queries();
  tree_b.accelerate_distance_queries();
  const double ab = max_squared_distance(pos_a, tri_a, tree_b);
  const double ba = max_squared_distance(pos_b, tri_b, tree_a);
  return std::sqrt(std::max(ab, ba));
}

}  // namespace bubbles::geometry
