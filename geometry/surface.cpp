#include "geometry/surface.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/exceptions.h"
#include "geometry/kernel_lp.h"

namespace bubbles::geometry {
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

inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

inline double max_abs(const Vec3& v) { return v.cwiseAbs().maxCoeff(); }

// acos to 2e-8 radians (Abramowitz & Stegun 4.4.46); an even function of the symmetric input,
// so symmetric cells stay symmetric.
inline double fast_acos(double x) {
  const bool neg = x < 0;
  const double a = neg ? -x : x;
  double r = -0.0012624911;
  r = r * a + 0.0066700901;
  r = r * a - 0.0170881256;
  r = r * a + 0.0308918810;
  r = r * a - 0.0501743046;
  r = r * a + 0.0889789874;
  r = r * a - 0.2145988016;
  r = r * a + 1.5707963050;
  r *= std::sqrt(std::max(0.0, 1.0 - a));
  return neg ? M_PI - r : r;
}

// Cone of each control element seen from the kernel point: the containment frame.
struct Frame {
  const TopologyLevel* l0;  // the control mesh, looked up once per bubble
  Vec3 c;
  std::array<Vec3, kControlVertices> d;  // control vertex - c
  std::array<double, kControlVertices> inv_len2;
  std::array<std::array<double, 3>, kControlEdges> edge_ginv;  // inverse Gram of (A, B)
  std::array<Eigen::Matrix3d, kControlTriangles> tri_inv;      // inverse of [A B C]
  double margin;
};

bool in_kernel(const std::array<Vec3, kControlVertices>& cp, const std::vector<Tri>& tris,
               const Vec3& c) {
  for (const Tri& t : tris) {
    const Vec3 a = cp[t[0]] - c, b = cp[t[1]] - c, d = cp[t[2]] - c;
    const double thr = 1e-9 * max_abs(a) * max_abs(b) * max_abs(d);
    if (!(det3(a, b, d) > thr)) return false;
  }
  return true;
}

void build_frame(const std::array<Vec3, kControlVertices>& cp, const Vec3& c, double margin,
                 Frame& f) {
  const TopologyLevel& l0 = surface_topology(0).levels[0];
  f.l0 = &l0;
  f.c = c;
  f.margin = margin;
  for (int v = 0; v < kControlVertices; ++v) {
    f.d[v] = cp[v] - c;
    f.inv_len2[v] = 1.0 / f.d[v].squaredNorm();
  }
  for (int e = 0; e < kControlEdges; ++e) {
    const Vec3& A = f.d[l0.edges[e][0]];
    const Vec3& B = f.d[l0.edges[e][1]];
    const double g00 = A.dot(A), g01 = A.dot(B), g11 = B.dot(B);
    const double inv = 1.0 / (g00 * g11 - g01 * g01);
    f.edge_ginv[e] = {g11 * inv, -g01 * inv, g00 * inv};
  }
  for (int t = 0; t < kControlTriangles; ++t) {
    Eigen::Matrix3d m;
    m.col(0) = f.d[l0.triangles[t][0]];
    m.col(1) = f.d[l0.triangles[t][1]];
    m.col(2) = f.d[l0.triangles[t][2]];
    f.tri_inv[t] = m.inverse();
  }
}

// Clamps cone coordinates to the cone and keeps their sum at most 1 - margin (the outer face).
template <int N>
inline void clamp_coords(double* s, double margin) {
  double sum = 0;
  for (int i = 0; i < N; ++i) {
    s[i] = std::max(0.0, s[i]);
    sum += s[i];
  }
  const double cap = 1.0 - margin;
  if (sum > cap) {
    const double k = cap / sum;
    for (int i = 0; i < N; ++i) s[i] *= k;
  }
}

// A point of the vertex's home cone near q: q's cone coordinates, clamped.
inline Vec3 project(const Frame& f, const VertexInfo& vi, const Vec3& q) {
  const TopologyLevel& l0 = *f.l0;
  const Vec3 w = q - f.c;
  switch (vi.home_kind) {
    case HomeKind::vertex: {
      double r = w.dot(f.d[vi.home]) * f.inv_len2[vi.home];
      clamp_coords<1>(&r, f.margin);
      return f.c + r * f.d[vi.home];
    }
    case HomeKind::edge: {
      const Vec3& A = f.d[l0.edges[vi.home][0]];
      const Vec3& B = f.d[l0.edges[vi.home][1]];
      const auto& g = f.edge_ginv[vi.home];
      const double wa = w.dot(A), wb = w.dot(B);
      double s[2] = {g[0] * wa + g[1] * wb, g[1] * wa + g[2] * wb};
      clamp_coords<2>(s, f.margin);
      return f.c + s[0] * A + s[1] * B;
    }
    case HomeKind::triangle: {
      const Vec3 st = f.tri_inv[vi.home] * w;
      double s[3] = {st.x(), st.y(), st.z()};
      clamp_coords<3>(s, f.margin);
      const Tri& t = l0.triangles[vi.home];
      return f.c + s[0] * f.d[t[0]] + s[1] * f.d[t[1]] + s[2] * f.d[t[2]];
    }
  }
  return q;
}

enum Role : std::uint8_t { kSoft = 0, kHard = 1, kHibernate = 2 };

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
  if (!(o.containment_margin >= 0 && o.containment_margin <= 0.1)) {
    throw InvalidInput("containment_margin " + std::to_string(o.containment_margin) +
                       " must lie in [0, 0.1]");
  }
}

