// Exact verification of one depth-2 bubble (386 vertices, 768 triangles) against CGAL's
// generic calls that decide the same questions:
//   BM_Verify_Project                  verify_surface: containment counts + self-intersections
//   BM_Verify_CGAL_DoesSelfIntersect   PMP::does_self_intersect on a prebuilt Surface_mesh
//   BM_Verify_CGAL_SideOfTriangleMesh  Side_of_triangle_mesh of the control polyhedron (built per
//                                      iteration, as per bubble), queried at every vertex
//   BM_Verify_CGAL_Both                the two CGAL calls together (what verify_surface replaces)
//   BM_Verify_Project_Faired           verify_surface on the faired bubble of make_surface
// and, further down, faired, per-kind, adaptive and self-intersecting bubbles each against the
// CGAL calls on the same surfaces.
// The test surface: the refined control mesh of a jittered cube, shrunk toward the cell centre
// by 0.95 and smoothed by umbrella passes (nearly convex, smooth, strictly inside).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "geometry/verify.h"

namespace {

using namespace bubbles::geometry;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CMesh = CGAL::Surface_mesh<K::Point_3>;

// The uniform depth-2 bubble (adaptive subdivision off), the size this file's timings are for;
// the *_Adaptive cases are the refined ones.
SurfaceOptions uniform() {
  SurfaceOptions o;
  o.adaptive.enabled = false;
  return o;
}

struct Fixture {
  HexCell cell;
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  std::vector<Vec3> control;
  std::vector<Tri> control_triangles;
};

/// Deterministic jitter in [-a, a] (a fixed LCG, the same on every platform).
double jitter(std::uint64_t& state, double a) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return a * (2.0 * static_cast<double>(state >> 11) / 9007199254740992.0 - 1.0);
}

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture fx;
    const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    std::uint64_t state = 12345;
    for (int i = 0; i < 8; ++i) {
      fx.cell.corners[i] = Vec3(uvw[i][0] + jitter(state, 0.1), uvw[i][1] + jitter(state, 0.1),
                                uvw[i][2] + jitter(state, 0.1));
    }
    const SurfaceTopology& topo = surface_topology(2);
    const TopologyLevel& fine = topo.finest();
    std::vector<Vec3>& p = fx.positions;
    p.resize(fine.n_vertices);
    control_positions(fx.cell.corners, p.data());
    for (int v = kControlVertices; v < fine.n_vertices; ++v) {
      p[v] = 0.5 * (p[topo.vertices[v].parent[0]] + p[topo.vertices[v].parent[1]]);
    }
    Vec3 c = Vec3::Zero();
    for (const Vec3& q : fx.cell.corners) c += q / 8;
    for (Vec3& q : p) q = c + 0.95 * (q - c);
    for (int pass = 0; pass < 4; ++pass) {
      std::vector<Vec3> next = p;
      for (int v = 0; v < fine.n_vertices; ++v) {
        Vec3 avg = Vec3::Zero();
        const int b = fine.ring_offsets[v], e = fine.ring_offsets[v + 1];
        for (int k = b; k < e; ++k) avg += p[fine.ring[k]];
        next[v] = p[v] + 0.5 * (avg / (e - b) - p[v]);
      }
      p.swap(next);
    }
    fx.triangles = fine.triangles;
    fx.control.resize(kControlVertices);
    control_positions(fx.cell.corners, fx.control.data());
    fx.control_triangles = topo.levels[0].triangles;
    return fx;
  }();
  return f;
}

CMesh to_cgal(const std::vector<Vec3>& pos, const std::vector<Tri>& tris) {
  CMesh m;
  std::vector<CMesh::Vertex_index> v;
  v.reserve(pos.size());
  for (const Vec3& p : pos) v.push_back(m.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const Tri& t : tris) m.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return m;
}

