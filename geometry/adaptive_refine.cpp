// Adaptive subdivision of a bubble surface (geometry/adaptive_refine.h; docs/fairing.md,
// "Adaptive subdivision"): red-green refinement of the faired uniform surface where it bends,
// then the radial smoothing of geometry/radial_pass.cpp on the refined mesh.
//
// Why the guarantees survive: every triangle of the uniform surface lies in one control
// triangle's cone (c, T), a convex tetrahedron. A new vertex is the midpoint of an edge whose two
// ends lie in the cones of both its triangles, so it lies in them too: in (c, T) when both
// triangles lie in T's patch, on the cone (c, a, b) of the control edge two patches share when
// the edge runs along their border. Children of a triangle lie in its patch, so the refined
// surface is inside the bounding volume. A midpoint child of a triangle has a quarter (red) or a
// half (green) of its parent's determinant about c, so every triangle still faces away from c,
// and the radial smoothing keeps that (docs/fairing.md, item 5 of the containment section).
#include "geometry/adaptive_refine.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include "geometry/exceptions.h"
#include "geometry/radial_pass.h"

namespace bubbles::geometry {
namespace internal {

struct AdaptiveScratch {
  // The refined mesh: positions, home cone of each vertex, triangles, the control triangle each
  // lies in and texture coordinates per corner; the next round's triangles are built beside.
  std::vector<Vec3> pos;
  std::vector<int> cone;
  std::vector<Tri> tris, next_tris;
  std::vector<int> patch, next_patch;
  std::vector<std::array<Vec2, 3>> uv, next_uv;
  // Edges of the current mesh: sorted half-edges, edge ends, triangles, side -> edge.
  std::vector<std::array<int, 4>> half;  // (low, high, triangle, side)
  std::vector<int> bucket;               // half-edges by low end: offsets per vertex
  std::vector<std::array<int, 2>> edges, edge_tris;
  std::vector<int> side_edge;  // 3 t + k: the edge of side k (corners k, k + 1) of triangle t
  // Per edge, the cosine of its neighbour angle: the rounds order and threshold edges by it and
  // take the arccosine of the smallest only (an arccosine an edge was 6% of the default bubble).
  std::vector<double> cosine;
  // Per triangle, its area vector and that vector's length (triangle_areas), so that an edge's
  // cosine does not compute each of its triangles again for each of their three edges.
  std::vector<Vec3> area;
  std::vector<double> area_length;
  std::vector<int> candidates, midpoint;
  std::vector<std::uint8_t> red, split;
  // The radial smoothing's view of the refined mesh.
  SurfaceTopology topo;
  DepthPlan plan;
  std::vector<int> valence, fill;
};

namespace {

// Control edge shared by two control triangles (-1 if they share none), built once.
struct SharedEdges {
  std::array<std::array<std::int8_t, kControlTriangles>, kControlTriangles> edge{};
};
const SharedEdges& shared_edges() {
  static const SharedEdges table = [] {
    SharedEdges t;
    for (auto& row : t.edge) row.fill(-1);
    const TopologyLevel& l0 = surface_topology(0).levels[0];
    for (int e = 0; e < kControlEdges; ++e) {
      int two[2], found = 0;
      for (int f = 0; f < kControlTriangles && found < 2; ++f) {
        const Tri& tri = l0.triangles[f];
        for (int k = 0; k < 3; ++k) {
          const int u = tri[k], v = tri[(k + 1) % 3];
          if ((u == l0.edges[e][0] && v == l0.edges[e][1]) ||
              (u == l0.edges[e][1] && v == l0.edges[e][0])) {
            two[found++] = f;
          }
        }
      }
      t.edge[two[0]][two[1]] = t.edge[two[1]][two[0]] = static_cast<std::int8_t>(e);
    }
    return t;
  }();
  return table;
}

double degrees(double cosine) {
  return std::acos(cosine) * (180.0 / M_PI);
}

// The edges of the closed mesh s.tris (every edge has exactly two triangles), their triangles and,
// with `cosines`, the cosine of the angle between those triangles' normals.
void build_edges(AdaptiveScratch& s, bool cosines) {
  const int nt = static_cast<int>(s.tris.size());
  const int nv = static_cast<int>(s.pos.size());
  // Sorted by (low, high, triangle, side): a counting sort by the low end keeps the triangle
  // order within a vertex, and an insertion sort by the high end among its few half-edges
  // (about the valence) is stable. Linear, where std::sort of the 3 T half-edges was a quarter
  // of the refinement's time (docs/adaptive-subdivision.md, "The default").
  s.bucket.assign(nv + 1, 0);
  for (const Tri& t : s.tris) {
    for (int k = 0; k < 3; ++k) ++s.bucket[std::min(t[k], t[(k + 1) % 3]) + 1];
  }
  for (int v = 0; v < nv; ++v) s.bucket[v + 1] += s.bucket[v];
  s.half.resize(3 * nt);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = s.tris[t][k], b = s.tris[t][(k + 1) % 3];
      const int lo = std::min(a, b);
      s.half[s.bucket[lo]++] = {lo, std::max(a, b), t, k};
    }
  }
  // s.bucket[v] is now the end of vertex v's run, which starts at s.bucket[v - 1] (0 for v = 0).
  for (int v = 0, begin = 0; v < nv; begin = s.bucket[v++]) {
    for (int i = begin + 1; i < s.bucket[v]; ++i) {
      const std::array<int, 4> h = s.half[i];
      int j = i;
      for (; j > begin && s.half[j - 1][1] > h[1]; --j) s.half[j] = s.half[j - 1];
      s.half[j] = h;
    }
  }
  const int ne = 3 * nt / 2;
  s.edges.resize(ne);
  s.edge_tris.resize(ne);
  s.side_edge.resize(3 * nt);
  s.cosine.resize(cosines ? ne : 0);
  if (cosines) triangle_areas(s.pos, s.tris, s.area, s.area_length);
  for (int e = 0; e < ne; ++e) {
    const auto& h0 = s.half[2 * e];
    const auto& h1 = s.half[2 * e + 1];
    s.edges[e] = {h0[0], h0[1]};
    s.edge_tris[e] = {h0[2], h1[2]};
    s.side_edge[3 * h0[2] + h0[3]] = e;
    s.side_edge[3 * h1[2] + h1[3]] = e;
    if (cosines) {
      s.cosine[e] = area_cosine(s.area, s.area_length, h0[2], h1[2]);
    }
  }
}

// Red-green closure of the red triangles: a triangle with two or three split sides becomes red.
// Marks split edges (a side of a red triangle) and returns the triangle count after the split.
int close_red(AdaptiveScratch& s) {
  const int nt = static_cast<int>(s.tris.size());
  const int ne = static_cast<int>(s.edges.size());
  s.split.assign(ne, 0);
  for (int t = 0; t < nt; ++t) {
    if (!s.red[t]) continue;
    for (int k = 0; k < 3; ++k) s.split[s.side_edge[3 * t + k]] = 1;
  }
  for (bool again = true; again;) {
    again = false;
    for (int t = 0; t < nt; ++t) {
      if (s.red[t]) continue;
      const int n = s.split[s.side_edge[3 * t]] + s.split[s.side_edge[3 * t + 1]] +
                    s.split[s.side_edge[3 * t + 2]];
      if (n >= 2) {
        s.red[t] = 1;
        for (int k = 0; k < 3; ++k) s.split[s.side_edge[3 * t + k]] = 1;
        again = true;
      }
    }
  }
  int count = 0;
  for (int t = 0; t < nt; ++t) {
    if (s.red[t]) {
      count += 4;
    } else {
      const bool one = s.split[s.side_edge[3 * t]] || s.split[s.side_edge[3 * t + 1]] ||
                       s.split[s.side_edge[3 * t + 2]];
      count += one ? 2 : 1;
    }
  }
  return count;
}

// The largest neighbour angle of the refined surface `out`, whose edges and their triangles
// radial_view put in s.topo and s.plan.
double refined_largest_angle(AdaptiveScratch& s, const Surface& out) {
  return degrees(smallest_neighbour_cosine(out.positions, out.triangles, s.plan.edge_triangles,
                                           s.area, s.area_length));
}

// Marks red the two triangles of each of the first k candidate edges, then closes; returns the
// triangle count after the split.
int mark(AdaptiveScratch& s, int k) {
  s.red.assign(s.tris.size(), 0);
  for (int i = 0; i < k; ++i) {
    const auto& two = s.edge_tris[s.candidates[i]];
    s.red[two[0]] = s.red[two[1]] = 1;
  }
  return close_red(s);
}

// One round: the edges bending above the threshold, worst first, as many as the budget allows.
// False when none is refined. `largest` gets the largest angle of the mesh before the round.
bool refine_round(const AdaptiveOptions& a, int budget, AdaptiveScratch& s, double& largest) {
  build_edges(s, true);
  s.candidates.clear();
  const double cos_threshold = std::cos(a.angle_threshold_deg * (M_PI / 180.0));
  double smallest = 1;
  for (int e = 0; e < static_cast<int>(s.edges.size()); ++e) {
    smallest = std::min(smallest, s.cosine[e]);
    if (s.cosine[e] < cos_threshold) s.candidates.push_back(e);
  }
  largest = degrees(smallest);
  if (s.candidates.empty()) return false;
  // Worst first, ties by edge index, the order stable_sort kept; std::sort needs no buffer
  // (stable_sort allocates one, and this runs per bubble per step).
  std::sort(s.candidates.begin(), s.candidates.end(), [&](int x, int y) {
    return s.cosine[x] < s.cosine[y] || (s.cosine[x] == s.cosine[y] && x < y);
  });
  // The count grows with k: the largest k within the budget, by bisection.
  int lo = 0, hi = static_cast<int>(s.candidates.size());
  if (mark(s, hi) > budget) {
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (mark(s, mid) <= budget ? lo : hi) = mid;
    }
    if (lo == 0) return false;
    mark(s, lo);
  }
  // New vertices at the midpoints of the split edges, homed as the file's header says.
  const SharedEdges& shared = shared_edges();
  const int ne = static_cast<int>(s.edges.size());
  s.midpoint.assign(ne, -1);
  for (int e = 0; e < ne; ++e) {
    if (!s.split[e]) continue;
    const int p0 = s.patch[s.edge_tris[e][0]], p1 = s.patch[s.edge_tris[e][1]];
    const int cone = p0 == p1 ? cone_index(HomeKind::triangle, p0)
                              : cone_index(HomeKind::edge, shared.edge[p0][p1]);
    s.midpoint[e] = static_cast<int>(s.pos.size());
    s.pos.push_back(0.5 * (s.pos[s.edges[e][0]] + s.pos[s.edges[e][1]]));
    s.cone.push_back(cone);
  }
  s.next_tris.clear();
  s.next_patch.clear();
  s.next_uv.clear();
  const auto emit = [&](const Tri& t, int patch, const std::array<Vec2, 3>& uv) {
    s.next_tris.push_back(t);
    s.next_patch.push_back(patch);
    s.next_uv.push_back(uv);
  };
  for (int t = 0; t < static_cast<int>(s.tris.size()); ++t) {
    const Tri& q = s.tris[t];
    const auto& uv = s.uv[t];
    const int m[3] = {s.midpoint[s.side_edge[3 * t]], s.midpoint[s.side_edge[3 * t + 1]],
                      s.midpoint[s.side_edge[3 * t + 2]]};
    const Vec2 um[3] = {0.5 * (uv[0] + uv[1]), 0.5 * (uv[1] + uv[2]), 0.5 * (uv[2] + uv[0])};
    if (s.red[t]) {
      // The child order of the uniform split (geometry/topology.h).
      emit({q[0], m[0], m[2]}, s.patch[t], {uv[0], um[0], um[2]});
      emit({m[0], q[1], m[1]}, s.patch[t], {um[0], uv[1], um[1]});
      emit({m[2], m[1], q[2]}, s.patch[t], {um[2], um[1], uv[2]});
      emit({m[1], m[2], m[0]}, s.patch[t], {um[1], um[2], um[0]});
      continue;
    }
    int k = 0;
    while (k < 3 && m[k] < 0) ++k;
    if (k == 3) {
      emit(q, s.patch[t], uv);
      continue;
    }
    // Green: bisect side k (corners k, k + 1) towards the opposite corner.
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    std::array<Vec2, 3> a0, a1;
    Tri t0, t1;
    t0[k] = q[k], t0[k1] = m[k], t0[k2] = q[k2];
    t1[k] = m[k], t1[k1] = q[k1], t1[k2] = q[k2];
    a0[k] = uv[k], a0[k1] = um[k], a0[k2] = uv[k2];
    a1[k] = um[k], a1[k1] = uv[k1], a1[k2] = uv[k2];
    emit(t0, s.patch[t], a0);
    emit(t1, s.patch[t], a1);
  }
  s.tris.swap(s.next_tris);
  s.patch.swap(s.next_patch);
  s.uv.swap(s.next_uv);
  return true;
}

