#pragma once
// Internal to bubbles_geometry, not installed (cmake/install.cmake excludes it): the parts of
// the radial smoothing (radial_smoothing in fairing_pass.h; docs/fairing.md, "Smoothness, second
// round" and "Cost"), one algorithm family a file: the energy and slope kernels
// (radial_kernels.cpp), the descent (radial_descent.cpp), the sliver strips' interpolated radii
// (radial_slaving.cpp) and the set-up and guard around them (radial_pass.cpp).
#include <Eigen/Sparse>
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/fairing_pass.h"

namespace bubbles::geometry::internal {

/// The smallest radius a vertex may take, as a fraction of its cone's outer face (a bubble that
/// keeps a fifth of its cell's size along every ray cannot collapse through the kernel point).
inline constexpr double kMinRadius = 0.2;

/// The energy's data as structures of arrays, viewed in the workspace's scratch buffers (one
/// array per coordinate, so that the loops over triangles and edges read contiguous data and the
/// index tables of DepthPlan). Every vertex is c + r_i u_i with u_i fixed, so the area vector of
/// a triangle (i0, i1, i2), (p1 - p0) x (p2 - p0), is r1 r2 W0 + r2 r0 W1 + r0 r1 W2 with
/// W0 = u1 x u2, W1 = u2 x u0, W2 = u0 x u1: computed once a bubble, they leave three radii to
/// gather per triangle instead of nine coordinates, and the derivative by r0 is exactly
/// r2 W1 + r1 W2.
struct RadialState {
  int n, nt, ne;
  double cos_floor;
  const double* __restrict push;   // volume_weight / radius_max of each vertex (w.gradient)
  const double* __restrict wx[3];  // W_k of each triangle, by coordinate (w.proposed)
  const double* __restrict wy[3];
  const double* __restrict wz[3];
  // Per triangle t, nrm[4 t .. 4 t + 3]: its unit normal and 1 / |area vector| (w.face_normals).
  // Together rather than by coordinate: the edges and the slope read them at their neighbours'
  // indices, one 32-byte block a triangle instead of four cache lines.
  double* __restrict nrm;
  double* __restrict de;      // dE / dcos of each edge, 0 at or below the threshold (w.kedge)
  double* __restrict corner;  // each corner's part of dE / dr of its vertex (w.tri_grad)
  const int* __restrict tri;  // DepthPlan::tri_corner
  const int* __restrict side_edge;
  const int* __restrict side_nbr;
  const std::array<int, 2>* __restrict edge_tris;
  const int* __restrict vertex_corners;  // corner_stride slots a vertex
  int corner_stride;
  bool avx2;  // run the AVX2 kernels
};

/// The energy at the radii r (s.n of them). Keeps the unit triangle normals, inverse area-vector
/// lengths and dE / dcos of each edge in s's buffers for radial_slope. AVX2 or portable kernels
/// (RadialState::avx2), the same bits either way. Never throws, does not allocate; writes s's
/// buffers, so one state is for one thread.
double radial_energy(const RadialState& s, const double* __restrict r);
/// dE / dr at the radii r into out (s.n entries), valid right after radial_energy(s, r) with the
/// same r. As radial_energy otherwise.
void radial_slope(const RadialState& s, const double* __restrict r, double* __restrict out);

/// The dependent vertices' radii as a function of the others' (docs/fairing.md, "Collapsed hex
/// edges"): in the normalised frame, 1 / r of each dependent vertex is a weighted mean of 1 / r
/// over its ring (radial_slaving.cpp says why). Allocates (a small sparse LU), which only cells
/// with sliver control triangles pay.
struct SlavedRadii {
  int m = 0;                // dependent vertices
  std::vector<int> vertex;  // dependent vertex of each unknown
  std::vector<int> index;   // unknown of each vertex, -1 for the rest
  struct Link {
    int i, b;
    double w;
  };
  std::vector<Link> links;  // unknown i's part of free vertex b's 1 / r, weight w
  Eigen::VectorXd reg;      // the regularisation's part of the right-hand side
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver, transposed;  // the matrix and its transpose
  Eigen::VectorXd rhs, rho, g;                                      // scratch

  /// Sets the system up from the directions u (cell frame, by coordinate) and the start radii;
  /// false when it cannot be solved.
  bool build(const TopologyLevel& L, const std::vector<std::uint8_t>& dependent, const double* u,
             const double* radius, const Eigen::Matrix3d& normalising);
  /// Writes the dependent radii of r from its free ones, clamped into [kMinRadius, 1] r_max;
  /// false (r unchanged) on failure.
  bool apply(double* r, const double* r_max);
  /// With r from apply: moves the slope of the dependent radii onto the free ones they depend on
  /// (the chain rule through the interpolation; zero through a clamped radius) and zeroes the
  /// dependent ones.
  void chain(const double* r, const double* r_max, double* slope);
};

/// The refinement levels of the multilevel step scale (radial_descent.cpp): views of
/// work.hierarchy and of the topology, which must outlive it. levels == 0: the per-vertex scale
/// alone (a one-level mesh, as the adaptive refinement's).
struct RadialLevels {
  int levels = 0;                  // coarser levels used, top - levels .. top - 1
  int top = 0;                     // the finest level
  int count[kMaxDepth + 1] = {};   // vertices of each level
  int offset[kMaxDepth + 1] = {};  // each coarse level's entries in scale and work
  const VertexInfo* info = nullptr;
  double* scale = nullptr;  // each coarse vertex's step scale
  double* work = nullptr;   // the restricted slope, the same layout
};

/// The levels of topo with each coarse vertex's step scale from the start positions
/// out.positions (its shortest edge on that level, squared). Sizes work.hierarchy (allocates on
/// first use only). Never throws.
RadialLevels radial_levels(const SurfaceTopology& topo, const Surface& out, SurfaceWorkspace& work);

/// The entries of work.lbfgs that radial_descent uses for n radii.
std::size_t radial_descent_scratch(int n);

/// Reserves the radial smoothing's buffers in `work` for a mesh of at most `vertices` vertices,
/// `triangles` triangles and `edges` edges (the adaptive refinement's budget), so that no mesh
/// within them allocates later in steady steps (the hot path). Never throws but bad_alloc.
void reserve_radial(SurfaceWorkspace& work, int vertices, int triangles, int edges);

/// Minimises the energy of s over the radii in work.radius (bounds [kMinRadius, 1] r_max, from
/// work.radius_max; step scale work.precond, 0 for vertices the descent must not move), for at
/// most max_iterations iterations of projected L-BFGS (docs/fairing.md, "Radial smoothing"); the
/// dependent radii follow `slaved` (nullptr: none) at every trial. Leaves the radii in
/// work.radius, every one within its bounds; uses work.slope, search, radius_trial, lbfgs.
/// Returns the number of energy evaluations. Never throws; no allocation once warm.
int radial_descent(const RadialState& s, const RadialLevels& levels, int max_iterations,
                   SlavedRadii* slaved, SurfaceWorkspace& work);

}  // namespace bubbles::geometry::internal