// One Jacobi pass over level `level`: proposals from the operator, projection into each vertex's
// cone, then the orientation guard. `d` is the paper's depth in gamma (levels still to come).
void fair_pass(const SurfaceTopology& topo, int level, int d, bool finest, bool move_nothing,
               const Frame& f, const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  const TopologyLevel& L = topo.levels[level];
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  std::vector<Vec3>& p = out.positions;
  const bool cw = o.fairing == FairingOperator::curvature_weighted;

  if (cw && !move_nothing) {
    for (int t = 0; t < nt; ++t) {
      const Tri& tri = L.triangles[t];
      w.face_normals[t] = (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]);
    }
    for (int v = 0; v < n; ++v) {
      Vec3 nv = Vec3::Zero();
      for (int k = L.face_offsets[v]; k < L.face_offsets[v + 1]; ++k) {
        nv += w.face_normals[L.vertex_faces[k]];
      }
      const double len = nv.norm();
      w.normals[v] = len > 0 ? Vec3(nv / len) : Vec3::Zero();
    }
  }
  const double gamma_d = static_cast<double>(d);
  for (int v = 0; v < n; ++v) {
    const std::uint8_t role = w.fixed[v];
    const bool frozen = role == kHard || (role == kHibernate && !finest);
    Vec3 target = p[v];
    if (!move_nothing && !frozen) {
      const int b = L.ring_offsets[v], e = L.ring_offsets[v + 1];
      if (cw) {
        const Vec3& nv = w.normals[v];
        double ksum = 0;
        Vec3 kp = Vec3::Zero();
        for (int k = b; k < e; ++k) {
          const int u = L.ring[k];
          const double ki = fast_acos(std::clamp(nv.dot(w.normals[u]), -1.0, 1.0)) * M_1_PI;
          ksum += ki;
          kp += ki * p[u];
        }
        // All k_i zero (a flat umbrella): eq. 3 is 0/0 and the vertex must not move.
        if (ksum > 1e-300) {
          const Vec3 C = kp / ksum - p[v];
          const double clen = C.norm();
          if (clen > 0) {
            // alpha * beta = |N . C^|: see docs/fairing.md (N inward, alpha = -1 where the
            // weighted centroid lies outside).
            const double ab = std::abs(nv.dot(C)) / clen;
            const double kbar = ksum / (e - b);
            const double gamma = (kbar + gamma_d) / (1.0 + gamma_d);
            target = p[v] + (ab * gamma) * C;
          }
        }
      } else if (o.fairing == FairingOperator::umbrella) {
        Vec3 mean = Vec3::Zero();
        for (int k = b; k < e; ++k) mean += p[L.ring[k]];
        target = p[v] + o.lambda * (mean / (e - b) - p[v]);
      }
      ++out.stats.moves;
    }
    // Frozen vertices stay exactly where they are (the final pass alone applies the margin).
    const Vec3 q = frozen && !move_nothing ? p[v] : project(f, topo.vertices[v], target);
    // Shortened: the cone clipped a real part of the move (not just rounding off its plane).
    if (!move_nothing && !frozen &&
        (q - target).squaredNorm() > 1e-12 * (target - p[v]).squaredNorm() + 1e-300) {
      ++out.stats.moves_shortened;
    }
    w.proposed[v] = q;
    w.candidate[v] = q;
    w.scale[v] = 1.0;
  }

  // Orientation guard: every triangle must keep facing away from the kernel point, which makes
  // the surface a radial graph around it and so free of self-intersection.
  for (int round = 0;; ++round) {
    bool any_bad = false;
    for (int t = 0; t < nt; ++t) {
      const Tri& tri = L.triangles[t];
      const Vec3 a = w.candidate[tri[0]] - f.c, b = w.candidate[tri[1]] - f.c,
                 c = w.candidate[tri[2]] - f.c;
      const double thr = 1e-10 * max_abs(a) * max_abs(b) * max_abs(c);
      if (!(det3(a, b, c) > thr)) {
        for (int k = 0; k < 3; ++k) {
          if (w.scale[tri[k]] > 0 && w.candidate[tri[k]] != p[tri[k]]) {
            w.bad[tri[k]] = 1;
            any_bad = true;
          }
        }
      }
    }
    if (!any_bad) break;
    for (int v = 0; v < n; ++v) {
      if (!w.bad[v]) continue;
      w.bad[v] = 0;
      w.scale[v] = round < 3 ? 0.5 * w.scale[v] : 0.0;
      w.candidate[v] = p[v] + w.scale[v] * (w.proposed[v] - p[v]);
      ++out.stats.moves_reverted;
    }
  }
  for (int v = 0; v < n; ++v) p[v] = w.candidate[v];
}