// The radial smoothing's view of the refined mesh: a one-level topology and the index tables of
// DepthPlan (fairing_pass.h) that radial_smoothing reads.
void radial_view(AdaptiveScratch& s) {
  build_edges(s, false);
  const int n = static_cast<int>(s.pos.size());
  const int nt = static_cast<int>(s.tris.size());
  const int ne = static_cast<int>(s.edges.size());
  s.topo.depth = 0;
  s.topo.levels.resize(1);
  TopologyLevel& L = s.topo.levels[0];
  L.n_vertices = n;
  L.triangles = s.tris;   // radial_smoothing reads its size; s.tris goes to the Surface
  L.edges.swap(s.edges);  // s's tables are rebuilt from scratch by the next bubble's rounds
  L.ring_offsets.assign(n + 1, 0);
  for (const auto& e : L.edges) {
    ++L.ring_offsets[e[0] + 1];
    ++L.ring_offsets[e[1] + 1];
  }
  for (int v = 0; v < n; ++v) L.ring_offsets[v + 1] += L.ring_offsets[v];
  L.ring.resize(2 * ne);
  s.fill.assign(L.ring_offsets.begin(), L.ring_offsets.end() - 1);
  for (const auto& e : L.edges) {
    L.ring[s.fill[e[0]]++] = e[1];
    L.ring[s.fill[e[1]]++] = e[0];
  }
  DepthPlan& p = s.plan;
  p.cone.swap(s.cone);
  p.edge_triangles.swap(s.edge_tris);
  p.tri_corner.resize(3 * nt);
  p.tri_side_edge.resize(3 * nt);
  p.tri_side_nbr.resize(3 * nt);
  s.valence.assign(n, 0);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int e = s.side_edge[3 * t + k];
      p.tri_corner[k * nt + t] = s.tris[t][k];
      p.tri_side_edge[k * nt + t] = e;
      const auto& two = p.edge_triangles[e];
      p.tri_side_nbr[k * nt + t] = two[0] == t ? two[1] : two[0];
      ++s.valence[s.tris[t][k]];
    }
  }
  const int stride = *std::max_element(s.valence.begin(), s.valence.end());
  p.corner_stride = stride;
  p.vertex_corners.assign(static_cast<std::size_t>(stride) * n, 3 * nt);
  s.fill.assign(n, 0);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = s.tris[t][k];
      p.vertex_corners[v * stride + s.fill[v]++] = k * nt + t;
    }
  }
}

}  // namespace

