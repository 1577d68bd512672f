#include "geometry/surface.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "geometry/adaptive_refine.h"
#include "geometry/exceptions.h"
#include "geometry/fairing_pass.h"
#include "geometry/kernel_lp.h"
#include "geometry/metrics.h"

namespace bubbles::geometry {

// The fairing machinery (frame, cones, one pass) is geometry/fairing_pass.h; this file holds
// the control surface, the kernel point and the schedule of passes.
using internal::build_frame;
using internal::cone_index;
using internal::DepthPlan;
using internal::fair_pass;
using internal::finishing_pass;
using internal::Frame;
using internal::kHard;
using internal::kHibernate;
using internal::kSoft;
using internal::LevelPlan;
using internal::max_abs;
using internal::PassPlan;
using internal::radial_smoothing;
using internal::radial_volume_weight_for;
using internal::smooth_radially;

namespace {

// Connectivity facts about the control mesh that do not depend on the cell.
struct ControlTables {
  // Per control edge: its two triangles and their vertices opposite the edge; the hex edge it
  // lies on (-1 inside a face).
  std::array<std::array<int, 2>, kControlEdges> edge_tris{}, edge_opposite{};
  std::array<int, kControlEdges> hex_edge{};
};

const ControlTables& control_tables() {
  static const ControlTables tables = [] {
    ControlTables t;
    const SurfaceTopology& topo = surface_topology(0);
    const TopologyLevel& l0 = topo.levels[0];
    for (int e = 0; e < kControlEdges; ++e) {
      const int a = l0.edges[e][0], b = l0.edges[e][1];
      int found = 0;
      for (int f = 0; f < kControlTriangles && found < 2; ++f) {
        const Tri& tri = l0.triangles[f];
        for (int k = 0; k < 3; ++k) {
          const int u = tri[k], v = tri[(k + 1) % 3];
          if ((u == a && v == b) || (u == b && v == a)) {
            t.edge_tris[e][found] = f;
            t.edge_opposite[e][found] = tri[(k + 2) % 3];
            ++found;
          }
        }
      }
      // A skeleton control edge joins a corner and an edge midpoint of the same hex edge.
      t.hex_edge[e] = -1;
      const int corner = a < 8 ? a : b, other = a < 8 ? b : a;
      if (corner < 8 && other >= 8 && other < 20) {
        const auto& he = kHexEdges[other - 8];
        if (he[0] == corner || he[1] == corner) t.hex_edge[e] = other - 8;
      }
    }
    return t;
  }();
  return tables;
}

inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c));
}

bool in_kernel(const std::array<Vec3, kControlVertices>& cp, const std::vector<Tri>& tris,
               const Vec3& c) {
  for (const Tri& t : tris) {
    const Vec3 a = cp[t[0]] - c, b = cp[t[1]] - c, d = cp[t[2]] - c;
    const double thr = 1e-9 * max_abs(a) * max_abs(b) * max_abs(d);
    if (!(det3(a, b, d) > thr)) return false;
  }
  return true;
}

void compute_roles(const std::array<Vec3, kControlVertices>& cp, const SurfaceOptions& o,
                   const SurfaceTopology& topo, std::vector<std::uint8_t>& roles) {
  const ControlTables& ct = control_tables();
  const TopologyLevel& l0 = topo.levels[0];
  std::array<bool, kControlEdges> hard_edge{};
  std::array<bool, kControlVertices> hard_vertex{};
  if (o.hard_rule != HardRule::none) {
    for (int e = 0; e < kControlEdges; ++e) {
      if (o.hard_rule == HardRule::reflex_hex_edges && ct.hex_edge[e] < 0) continue;
      // Reflex: the far vertex of one triangle lies strictly outside the other's plane.
      const Tri& t0 = l0.triangles[ct.edge_tris[e][0]];
      const Vec3& a = cp[t0[0]];
      const Vec3 n = (cp[t0[1]] - a).cross(cp[t0[2]] - a);
      const Vec3 far = cp[ct.edge_opposite[e][1]] - a;
      const double thr = 1e-12 * n.norm() * far.norm();
      if (n.dot(far) > thr) {
        hard_edge[e] = true;
        for (int end : l0.edges[e]) {
          if (on_skeleton(topo.vertices[end].cls)) hard_vertex[end] = true;
        }
      }
    }
  }
  const int n = static_cast<int>(topo.vertices.size());
  roles.resize(n);
  for (int v = 0; v < n; ++v) {
    const VertexInfo& vi = topo.vertices[v];
    std::uint8_t r = kSoft;
    if (vi.cls == VertexClass::face_centre && o.hibernate_face_centres) r = kHibernate;
    if (on_skeleton(vi.cls)) {
      if (vi.home_kind == HomeKind::vertex && hard_vertex[vi.home]) r = kHard;
      if (vi.home_kind == HomeKind::edge && hard_edge[vi.home]) r = kHard;
    }
    roles[v] = r;
  }
}

