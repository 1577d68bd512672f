#pragma once
// Internal to bubbles_geometry, not installed (cmake/install.cmake excludes it): one fairing pass
// of make_surface and the containment frame that keeps every vertex in its home cone. A pass is
// three steps: propose (the fairing operator), project into the cones, orientation guard
// (docs/fairing.md, "Containment and non-penetration: guaranteed by construction").
// geometry/surface.cpp holds the schedule that runs the passes.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/surface.h"
#include "geometry/topology.h"
#include "geometry/types.h"

namespace bubbles::geometry::internal {

/// The fairing role of a vertex, as vertex_roles() reports it: hard vertices never move,
/// hibernate ones (face centres) wait for the finest level. Used as bit flags. kDependent (not
/// reported by vertex_roles) marks the vertices of sliver control triangles
/// (mark_sliver_vertices): held to their rays from the kernel point during the passes
/// (add_dependent_rays), their radii follow the other vertices' in the radial smoothing.
enum Role : std::uint8_t { kSoft = 0, kHard = 1, kHibernate = 2, kDependent = 4 };

/// Largest absolute coordinate of v. Pure.
inline double max_abs(const Vec3& v) {
  return v.cwiseAbs().maxCoeff();
}

/// Cone of each control element seen from the kernel point: the containment frame.
/// Every home cone (control vertex, edge or triangle) is one 3x3 pair: the cone coordinates of
/// q are s = M (q - c) (rows a kind does not have are zero) and the point of coordinates s is
/// c + D s, so that projection is the same branch-free code for every vertex.
struct Cone {
  double m[9];  // rows of M
  double d[9];  // columns of D: the control vertices - c
};
inline constexpr int kCones = kControlVertices + kControlEdges + kControlTriangles;
/// Index into Frame::cones of the cone of a home element (VertexInfo::home_kind, home). Pure.
inline int cone_index(HomeKind kind, int home) {
  return kind == HomeKind::vertex ? home
         : kind == HomeKind::edge ? kControlVertices + home
                                  : kControlVertices + kControlEdges + home;
}

/// The containment frame of one bubble: kernel point, cones, margin and guard threshold.
struct Frame {
  Vec3 c;
  std::array<Cone, kCones> cones;
  double margin;
  double det_floor;  // orientation determinants at or below this are treated as flipped
  // The passes' cone of each vertex when some vertices are held to a ray (add_dependent_rays):
  // entry v indexes cones, or rays at kCones + i. Empty: the home cones of DepthPlan::cone.
  std::vector<int> vertex_cone;
  std::vector<Cone> rays;
  // The linear part of the normalised frame's map (docs/fairing.md, "The normalised frame"),
  // the identity without it: the radial smoothing interpolates the dependent vertices there.
  Eigen::Matrix3d normalising = Eigen::Matrix3d::Identity();
  const Cone& cone(int k) const { return k < kCones ? cones[k] : rays[k - kCones]; }
};

/// The point of cone k near q: q's cone coordinates clamped to >= 0 and scaled to sum to at most
/// cap = 1 - margin (the outer face). Written with selects rather than branches. out may be q.
inline void project(const Cone& k, const double* c, double cap, const double* q, double* out) {
  const double wx = q[0] - c[0], wy = q[1] - c[1], wz = q[2] - c[2];
  double s[3];
  for (int i = 0; i < 3; ++i) {
    const double si = (k.m[3 * i] * wx + k.m[3 * i + 1] * wy) + k.m[3 * i + 2] * wz;
    s[i] = si > 0 ? si : 0.0;
  }
  const double sum = (s[0] + s[1]) + s[2];
  const double shrink = sum > cap ? cap / sum : 1.0;
  for (int i = 0; i < 3; ++i) s[i] *= shrink;
  for (int j = 0; j < 3; ++j) {
    out[j] = c[j] + ((s[0] * k.d[j] + s[1] * k.d[3 + j]) + s[2] * k.d[6 + j]);
  }
}

/// Builds the frame of control positions `cp` around the kernel point `c` (a point every control
/// triangle faces away from, find_kernel_point) with relative containment `margin` in [0, 0.1].
/// Never throws, does not allocate; thread-safe (reads only the shared depth-0 topology).
void build_frame(const std::array<Vec3, kControlVertices>& cp, const Vec3& c, double margin,
                 Frame& f);

/// Marks with kDependent in `roles` (indexed like topo's finest level) every vertex born in a
/// sliver control triangle, on one of its edges or at one of its vertices; a sliver is a control
/// triangle whose shortest side is below `ratio` times its longest, in the frame f (its cones'
/// columns are the control vertices relative to f.c). The fan triangles beside a
/// nearly collapsed hex edge and those of a face collapsed to a segment are slivers
/// (docs/fairing.md, "Collapsed hex edges"). Returns the number marked; none if ratio <= 0.
int mark_sliver_vertices(const SurfaceTopology& topo, const Frame& f, double ratio,
                         std::vector<std::uint8_t>& roles);

/// Gives every kDependent vertex of `roles` the ray from f.c through its refined control
/// position as its cone in the passes (Frame::vertex_cone, rays), its home cone's cone_index in
/// `home_cone` otherwise: the fairing then moves it toward or away from the kernel point only,
/// so its direction stays the control mesh's, whose rows across a sliver strip line up. The
/// ray lies in the home cone, so containment holds as before. Clears them when none is marked.
void add_dependent_rays(const SurfaceTopology& topo, const std::vector<int>& home_cone,
                        const std::vector<std::uint8_t>& roles, Frame& f);

/// Per-level facts the passes look up for every vertex, built once per depth (depth_plan in
/// surface.cpp).
struct LevelPlan {
  std::vector<double> inv_valence;  // 1 / ring size of each vertex
  // Edges at each vertex in increasing edge index (the order a scatter over the edge list
  // would add them in), with the vertex at their other end.
  std::vector<int> edge_offsets, vertex_edges, edge_other;
};
struct DepthPlan {
  std::vector<LevelPlan> levels;
  std::vector<int> cone;  // cone_index of each vertex's home
  // The two triangles of each edge of the finest level (the radial smoothing's edge angles).
  std::vector<std::array<int, 2>> edge_triangles;
  // The radial smoothing's index tables of the finest level, as structures of arrays (entry
  // k * n_triangles + t is about corner or side k of triangle t): the corner's vertex, the edge
  // of side k (corners k, k + 1) and the triangle across it; and per vertex the entries
  // k * n_triangles + t of its corners in increasing t, corner_stride slots a vertex (the
  // largest valence), unused slots holding 3 * n_triangles.
  std::vector<int> tri_corner, tri_side_edge, tri_side_nbr, vertex_corners;
  int corner_stride = 0;
};

/// What a pass does to the vertices that may move.
enum class PassKind : std::uint8_t {
  schedule,     ///< a pass of the paper's multilevel schedule with SurfaceOptions::fairing
  finishing,    ///< a Taubin lambda|mu step of the scale-dependent umbrella (docs/fairing.md)
  margin_only,  ///< moves nothing: takes every vertex, frozen ones too, to its cone's margin
};

/// One fairing pass. Build it with the factories, which are the schedule's only three kinds.
struct PassPlan {
  PassKind kind = PassKind::schedule;
  int level = 0;           ///< mesh level the pass works on: 1..depth (0: a depth-0 margin pass)
  int levels_to_come = 0;  ///< d of the paper's gamma (eq. 7): depth - level
  /// At the finest level: hibernate vertices (face centres) move too.
  bool finest_level = false;
  /// The last pass that moves vertices, standing in for the margin pass: frozen vertices go to
  /// their cone's margin too and the vertices the guard shortens are projected again. A
  /// margin_only pass places every vertex with the margin but does not project the guard's
  /// shortened points, so it is false there.
  bool stands_in_for_margin = false;
  double step = 0;  ///< finishing: the signed step, finishing_lambda or finishing_mu