void validate_adaptive(const SurfaceOptions& o) {
  const AdaptiveOptions& a = o.adaptive;
  if (!a.enabled) return;
  if (a.max_triangles != 0 &&
      (a.max_triangles < triangle_count(o.depth) || a.max_triangles > triangle_count(kMaxDepth))) {
    throw InvalidInput("adaptive max_triangles " + std::to_string(a.max_triangles) +
                       " is neither 0 (twice the uniform count) nor in " +
                       std::to_string(triangle_count(o.depth)) + ".." +
                       std::to_string(triangle_count(kMaxDepth)) + " (the uniform count of depth " +
                       std::to_string(o.depth) + " up to that of depth " +
                       std::to_string(kMaxDepth) + ")");
  }
  if (!(a.angle_threshold_deg >= 0 && a.angle_threshold_deg < 180)) {
    throw InvalidInput("adaptive angle_threshold_deg " + std::to_string(a.angle_threshold_deg) +
                       " must lie in [0, 180)");
  }
  if (a.rounds < 1 || a.rounds > 8) {
    throw InvalidInput("adaptive rounds " + std::to_string(a.rounds) + " is out of range 1..8");
  }
  if (a.radial_iterations < 0 || a.radial_iterations > 10000) {
    throw InvalidInput("adaptive radial_iterations " + std::to_string(a.radial_iterations) +
                       " is out of range 0..10000");
  }
}