void validate(const SurfaceOptions& o) {
  if (o.depth < 0 || o.depth > kMaxDepth) {
    throw InvalidInput("surface depth " + std::to_string(o.depth) + " is out of range 0.." +
                       std::to_string(kMaxDepth));
  }
  if (o.iterations_per_level < 0 || o.iterations_per_level > 1000) {
    throw InvalidInput("iterations_per_level " + std::to_string(o.iterations_per_level) +
                       " is out of range 0..1000");
  }
  if (o.final_iterations < 0 || o.final_iterations > 1000) {
    throw InvalidInput("final_iterations " + std::to_string(o.final_iterations) +
                       " is out of range 0..1000");
  }
  if (!(o.lambda > 0 && o.lambda < 1)) {
    throw InvalidInput("umbrella damping lambda " + std::to_string(o.lambda) +
                       " must lie in (0, 1)");
  }
  if (o.finishing_pairs < 0 || o.finishing_pairs > 1000) {
    throw InvalidInput("finishing_pairs " + std::to_string(o.finishing_pairs) +
                       " is out of range 0..1000");
  }
  if (!(o.finishing_lambda > 0 && o.finishing_lambda < 1)) {
    throw InvalidInput("finishing_lambda " + std::to_string(o.finishing_lambda) +
                       " must lie in (0, 1)");
  }
  if (!(o.finishing_mu > -1 && o.finishing_mu < -o.finishing_lambda)) {
    throw InvalidInput("finishing_mu " + std::to_string(o.finishing_mu) +
                       " must lie in (-1, -finishing_lambda)");
  }
  if (o.radial_iterations < 0 || o.radial_iterations > 10000) {
    throw InvalidInput("radial_iterations " + std::to_string(o.radial_iterations) +
                       " is out of range 0..10000");
  }
  if (!(o.radial_threshold_deg >= 0 && o.radial_threshold_deg < 90)) {
    throw InvalidInput("radial_threshold_deg " + std::to_string(o.radial_threshold_deg) +
                       " must lie in [0, 90)");
  }
  if (!(o.radial_volume_weight >= 0 && o.radial_volume_weight <= 100)) {
    throw InvalidInput("radial_volume_weight " + std::to_string(o.radial_volume_weight) +
                       " must lie in [0, 100]");
  }
  if (!(o.radial_volume_weight_hard >= 0 && o.radial_volume_weight_hard <= 100)) {
    throw InvalidInput("radial_volume_weight_hard " + std::to_string(o.radial_volume_weight_hard) +
                       " must lie in [0, 100]");
  }
  if (!(o.radial_volume_floor >= 0 && o.radial_volume_floor < 1)) {
    throw InvalidInput("radial_volume_floor " + std::to_string(o.radial_volume_floor) +
                       " must lie in [0, 1)");
  }
  if (!(o.radial_volume_weight_floor >= 0 && o.radial_volume_weight_floor <= 100)) {
    throw InvalidInput("radial_volume_weight_floor " +
                       std::to_string(o.radial_volume_weight_floor) + " must lie in [0, 100]");
  }
  if (!(o.refinish_threshold_deg >= 0 && o.refinish_threshold_deg < 180)) {
    throw InvalidInput("refinish_threshold_deg " + std::to_string(o.refinish_threshold_deg) +
                       " must lie in [0, 180)");
  }
  if (o.refinish_rounds < 0 || o.refinish_rounds > 100) {
    throw InvalidInput("refinish_rounds " + std::to_string(o.refinish_rounds) +
                       " must lie in 0..100");
  }
  if (!(o.sliver_edge_ratio >= 0 && o.sliver_edge_ratio <= 0.5)) {
    throw InvalidInput("sliver_edge_ratio " + std::to_string(o.sliver_edge_ratio) +
                       " must lie in [0, 0.5]");
  }
  if (!(o.containment_margin >= 0 && o.containment_margin <= 0.1)) {
    throw InvalidInput("containment_margin " + std::to_string(o.containment_margin) +
                       " must lie in [0, 0.1]");
  }
}