  static PassPlan schedule_pass(int level, int depth, bool stands_in_for_margin) {
    return {PassKind::schedule, level, depth - level, level == depth, stands_in_for_margin, 0.0};
  }
  static PassPlan finishing_pass(int depth, double step, bool stands_in_for_margin) {
    return {PassKind::finishing, depth, 0, true, stands_in_for_margin, step};
  }
  static PassPlan margin_pass(int depth) {
    return {PassKind::margin_only, depth, 0, true, false, 0.0};
  }
};

/// One Jacobi pass over level pass.level of `out.positions`: proposals from the operator
/// (every move computed from the previous positions), projection of each into its vertex's
/// cone, then the orientation guard, which halves (three times) and then undoes the moves of the
/// vertices of triangles that would no longer face away from the kernel point. Promises: every
/// vertex of the level stays in its home cone, moved ones within the frame's margin unless the
/// guard shortened them (frozen ones stay put, or go to the margin with stands_in_for_margin or
/// margin_only); a triangle that faced away from frame.c before the pass still does; out.stats
/// counts the moves, shortenings and reversions. `work` must be sized by make_surface for topo's
/// depth (work.fixed holds the roles, work.bad is all zero and stays so); its candidate buffer
/// is swapped into out.positions. Never throws and does not allocate; thread-safe for distinct
/// `work` and `out` (the rest is only read).
void fair_pass(const SurfaceTopology& topo, const DepthPlan& plan, const PassPlan& pass,
               const Frame& frame, const SurfaceOptions& options, SurfaceWorkspace& work,
               Surface& out);

/// The radial smoothing after the finishing (docs/fairing.md, "Radial smoothing"): every vertex
/// of the finest level keeps its direction from frame.c and only its distance r changes, by at
/// most options.radial_iterations iterations of projected L-BFGS on the energy sum over edges of
/// max(0, cos(radial_threshold) - cos(angle))^2 (the angle between the normals of the edge's two
/// triangles) minus volume_weight * sum(r / r_max), with r in [0.2, 1] * r_max, r_max the
/// radius at which the vertex reaches its cone's margin. Hard vertices move too (inward: they
/// start on the boundary).
/// Promises: every vertex stays in its home cone within the margin (so the surface stays inside
/// the bounding volume), and no triangle's determinant about frame.c ends at or below
/// `det_floor` unless it started there (moving a vertex along its ray from c scales the
/// determinants of its triangles by a positive factor, so the surface stays a radial graph and
/// free of self-intersection). Vertices with kDependent in work.fixed (sliver control triangles,
/// mark_sliver_vertices) are not descended: their radii are interpolated from the others' at
/// every step (docs/fairing.md, "Collapsed hex edges"); only such cells allocate (a small sparse
/// system). Sizes its own buffers in `work`; never throws; thread-safe for distinct `work` and
/// `out`.
/// `max_iterations` is options.radial_iterations for the uniform surface and
/// options.adaptive.radial_iterations for an adaptive one; `volume_weight` is the cell's
/// outward push (radial_volume_weight_for); the other radial settings are options'.
void radial_smoothing(const SurfaceTopology& topo, const DepthPlan& plan, const Frame& frame,
                      double det_floor, const SurfaceOptions& options, int max_iterations,
                      double volume_weight, SurfaceWorkspace& work, Surface& out);

/// The area vector (p1 - p0) x (p2 - p0) of every triangle of `tris` at the positions p, and its
/// length, into `area` and `length` (resized; no allocation within their capacity).
void triangle_areas(const std::vector<Vec3>& p, const std::vector<Tri>& tris,
                    std::vector<Vec3>& area, std::vector<double>& length);
/// The cosine of the angle between the area vectors of triangles a and b (triangle_areas
/// first), clamped to [-1, 1]; -1 (180 degrees) when one is degenerate.
inline double area_cosine(const std::vector<Vec3>& area, const std::vector<double>& length, int a,
                          int b) {
  const double l = length[a] * length[b];
  if (!(l > 0)) return -1.0;
  return std::clamp(area[a].dot(area[b]) / l, -1.0, 1.0);
}
/// The cosine of a surface's largest neighbour angle: the smallest area_cosine over the
/// triangle pairs of `edge_triangles` (1 when there are none). The one measure the refinishing
/// test and the adaptive refinement share, so that they agree to the bit. `area` and `length`
/// are scratch, as for triangle_areas.
double smallest_neighbour_cosine(const std::vector<Vec3>& p, const std::vector<Tri>& tris,
                                 const std::vector<std::array<int, 2>>& edge_triangles,
                                 std::vector<Vec3>& area, std::vector<double>& length);

/// Pass i (0 .. 2 finishing_pairs - 1) of the finishing's lambda|mu pairs in the frame f; the
/// last one also applies the margin. As fair_pass otherwise.
void finishing_pass(const SurfaceTopology& topo, const DepthPlan& plan, int i, const Frame& f,
                    const SurfaceOptions& options, SurfaceWorkspace& work, Surface& out);

/// The uniform surface's stages after the finishing, in the cell's frame (radial_finish.cpp;
/// docs/fairing.md): the radial smoothing with the outward push `volume_weight`; then, when the
/// surface's largest neighbour angle is above options.refinish_threshold_deg, the refinishing
/// rounds (`rays`: the passes held sliver vertices to rays, which the cell frame gets too); then,
/// when it encloses less than options.radial_volume_floor times `bounding_volume`, the radial
/// smoothing again from there with options.radial_volume_weight_floor if that is larger.
/// Returns the push the surface ended with, which the adaptive refinement goes on with, and the
/// surface's smallest neighbour cosine where the threshold test measured it on the finished
/// surface (neither stage ran after it). Same promises as radial_smoothing; does not allocate
/// once `work` is warm.
struct RadialFinish {
  double volume_weight;
  double smallest_cosine;  ///< NaN when not measured on the finished surface
};
RadialFinish smooth_radially(const SurfaceTopology& topo, const DepthPlan& plan, Frame& cell_frame,
                             double det_floor, bool rays, double volume_weight,
                             double bounding_volume, const SurfaceOptions& options,
                             SurfaceWorkspace& work, Surface& out);

/// The radial smoothing's outward push for a cell whose vertex roles are `roles`
/// (compute_roles): options.radial_volume_weight_hard when any vertex is hard, else
/// options.radial_volume_weight. Pure; thread-safe.
double radial_volume_weight_for(const SurfaceOptions& options,
                                const std::vector<std::uint8_t>& roles);

/// Which code runs the radial smoothing's energy and slope: AVX2 where the processor has it
/// (decided at run time, so the library runs on any x86-64), or the portable code. Both give the
/// same bits, which RadialSmoothing.Avx2AndPortableKernelsGiveTheSameBubbles checks. Process-wide;
/// for tests and benchmarks.
enum class RadialKernels : std::uint8_t { automatic, portable };
void set_radial_kernels(RadialKernels kernels);
/// Whether radial_smoothing runs the AVX2 kernels now.
bool radial_kernels_avx2();

}  // namespace bubbles::geometry::internal