namespace {

// A closed triangulated sphere of T triangles has T / 2 + 2 vertices and 3 T / 2 edges.
std::size_t vertices_for(int triangles) {
  return static_cast<std::size_t>(triangles) / 2 + 2;
}

// Reserves every table of the workspace that grows with the refined mesh for `budget`
// triangles. Growing a table to a new largest bubble would otherwise allocate now and then in
// steady steps (the hot path); a reserve that is already met costs nothing. Swapped tables are
// reserved on both sides (the surface's own tables: reserve_surface).
void reserve_for_budget(int budget, AdaptiveScratch& s, SurfaceWorkspace& w) {
  const std::size_t t = budget, v = vertices_for(budget), e = 3 * t / 2;
  s.pos.reserve(v);
  for (auto* p : {&s.cone, &s.plan.cone, &s.valence, &s.fill}) p->reserve(v + 1);
  for (auto* p : {&s.tris, &s.next_tris}) p->reserve(t);
  for (auto* p : {&s.patch, &s.next_patch}) p->reserve(t);
  for (auto* p : {&s.uv, &s.next_uv}) p->reserve(t);
  s.red.reserve(t);
  s.half.reserve(3 * t);
  s.bucket.reserve(v + 1);
  s.side_edge.reserve(3 * t);
  s.topo.levels.resize(1);
  TopologyLevel& L = s.topo.levels[0];
  L.triangles.reserve(t);
  L.ring_offsets.reserve(v + 1);
  L.ring.reserve(2 * e);
  for (auto* p : {&s.edges, &L.edges}) p->reserve(e);
  for (auto* p : {&s.edge_tris, &s.plan.edge_triangles}) p->reserve(e);
  s.cosine.reserve(e);
  s.area.reserve(t);
  s.area_length.reserve(t);
  for (auto* p : {&s.candidates, &s.midpoint}) p->reserve(e);
  s.split.reserve(e);
  for (auto* p : {&s.plan.tri_corner, &s.plan.tri_side_edge, &s.plan.tri_side_nbr}) {
    p->reserve(3 * t);
  }
  // Its size is the largest valence times the vertices. Red-green closure raises valences (a
  // green bisection adds an edge at the opposite corner): 14 is seen on thin cells in a run
  // (HotPath.SteadyAdaptiveStepsAllocateNothing), so room for 24; a higher one grows it once.
  s.plan.vertex_corners.reserve(24 * v);
  reserve_radial(w, static_cast<int>(v), budget, static_cast<int>(e));
}

// The surface's own tables, reserved only once it is refined: a bubble that stays uniform keeps
// its uniform-sized positions and no triangles of its own. Its positions are swapped with the
// scratch's, so both end up reserved.
void reserve_surface(int budget, Surface& out) {
  out.positions.reserve(vertices_for(budget));
  out.triangles.reserve(budget);
  out.tex_coords.reserve(budget);
}

}  // namespace