// The radial smoothing's index tables of DepthPlan for the finest level F (its LevelPlan fp and
// plan.edge_triangles already built).
void radial_tables(const TopologyLevel& F, const LevelPlan& fp, DepthPlan& plan) {
  const int nt = static_cast<int>(F.triangles.size());
  plan.tri_corner.resize(3 * nt);
  plan.tri_side_edge.resize(3 * nt);
  plan.tri_side_nbr.resize(3 * nt);
  std::vector<int> valence(F.n_vertices, 0);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = F.triangles[t][k], b = F.triangles[t][(k + 1) % 3];
      plan.tri_corner[k * nt + t] = a;
      ++valence[a];
      for (int i = fp.edge_offsets[a]; i < fp.edge_offsets[a + 1]; ++i) {
        if (fp.edge_other[i] != b) continue;
        const int e = fp.vertex_edges[i];
        plan.tri_side_edge[k * nt + t] = e;
        const auto& two = plan.edge_triangles[e];
        plan.tri_side_nbr[k * nt + t] = two[0] == t ? two[1] : two[0];
      }
    }
  }
  const int stride = *std::max_element(valence.begin(), valence.end());
  // Every vertex gets `stride` slots, the unused ones pointing at entry 3 nt (kept zero): a
  // loop of fixed length has no exit to mispredict.
  plan.corner_stride = stride;
  plan.vertex_corners.assign(static_cast<std::size_t>(stride) * F.n_vertices, 3 * nt);
  std::vector<int> next(F.n_vertices, 0);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = F.triangles[t][k];
      plan.vertex_corners[v * stride + next[v]++] = k * nt + t;
    }
  }
}

// The per-depth facts of internal::DepthPlan, built on first use for each depth; thread-safe.
const DepthPlan& depth_plan(int depth) {
  static std::array<std::once_flag, kMaxDepth + 1> once;
  static std::array<DepthPlan, kMaxDepth + 1> plans;
  std::call_once(once[depth], [depth] {
    const SurfaceTopology& topo = surface_topology(depth);
    DepthPlan& plan = plans[depth];
    plan.levels.resize(depth + 1);
    for (const VertexInfo& vi : topo.vertices) {
      plan.cone.push_back(cone_index(vi.home_kind, vi.home));
    }
    for (int l = 0; l <= depth; ++l) {
      const TopologyLevel& L = topo.levels[l];
      LevelPlan& lp = plan.levels[l];
      lp.inv_valence.resize(L.n_vertices);
      for (int v = 0; v < L.n_vertices; ++v) {
        lp.inv_valence[v] = 1.0 / (L.ring_offsets[v + 1] - L.ring_offsets[v]);
      }
      const int ne = static_cast<int>(L.edges.size());
      lp.edge_offsets.assign(L.n_vertices + 1, 0);
      for (const auto& e : L.edges) {
        ++lp.edge_offsets[e[0] + 1];
        ++lp.edge_offsets[e[1] + 1];
      }
      for (int v = 0; v < L.n_vertices; ++v) lp.edge_offsets[v + 1] += lp.edge_offsets[v];
      lp.vertex_edges.resize(2 * ne);
      lp.edge_other.resize(2 * ne);
      std::vector<int> fill(lp.edge_offsets.begin(), lp.edge_offsets.end() - 1);
      for (int e = 0; e < ne; ++e) {
        for (int k = 0; k < 2; ++k) {
          const int v = L.edges[e][k];
          lp.vertex_edges[fill[v]] = e;
          lp.edge_other[fill[v]++] = L.edges[e][1 - k];
        }
      }
    }
    // The two triangles of each finest edge: an edge (a, b) is the side b -> a of one of them.
    const TopologyLevel& F = topo.finest();
    plan.edge_triangles.assign(F.edges.size(), {-1, -1});
    const LevelPlan& fp = plan.levels[depth];
    for (int t = 0; t < static_cast<int>(F.triangles.size()); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int a = F.triangles[t][k], b = F.triangles[t][(k + 1) % 3];
        for (int i = fp.edge_offsets[a]; i < fp.edge_offsets[a + 1]; ++i) {
          if (fp.edge_other[i] != b) continue;
          auto& slot = plan.edge_triangles[fp.vertex_edges[i]];
          slot[slot[0] < 0 ? 0 : 1] = t;
        }
      }
    }
    radial_tables(F, fp, plan);
  });
  return plans[depth];
}

