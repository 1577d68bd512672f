#pragma once
// The bubble surface of a cell (paper section 2): control mesh, 1-to-4 split to a depth and
// fairing, with containment in the cell's bounding volume and no self-penetration enforced
// during fairing. See docs/fairing.md for how each ambiguous point of the paper was read.
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/topology.h"

namespace bubbles::geometry {

enum class FairingOperator : std::uint8_t {
  none,                ///< split only: the refined control mesh (the bounding volume's boundary)
  umbrella,            ///< eqs. 1-2: p += lambda * U(p)
  curvature_weighted,  ///< eqs. 3-7: p += alpha * beta * gamma * C(p)  (the paper's operator)
};
std::string_view to_string(FairingOperator op);
/// Parses "none", "umbrella" or "curvature-weighted"; throws InvalidInput otherwise.
FairingOperator parse_fairing_operator(std::string_view name);

/// Which skeleton vertices are hard (never move).
enum class HardRule : std::uint8_t {
  reflex_hex_edges,  ///< skeleton vertices on a hex edge whose control dihedral is reflex
  concave_skeleton,  ///< the literal reading: skeleton vertices on any reflex control edge
  none,              ///< no hard vertices (containment is still enforced)
};

/// Adaptive subdivision after the uniform surface (the paper's future work; docs/fairing.md
/// "Adaptive subdivision"). On by default (docs/adaptive-subdivision.md, "The default"); turned
/// off, uniform depth keeps the paper's counts, 48 * 4^d. At depth 0 and with fairing none the
/// surface is always the uniform one. When on, the faired uniform surface of `depth` is refined
/// where it bends: the two triangles of every edge whose neighbour angle exceeds
/// angle_threshold_deg are split 1-to-4, their neighbours closed without T-junctions (a triangle
/// with one split side is bisected, one with two or three is split 1-to-4), for up to `rounds`
/// rounds and at most max_triangles triangles; then the radial smoothing runs on the refined
/// surface. The refined surface is kept only when its largest neighbour angle is not above the
/// uniform one's; otherwise the bubble stays uniform. Vertices 0..vertex_count(depth) - 1 keep
/// their uniform indices, so traces by vertex keep working.
struct AdaptiveOptions {
  bool enabled = true;
  /// Triangle budget: 0 (the default) is twice the uniform count of `depth` (1,536 at depth 2);
  /// otherwise at least the uniform count.
  int max_triangles = 0;
  /// Edges whose neighbour angle is above this are refined; in [0, 180).
  double angle_threshold_deg = 20;
  /// Refinement rounds; each can split a triangle made by the one before. 1..8.
  int rounds = 3;
  /// Radial smoothing iterations at most on the refined surface (radial_threshold_deg and
  /// radial_volume_weight as for the uniform one); 0..10000. Four times the uniform surface's:
  /// most refined meshes converge within 100, slabs and reflex edges take up to 400
  /// (docs/adaptive-subdivision.md, "Iterations").
  int radial_iterations = 400;
};

struct SurfaceOptions {
  /// Refinement depth d: 48 * 4^d triangles. 0..kMaxDepth.
  int depth = 2;
  FairingOperator fairing = FairingOperator::curvature_weighted;
  /// Jacobi fairing passes after each split (multilevel: levels 1..depth are faired).
  int iterations_per_level = 2;
  /// Extra passes at the finest level, where the paper's gamma = k-bar moves little.
  int final_iterations = 0;
  /// Finishing at the finest level after the passes above (not in the paper, docs/fairing.md):
  /// this many pairs of scale-dependent umbrella passes (neighbours weighted by 1 / edge length),
  /// one shrinking by finishing_lambda and one inflating by finishing_mu, Taubin's lambda|mu
  /// smoothing. It removes the creases the coarse levels leave without shrinking the bubble.
  /// 0 gives the paper's schedule alone. Same cones and guard as every pass.
  int finishing_pairs = 2;
  double finishing_lambda = 0.5;  ///< 0 < lambda < 1
  double finishing_mu = -0.53;    ///< -1 < mu < -lambda (Taubin's condition for no shrinkage)
  /// Run the schedule and the finishing in the cell's affinely normalised frame (not in the
  /// paper, docs/fairing.md "The normalised frame"): the control polyhedron mapped by the inverse
  /// square root of its second moments, so that a slab, a needle or a sheared cell is faired as
  /// the cube-like cell it is an affine image of, then mapped back. An affine map keeps
  /// containment and non-penetration, so the guarantees below hold unchanged.
  bool normalised_frame = true;
  /// Radial smoothing after the finishing (not in the paper, docs/fairing.md "Radial
  /// smoothing"): at most this many descent iterations (projected L-BFGS; it stops earlier once
  /// converged, after about 30 on cube-like cells) that move every vertex along its ray from the
  /// kernel point only, lowering the angles between neighbouring triangles' normals above
  /// radial_threshold_deg, and pushing outward with radial_volume_weight. A move along a ray
  /// keeps a vertex in its cone and every triangle facing away from the kernel point, so the
  /// guarantees below hold unchanged. 0 turns it off.
  int radial_iterations = 100;
  double radial_threshold_deg = 10;    ///< angles below this cost nothing; in [0, 90)
  double radial_volume_weight = 0.02;  ///< outward push against the smoothing; >= 0
  /// The outward push instead of radial_volume_weight for a cell whose hard rule pins vertices
  /// (a reflex hex edge, under reflex_hex_edges): they may only move inward and pull the surface
  /// around the valley in with them, which costs volume (docs/fairing.md, "Reflex edges'
  /// volume"). 0..100.
  double radial_volume_weight_hard = 0.04;
  /// The volume floor (not in the paper, docs/fairing.md "The volume floor"): a uniform surface
  /// that encloses less than this fraction of its cell's bounding volume after the radial
  /// smoothing and the refinishing is smoothed radially again from there, and refined, with the
  /// outward push radial_volume_weight_floor where that is larger than the cell's. The issue's
  /// target ratio; needs radial_iterations > 0; 0 turns it off. In [0, 1).
  double radial_volume_floor = 0.8;
  double radial_volume_weight_floor = 0.025;  ///< the push under the floor; 0..100
  /// Rounds of the finishing and the radial smoothing again after the radial smoothing (not in
  /// the paper, docs/fairing.md "Refinishing"): the finishing's pairs, now in the cell's frame
  /// and so with the real geometry's tangential moves, then the radial smoothing from there. The
  /// passes keep the cones and the orientation guard, so the guarantees below hold unchanged;
  /// the observer is not called for them. Needs radial_iterations > 0. 0..100; 0 turns it off.
  /// Measured: smoother slabs, reflex and twisted cells at about 1.3 times the time of a cell
  /// that is not refinished.
  int refinish_rounds = 1;
  /// Refinish only a surface whose largest neighbour angle after the radial smoothing is above
  /// this (most cube-like cells are not); 0 refinishes every surface. In [0, 180).
  double refinish_threshold_deg = 20;
  /// Collapsed hex edges (not in the paper, docs/fairing.md "Collapsed hex edges"): a control
  /// triangle whose shortest side is below this fraction of its longest is a sliver (a nearly
  /// collapsed hex edge, a face collapsed to a segment). The vertices born on slivers move only
  /// along their rays from the kernel point during the passes, and in the radial smoothing their
  /// radii are interpolated from their neighbours' instead of descended. Needs the radial
  /// smoothing; 0 turns it off. In [0, 0.5].
  double sliver_edge_ratio = 0.05;
  /// Damping lambda of the umbrella operator (eq. 2), 0 < lambda < 1.
  double lambda = 0.5;
  /// Face centres (hibernate vertices) join only the passes of the finest level.
  bool hibernate_face_centres = true;
  HardRule hard_rule = HardRule::reflex_hex_edges;
  /// Relative margin kept from the bounding volume's boundary: every vertex ends strictly
  /// inside, by at least this fraction of its distance to the kernel point. Files hold float64
  /// positions (io/mesh_io.h), so exported bubbles verify as contained; a float32 file needs the
  /// larger margin of geometry::float32_margin (geometry/float_margin.h).
  double containment_margin = 1e-6;
  /// Adaptive subdivision after the uniform surface (depth 1 or more); on by default.
  AdaptiveOptions adaptive;
  /// Called after every pass of the schedule and the finishing (not the radial smoothing) with
  /// the level, the pass index and the positions in the cell's frame (the first
  /// levels[level].n_vertices are live). For studies and tests; empty by default.
  std::function<void(int level, int pass, const std::vector<Vec3>& positions)> observer;
};

/// Outcome of building one bubble surface.
enum class SurfaceStatus : std::uint8_t {
  ok,          ///< faired; contained and non-self-intersecting by construction
  must_break,  ///< no kernel point: the bounding volume is not star-shaped; the surface is
               ///< the unfaired control surface (on the bounding volume's boundary, so not
               ///< strictly contained) and the cell should be broken down (paper section 4)
};

struct SurfaceStats {
  int moves = 0;            ///< vertex moves attempted
  int moves_shortened = 0;  ///< moves shortened to stay in the vertex's cone
  int moves_reverted = 0;   ///< moves undone to keep every triangle facing away from the kernel
  /// Refinishing rounds run: 0 when the surface stayed below refinish_threshold_deg.
  int refinish_rounds = 0;
  /// Smoothed radially again under radial_volume_floor, with radial_volume_weight_floor.
  bool volume_floor = false;
};

/// A bubble surface: positions indexed like `surface_topology(depth).finest()`, followed for an
/// adaptive surface by the vertices its refinement added.
struct Surface {
  int depth = 0;
  std::vector<Vec3> positions;
  /// An adaptive surface's own triangles (outward-oriented) and texture coordinates per triangle
  /// corner; both empty for a uniform surface, whose triangles are its depth's topology's. Use
  /// surface_triangles() and surface_tex_coords(), which give the right ones either way.
  std::vector<Tri> triangles;
  std::vector<std::array<Vec2, 3>> tex_coords;
  Vec3 kernel_point = Vec3::Zero();  ///< point the surface is star-shaped around
  SurfaceStatus status = SurfaceStatus::ok;
  SurfaceStats stats;
};

/// The triangles of `s`: its own if it is adaptive, else those of surface_topology(s.depth).
/// Thread-safe; the reference lives as long as `s` (or the process, for the shared topology).
const std::vector<Tri>& surface_triangles(const Surface& s);
/// The texture coordinates of `s` per triangle corner, like surface_triangles().
const std::vector<std::array<Vec2, 3>>& surface_tex_coords(const Surface& s);
/// True for a surface made with adaptive subdivision (it has its own triangles).
inline bool is_adaptive(const Surface& s) {
  return !s.triangles.empty();
}

namespace internal {
struct AdaptiveScratch;  // geometry/adaptive_refine.cpp
}

/// Scratch memory reused across bubbles so that the per-bubble path does not allocate once warm.
struct SurfaceWorkspace {
  /// The adaptive refinement's meshes and tables, made on its first use by this workspace.
  std::shared_ptr<internal::AdaptiveScratch> adaptive;
  std::vector<Vec3> proposed, candidate, relative, normals, face_normals;
  std::vector<double> scale, kedge;
  std::vector<std::uint8_t> fixed, bad;
  std::vector<int> todo, changed;
  // The normalised frame: the refined control positions in the cell's frame and in the
  // normalised one.
  std::vector<Vec3> control_cell, control_normalised;
  // The radial smoothing.
  std::vector<Vec3> direction, gradient, tri_grad;
  std::vector<double> radius, radius_max, radius_start, radius_trial, search, precond, slope, lbfgs,
      hierarchy;
  // The refinishing test's triangle area vectors and their lengths.
  std::vector<Vec3> area;
  std::vector<double> area_length;
};

/// Throws InvalidInput naming the first value of `options` outside its documented range; the
/// adaptive values only when adaptive.enabled. make_surface runs it
/// first; front ends that take options from users (the Python module) run it to report them
/// before any work. Pure; thread-safe.
void validate_surface_options(const SurfaceOptions& options);

/// Builds the faired surface of `cell` into `out` (reusing its memory).
/// Promises: out.positions has vertex_count(depth) entries; if status == ok, every vertex lies
/// strictly inside the cell's bounding volume, every triangle lies inside it and the surface
/// does not intersect itself. Throws InvalidCell for degenerate / inverted cells and
/// InvalidInput for bad options. Does not run the (exact, slower) twisted-cell test; call
/// check_cell first for untrusted cells.
void make_surface(const HexCell& cell, const SurfaceOptions& options, SurfaceWorkspace& work,
                  Surface& out);
Surface make_surface(const HexCell& cell, const SurfaceOptions& options = {});

/// The refined control mesh (fairing none, no margin): every vertex on the bounding volume.
std::vector<Vec3> refined_control_positions(const HexCell& cell, int depth);

/// Per vertex of the finest level: hard (1) / hibernate (2) / soft (0), as the fairing used it.
std::vector<std::uint8_t> vertex_roles(const HexCell& cell, const SurfaceOptions& options);

/// A point from which every control triangle faces outward (a kernel point of the bounding
/// volume), or false when there is none. Tries centroids first, then a small LP.
bool find_kernel_point(const std::array<Vec3, kControlVertices>& control, Vec3& kernel);

}  // namespace bubbles::geometry