void split_positions(const TopologyLevel& L, std::vector<Vec3>& p) {
  const int base = L.n_vertices;
  const int ne = static_cast<int>(L.edges.size());
  for (int e = 0; e < ne; ++e) p[base + e] = 0.5 * (p[L.edges[e][0]] + p[L.edges[e][1]]);
}

}  // namespace

std::string_view to_string(FairingOperator op) {
  switch (op) {
    case FairingOperator::none: return "none";
    case FairingOperator::umbrella: return "umbrella";
    case FairingOperator::curvature_weighted: return "curvature-weighted";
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

void make_surface(const HexCell& cell, const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  validate(o);
  const SurfaceTopology& topo = surface_topology(o.depth);
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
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
  }
  const int nv = vertex_count(o.depth), nt = triangle_count(o.depth);
  out.depth = o.depth;
  out.positions.resize(nv);
  out.stats = {};
  w.proposed.resize(nv);
  w.candidate.resize(nv);
  w.normals.resize(nv);
  w.face_normals.resize(nt);
  w.scale.resize(nv);
  w.bad.assign(nv, 0);
  compute_roles(cp, o, topo, w.fixed);

  std::copy(cp.begin(), cp.end(), out.positions.begin());
  Vec3 kernel;
  if (!find_kernel_point(cp, kernel)) {
    // Not star-shaped: no guarantee can be built; give the unfaired control surface and say so.
    out.status = SurfaceStatus::must_break;
    out.kernel_point = cp[0];
    for (int l = 0; l < o.depth; ++l) split_positions(topo.levels[l], out.positions);
    return;
  }
  out.status = SurfaceStatus::ok;
  out.kernel_point = kernel;
  Frame frame;
  build_frame(cp, kernel, o.containment_margin, frame);

  const bool fair = o.fairing != FairingOperator::none;
  for (int l = 1; l <= o.depth; ++l) {
    split_positions(topo.levels[l - 1], out.positions);
    if (!fair) continue;
    const bool finest = l == o.depth;
    const int passes = o.iterations_per_level + (finest ? o.final_iterations : 0);
    for (int it = 0; it < passes; ++it) {
      fair_pass(topo, l, o.depth - l, finest, false, frame, o, w, out);
      if (o.observer) o.observer(l, it, out.positions);
    }
  }
  // Final pass that moves nothing but projects every vertex into its cone with the margin, so
  // that vertices left on the control surface end strictly inside.
  fair_pass(topo, o.depth, 0, true, true, frame, o, w, out);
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