// The normalised frame (docs/fairing.md, "The normalised frame"): x -> a (x - centre) with a the
// inverse square root of the second-moment matrix of the control polyhedron's solid, scaled to
// determinant 1. Symmetric positive definite, so it keeps orientation, and unique (no choice of
// eigenvectors), so it changes continuously with the cell. False (identity) when the moments are
// isotropic to 1e-9, where the map would only add rounding (and break the cube's exact
// symmetry), or degenerate.
struct AffineFrame {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity(), inverse = Eigen::Matrix3d::Identity();
  Vec3 centre = Vec3::Zero();
};
bool normalising_map(const std::array<Vec3, kControlVertices>& cp, AffineFrame& m) {
  const SolidMoments moments =
      solid_moments(cp.data(), cp.size(), surface_topology(0).levels[0].triangles);
  if (!(moments.volume > 0)) return false;
  const Eigen::Matrix3d& cov = moments.covariance;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Vec3 lambda = es.eigenvalues();
  if (!(lambda.minCoeff() > 0) || !lambda.allFinite()) return false;
  if (lambda.maxCoeff() <= (1 + 1e-9) * lambda.minCoeff()) return false;
  const double g = std::pow(lambda[0] * lambda[1] * lambda[2], 1.0 / 6.0);
  const Eigen::Matrix3d& vecs = es.eigenvectors();
  Vec3 s, si;
  for (int k = 0; k < 3; ++k) {
    si[k] = std::sqrt(lambda[k]) / g;  // the inverse map's scale along eigenvector k
    s[k] = 1.0 / si[k];
  }
  m.a = vecs * s.asDiagonal() * vecs.transpose();
  m.inverse = vecs * si.asDiagonal() * vecs.transpose();
  m.centre = moments.centroid;
  return m.a.allFinite() && m.inverse.allFinite();
}

void split_positions(const TopologyLevel& L, std::vector<Vec3>& p) {
  const int base = L.n_vertices;
  const int ne = static_cast<int>(L.edges.size());
  for (int e = 0; e < ne; ++e) p[base + e] = 0.5 * (p[L.edges[e][0]] + p[L.edges[e][1]]);
}

}  // namespace

std::string_view to_string(FairingOperator op) {
  switch (op) {
    case FairingOperator::none:
      return "none";
    case FairingOperator::umbrella:
      return "umbrella";
    case FairingOperator::curvature_weighted:
      return "curvature-weighted";
  }
  return "?";
}

FairingOperator parse_fairing_operator(std::string_view name) {
  for (FairingOperator op :
       {FairingOperator::none, FairingOperator::umbrella, FairingOperator::curvature_weighted}) {
    if (name == to_string(op)) return op;
  }
  throw InvalidInput("unknown fairing operator '" + std::string(name) +
                     "': expected none, umbrella or curvature-weighted");
}

bool find_kernel_point(const std::array<Vec3, kControlVertices>& cp, Vec3& kernel) {
  const std::vector<Tri>& tris = surface_topology(0).levels[0].triangles;
  Vec3 corners = Vec3::Zero(), all = Vec3::Zero();
  for (int i = 0; i < 8; ++i) corners += cp[i];
  for (const Vec3& q : cp) all += q;
  corners /= 8.0;
  all /= static_cast<double>(kControlVertices);
  // Volume centroid of the bounding volume (tetrahedra from the corner centroid).
  Vec3 vc = Vec3::Zero();
  double vol = 0;
  for (const Tri& t : tris) {
    const double v = det3(cp[t[0]] - corners, cp[t[1]] - corners, cp[t[2]] - corners);
    vol += v;
    vc += v * (corners + cp[t[0]] + cp[t[1]] + cp[t[2]]) / 4.0;
  }
  if (vol > 0) vc /= vol;
  for (const Vec3& c : {corners, vc, all}) {
    if (in_kernel(cp, tris, c)) {
      kernel = c;
      return true;
    }
  }
  Vec3 deep;
  if (deepest_kernel_point(cp, tris, deep) && in_kernel(cp, tris, deep)) {
    kernel = deep;
    return true;
  }
  return false;
}

void validate_surface_options(const SurfaceOptions& o) {
  validate(o);
  internal::validate_adaptive(o);
}