void BM_Verify_Project(benchmark::State& state) {
  const Fixture& f = fixture();
  const VerifyReport check = verify_surface(f.positions, f.triangles, f.cell);
  if (!check.valid()) state.SkipWithError(check.verdict().c_str());
  for (auto _ : state) {
    VerifyReport r = verify_surface(f.positions, f.triangles, f.cell);
    benchmark::DoNotOptimize(r);
  }
  state.counters["triangles"] = static_cast<double>(f.triangles.size());
}
BENCHMARK(BM_Verify_Project)->Unit(benchmark::kMicrosecond);

void BM_Verify_CGAL_DoesSelfIntersect(benchmark::State& state) {
  const Fixture& f = fixture();
  const CMesh mesh = to_cgal(f.positions, f.triangles);
  if (CGAL::Polygon_mesh_processing::does_self_intersect(mesh)) {
    state.SkipWithError("fixture self-intersects");
  }
  for (auto _ : state) {
    bool si = CGAL::Polygon_mesh_processing::does_self_intersect(mesh);
    benchmark::DoNotOptimize(si);
  }
}
BENCHMARK(BM_Verify_CGAL_DoesSelfIntersect)->Unit(benchmark::kMicrosecond);

int count_outside(const CMesh& control, const std::vector<Vec3>& pos) {
  CGAL::Side_of_triangle_mesh<CMesh, K> side(control);
  int outside = 0;
  for (const Vec3& p : pos) {
    outside += side(K::Point_3(p.x(), p.y(), p.z())) != CGAL::ON_BOUNDED_SIDE;
  }
  return outside;
}

void BM_Verify_CGAL_SideOfTriangleMesh(benchmark::State& state) {
  const Fixture& f = fixture();
  const CMesh control = to_cgal(f.control, f.control_triangles);
  if (count_outside(control, f.positions) != 0) state.SkipWithError("fixture not inside");
  for (auto _ : state) {
    int outside = count_outside(control, f.positions);
    benchmark::DoNotOptimize(outside);
  }
}
BENCHMARK(BM_Verify_CGAL_SideOfTriangleMesh)->Unit(benchmark::kMicrosecond);

void BM_Verify_CGAL_Both(benchmark::State& state) {
  const Fixture& f = fixture();
  const CMesh mesh = to_cgal(f.positions, f.triangles);
  const CMesh control = to_cgal(f.control, f.control_triangles);
  for (auto _ : state) {
    bool si = CGAL::Polygon_mesh_processing::does_self_intersect(mesh);
    int outside = count_outside(control, f.positions);
    benchmark::DoNotOptimize(si);
    benchmark::DoNotOptimize(outside);
  }
}
BENCHMARK(BM_Verify_CGAL_Both)->Unit(benchmark::kMicrosecond);