void refine_adaptively(const SurfaceTopology& topo, const Frame& frame, double det_floor,
                       double volume_weight, double uniform_smallest_cosine,
                       const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  if (!w.adaptive) w.adaptive = std::make_shared<AdaptiveScratch>();
  AdaptiveScratch& s = *w.adaptive;
  const int budget =
      o.adaptive.max_triangles > 0 ? o.adaptive.max_triangles : 2 * triangle_count(topo.depth);
  reserve_for_budget(budget, s, w);  // before any early return: the hot path allocates once
  // Known not to bend above the threshold: the first round, which computes the same cosines
  // (smallest_neighbour_cosine's), would find no edge below its threshold's to split.
  if (uniform_smallest_cosine >= std::cos(o.adaptive.angle_threshold_deg * (M_PI / 180.0))) {
    return;
  }
  const TopologyLevel& F = topo.finest();
  s.pos.assign(out.positions.begin(), out.positions.end());
  s.cone.resize(F.n_vertices);
  for (int v = 0; v < F.n_vertices; ++v) {
    s.cone[v] = cone_index(topo.vertices[v].home_kind, topo.vertices[v].home);
  }
  s.tris = F.triangles;
  s.patch = F.control_triangle;
  s.uv = F.tex_coords;
  bool refined = false;
  double uniform_largest = 0, largest = 0;
  for (int round = 0; round < o.adaptive.rounds; ++round) {
    if (!refine_round(o.adaptive, budget, s, largest)) break;
    if (round == 0) uniform_largest = largest;
    refined = true;
  }
  if (!refined) return;
  radial_view(s);
  reserve_surface(budget, out);
  out.positions.swap(s.pos);  // s.pos keeps the uniform surface's positions
  out.triangles = s.tris;
  out.tex_coords = s.uv;
  if (o.adaptive.radial_iterations > 0) {
    radial_smoothing(s.topo, s.plan, frame, det_floor, o, o.adaptive.radial_iterations,
                     volume_weight, w, out);
  }
  // Never rougher than the uniform surface (docs/adaptive-subdivision.md, "Kept only when
  // smoother"): on some cells, a collapsed hex edge's sliver strips above all, the refined
  // strips' radii fold where the uniform surface's did not. The tolerance is for the split
  // alone, whose children have their parents' normals up to rounding.
  constexpr double kToleranceDeg = 1e-9;
  if (refined_largest_angle(s, out) > uniform_largest + kToleranceDeg) {
    out.positions.swap(s.pos);
    out.triangles.clear();
    out.tex_coords.clear();
  }
}

}  // namespace internal

const std::vector<Tri>& surface_triangles(const Surface& s) {
  return s.triangles.empty() ? surface_topology(s.depth).finest().triangles : s.triangles;
}

const std::vector<std::array<Vec2, 3>>& surface_tex_coords(const Surface& s) {
  return s.tex_coords.empty() ? surface_topology(s.depth).finest().tex_coords : s.tex_coords;
}

}  // namespace bubbles::geometry