void make_surface(const HexCell& cell, const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  validate_surface_options(o);
  const SurfaceTopology& topo = surface_topology(o.depth);
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
  double cell_volume = 0;  // the bounding volume
  {
    // Cheap orientation check (the exact twisted test is check_cell's).
    const std::vector<Tri>& tris = topo.levels[0].triangles;
    Vec3 lo = cp[0], hi = cp[0];
    double six_v = 0;
    for (const Vec3& q : cp) {
      if (!q.allFinite()) throw InvalidCell("cell has a non-finite corner coordinate");
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    for (const Tri& t : tris) six_v += det3(cp[t[0]] - cp[0], cp[t[1]] - cp[0], cp[t[2]] - cp[0]);
    const double diag = (hi - lo).norm();
    if (!(std::abs(six_v / 6) >= 1e-9 * diag * diag * diag) || diag == 0) {
      throw InvalidCell("degenerate cell: bounding volume " + std::to_string(six_v / 6) +
                        " is near zero");
    }
    if (six_v < 0) {
      throw InvalidCell("inverted cell: negative orientation (bounding volume " +
                        std::to_string(six_v / 6) + "); corners must follow VTK hexahedron order");
    }
    cell_volume = six_v / 6;
  }
  const int nv = vertex_count(o.depth), nt = triangle_count(o.depth);
  out.depth = o.depth;
  out.positions.resize(nv);
  out.stats = {};
  out.triangles.clear();
  out.tex_coords.clear();
  w.proposed.resize(nv);
  w.candidate.resize(nv);
  w.normals.resize(nv);
  w.face_normals.resize(nt);
  w.scale.resize(nv);
  w.relative.resize(nv);
  w.bad.assign(nv, 0);
  w.kedge.resize(topo.finest().edges.size());
  w.todo.resize(nv);
  w.changed.resize(nv);
  compute_roles(cp, o, topo, w.fixed);

  const bool fair = o.fairing != FairingOperator::none;
  // The schedule and the finishing run on `fp`: the control positions in the normalised frame,
  // or the cell's own.
  AffineFrame affine;
  const bool normalised = fair && o.depth > 0 && o.normalised_frame && normalising_map(cp, affine);
  std::array<Vec3, kControlVertices> fp = cp;
  if (normalised) {
    for (int i = 0; i < kControlVertices; ++i) fp[i] = affine.a * (cp[i] - affine.centre);
    // The refined control positions in both frames: positions are mapped back as displacements
    // from them, so a vertex that never moved (a hard one) comes back bit for bit.
    w.control_cell.resize(nv);
    w.control_normalised.resize(nv);
    std::copy(cp.begin(), cp.end(), w.control_cell.begin());
    std::copy(fp.begin(), fp.end(), w.control_normalised.begin());
    for (int l = 0; l < o.depth; ++l) {
      split_positions(topo.levels[l], w.control_cell);
      split_positions(topo.levels[l], w.control_normalised);
    }
  }
  const auto to_cell = [&](int n_live, std::vector<Vec3>& p) {
    for (int v = 0; v < n_live; ++v) {
      p[v] = w.control_cell[v] + affine.inverse * (p[v] - w.control_normalised[v]);
    }
  };
  const auto notify = [&](int level, int pass) {
    if (!o.observer) return;
    if (!normalised) {
      o.observer(level, pass, out.positions);
      return;
    }
    std::vector<Vec3> shown = out.positions;
    to_cell(topo.levels[level].n_vertices, shown);
    o.observer(level, pass, shown);
  };

  std::copy(fp.begin(), fp.end(), out.positions.begin());
  Vec3 kernel;
  if (!find_kernel_point(fp, kernel)) {
    // Not star-shaped: no guarantee can be built; give the unfaired control surface and say so.
    // (An affine map keeps the kernel, so the normalised frame has none either.)
    out.status = SurfaceStatus::must_break;
    std::copy(cp.begin(), cp.end(), out.positions.begin());
    out.kernel_point = cp[0];
    for (int l = 0; l < o.depth; ++l) split_positions(topo.levels[l], out.positions);
    return;
  }
  out.status = SurfaceStatus::ok;
  out.kernel_point = kernel;
  Frame frame;
  build_frame(fp, kernel, o.containment_margin, frame);
  // Vertices born on sliver control triangles move along their rays only and get their radii
  // in the radial smoothing (docs/fairing.md, "Collapsed hex edges").
  if (fair && o.depth > 0 && o.radial_iterations > 0 &&
      internal::mark_sliver_vertices(topo, frame, o.sliver_edge_ratio, w.fixed) > 0) {
    internal::add_dependent_rays(topo, depth_plan(o.depth).cone, w.fixed, frame);
  }

  const DepthPlan& plan = depth_plan(o.depth);
  const bool finishing = fair && o.depth > 0 && o.finishing_pairs > 0;
  const int finest_passes = o.iterations_per_level + o.final_iterations;
  // The last pass that moves vertices also applies the margin (so the observer sees it applied
  // in that pass): the finishing's last pass, or else the schedule's last one.
  const bool merge_final = fair && o.depth > 0 && finest_passes > 0 && !finishing;
  for (int l = 1; l <= o.depth; ++l) {
    split_positions(topo.levels[l - 1], out.positions);
    if (!fair) continue;
    const bool finest = l == o.depth;
    const int passes = o.iterations_per_level + (finest ? o.final_iterations : 0);
    for (int it = 0; it < passes; ++it) {
      const bool last = finest && it == passes - 1;
      fair_pass(topo, plan, PassPlan::schedule_pass(l, o.depth, last && merge_final), frame, o, w,
                out);
      notify(l, it);
    }
  }
  if (finishing) {
    for (int i = 0; i < 2 * o.finishing_pairs; ++i) {
      finishing_pass(topo, plan, i, frame, o, w, out);
      notify(o.depth, finest_passes + i);
    }
  }
  // Final projection of every vertex into its cone with the margin, so that vertices left on
  // the control surface (hard ones, flat regions) end strictly inside: a pass of its own that
  // moves nothing when no fairing pass applied it.
  if (!merge_final && !finishing) {
    fair_pass(topo, plan, PassPlan::margin_pass(o.depth), frame, o, w, out);
  }
  bool radial_frame = true;
  if (normalised) {
    to_cell(nv, out.positions);
    out.kernel_point = affine.centre + affine.inverse * kernel;
    // Rounding could in principle take the mapped kernel point off the kernel; the surface is
    // still contained (it is the affine image of one), but the radial smoothing needs the cones.
    radial_frame = in_kernel(cp, topo.levels[0].triangles, out.kernel_point);
  }
  const bool radial = fair && o.depth > 0 && o.radial_iterations > 0 && radial_frame;
  // Depth 0 is the control mesh itself, and fairing none the split control mesh: both stay
  // uniform (AdaptiveOptions).
  const bool adaptive = o.adaptive.enabled && fair && o.depth > 0 && radial_frame;
  if (!radial && !adaptive) return;
  // The cones in the cell's frame, built once for the radial smoothing and the adaptive
  // refinement. The determinant floor is the one the guard used: the normalising map has
  // determinant 1, so the determinants themselves carry over.
  Frame cell_frame;
  build_frame(cp, out.kernel_point, o.containment_margin, cell_frame);
  if (normalised) cell_frame.normalising = affine.a;
  internal::RadialFinish finish{radial_volume_weight_for(o, w.fixed),
                                std::numeric_limits<double>::quiet_NaN()};
  if (radial) {
    finish = smooth_radially(topo, plan, cell_frame, frame.det_floor, !frame.rays.empty(),
                             finish.volume_weight, cell_volume, o, w, out);
  }
  if (adaptive) {
    internal::refine_adaptively(topo, cell_frame, frame.det_floor, finish.volume_weight,
                                finish.smallest_cosine, o, w, out);
  }
}

Surface make_surface(const HexCell& cell, const SurfaceOptions& options) {
  SurfaceWorkspace w;
  Surface s;
  make_surface(cell, options, w, s);
  return s;
}

std::vector<Vec3> refined_control_positions(const HexCell& cell, int depth) {
  const SurfaceTopology& topo = surface_topology(depth);
  std::vector<Vec3> p(vertex_count(depth));
  control_positions(cell.corners, p.data());
  for (int l = 0; l < depth; ++l) split_positions(topo.levels[l], p);
  return p;
}

std::vector<std::uint8_t> vertex_roles(const HexCell& cell, const SurfaceOptions& options) {
  validate(options);
  const SurfaceTopology& topo = surface_topology(options.depth);
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
  std::vector<std::uint8_t> roles;
  compute_roles(cp, options, topo, roles);
  return roles;
}

}  // namespace bubbles::geometry