void BM_Verify_Project_Faired(benchmark::State& state) {
  const Fixture& f = fixture();
  const Surface s = make_surface(f.cell, uniform());
  const std::vector<Tri>& tris = surface_triangles(s);
  const VerifyReport check = verify_surface(s.positions, tris, f.cell);
  if (!check.valid()) state.SkipWithError(check.verdict().c_str());
  for (auto _ : state) {
    VerifyReport r = verify_surface(s.positions, tris, f.cell);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Verify_Project_Faired)->Unit(benchmark::kMicrosecond);

// ------------------------------------------------------------------------------------------
// Faired bubbles with their own CGAL baseline, each pair in the same run:
//   *_Faired_CGAL        the two CGAL calls on BM_Verify_Project_Faired's bubble
//   *_Kinds              one faired depth-2 bubble per CellKind (9), all per iteration
//   *_Adaptive           one adaptive (non-uniformly refined) bubble of a thin cell
//   *_Through            the faired bubble with one vertex pulled through the far side: the
//                        star certificates fail and verify_surface takes its general path

struct Case {
  HexCell cell;
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  CMesh mesh, control;
};

Case make_case(const HexCell& cell, const SurfaceOptions& o, bool through) {
  Case c;
  c.cell = cell;
  const Surface s = make_surface(cell, o);
  c.positions = s.positions;
  c.triangles = surface_triangles(s);
  if (through) c.positions[7] = s.kernel_point - 1.3 * (s.positions[7] - s.kernel_point);
  c.mesh = to_cgal(c.positions, c.triangles);
  std::vector<Vec3> ctl(kControlVertices);
  control_positions(cell.corners, ctl.data());
  c.control = to_cgal(ctl, surface_topology(0).levels[0].triangles);
  return c;
}

const std::vector<Case>& cases(const std::string& which) {
  static const std::vector<Case> kinds = [] {
    std::vector<Case> v;
    for (CellKind k : kCellKinds) v.push_back(make_case(random_cell(k, 1), uniform(), false));
    return v;
  }();
  static const std::vector<Case> faired = {make_case(fixture().cell, uniform(), false)};
  static const std::vector<Case> adaptive = [] {
    SurfaceOptions o;
    o.adaptive.enabled = true;
    return std::vector<Case>{make_case(random_cell(CellKind::thin, 1), o, false)};
  }();
  static const std::vector<Case> through = {make_case(fixture().cell, uniform(), true)};
  if (which == "kinds") return kinds;
  if (which == "adaptive") return adaptive;
  if (which == "through") return through;
  return faired;
}

void project_on(benchmark::State& state, const std::string& which) {
  const std::vector<Case>& cs = cases(which);
  int triangles = 0;
  for (const Case& c : cs) triangles += static_cast<int>(c.triangles.size());
  for (auto _ : state) {
    for (const Case& c : cs) {
      VerifyReport r = verify_surface(c.positions, c.triangles, c.cell);
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["bubbles"] = static_cast<double>(cs.size());
  state.counters["triangles"] = triangles;
}

void cgal_on(benchmark::State& state, const std::string& which) {
  const std::vector<Case>& cs = cases(which);
  for (auto _ : state) {
    for (const Case& c : cs) {
      bool si = CGAL::Polygon_mesh_processing::does_self_intersect(c.mesh);
      int outside = count_outside(c.control, c.positions);
      benchmark::DoNotOptimize(si);
      benchmark::DoNotOptimize(outside);
    }
  }
  state.counters["bubbles"] = static_cast<double>(cs.size());
}

void BM_Verify_Faired_CGAL(benchmark::State& state) {
  cgal_on(state, "faired");
}
BENCHMARK(BM_Verify_Faired_CGAL)->Unit(benchmark::kMicrosecond);

void BM_Verify_Kinds_Project(benchmark::State& state) {
  project_on(state, "kinds");
}
BENCHMARK(BM_Verify_Kinds_Project)->Unit(benchmark::kMicrosecond);

void BM_Verify_Kinds_CGAL(benchmark::State& state) {
  cgal_on(state, "kinds");
}
BENCHMARK(BM_Verify_Kinds_CGAL)->Unit(benchmark::kMicrosecond);

void BM_Verify_Adaptive_Project(benchmark::State& state) {
  project_on(state, "adaptive");
}
BENCHMARK(BM_Verify_Adaptive_Project)->Unit(benchmark::kMicrosecond);

void BM_Verify_Adaptive_CGAL(benchmark::State& state) {
  cgal_on(state, "adaptive");
}
BENCHMARK(BM_Verify_Adaptive_CGAL)->Unit(benchmark::kMicrosecond);

void BM_Verify_Through_Project(benchmark::State& state) {
  project_on(state, "through");
}
BENCHMARK(BM_Verify_Through_Project)->Unit(benchmark::kMicrosecond);

void BM_Verify_Through_CGAL(benchmark::State& state) {
  cgal_on(state, "through");
}
BENCHMARK(BM_Verify_Through_CGAL)->Unit(benchmark::kMicrosecond);

}  // namespace
