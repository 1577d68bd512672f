// The validation of an obstacle's triangles (geometry/obstacle_checks.h).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/obstacle_checks.h"

namespace bubbles::geometry::obstacle_checks {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_3 to_point(const Vec3& v) {
  return K::Point_3(v.x(), v.y(), v.z());
}

std::string edge_text(int a, int b) {
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

}  // namespace

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw InvalidInput("obstacle '" + name + "': " + what);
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

/// Walls: the triangles that have an area (exactly, and a normal in floating point), in order.
std::vector<Tri> wall_triangles(const std::string& name, const std::vector<Vec3>& pos,
                                const std::vector<Tri>& tris) {
  std::vector<Tri> kept;
  kept.reserve(tris.size());
  for (const Tri& f : tris) {
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;
    if (CGAL::collinear(to_point(pos[f[0]]), to_point(pos[f[1]]), to_point(pos[f[2]]))) continue;
    const Vec3 n = (pos[f[1]] - pos[f[0]]).cross(pos[f[2]] - pos[f[0]]);
    if (!(n.norm() > 0) || !n.allFinite()) continue;
    kept.push_back(f);
  }
  if (kept.empty()) fail(name, "no triangle of the wall has an area");
  return kept;
}

/// Walls: the neighbour across each edge where exactly two triangles traverse it in opposite
/// directions; -1 elsewhere (the rim, a fold of three or more, or a flipped pair).
std::vector<std::array<int, 3>> wall_edges(const std::vector<Tri>& tris) {
  struct Half {
    int lo, hi, tri, k;
    bool forward;
  };
  std::vector<Half> halves;
  halves.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      halves.push_back({std::min(a, b), std::max(a, b), static_cast<int>(t), k, a < b});
    }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.tri < y.tri;
  });
  std::vector<std::array<int, 3>> neighbour(tris.size(), {-1, -1, -1});
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
    if (j - i == 2 && halves[i].forward != halves[i + 1].forward) {
      neighbour[halves[i].tri][halves[i].k] = halves[i + 1].tri;
      neighbour[halves[i + 1].tri][halves[i + 1].k] = halves[i].tri;
    }
    i = j;
  }
  return neighbour;
}

}  // namespace bubbles::geometry::obstacle_checks
