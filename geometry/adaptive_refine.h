#pragma once
// Internal to bubbles_geometry, not installed (cmake/install.cmake excludes it): the adaptive
// subdivision of make_surface (SurfaceOptions::adaptive; docs/fairing.md, "Adaptive
// subdivision"). It refines the finished uniform surface where it bends, red-green and without
// T-junctions, then runs the radial smoothing on the refined surface, keeping containment and
// non-penetration by the same argument as the uniform surface.
#include "geometry/fairing_pass.h"
#include "geometry/surface.h"

namespace bubbles::geometry::internal {

/// Throws InvalidInput when options.adaptive is enabled with values outside their documented
/// ranges (at depth 0 make_surface does not refine, so the values are unused but still checked).
void validate_adaptive(const SurfaceOptions& options);

/// Refines `out`, the finished uniform surface of topo's depth (status ok, every vertex in its
/// home cone of `frame`, the frame of the cell around out.kernel_point), as
/// SurfaceOptions::adaptive says, and runs the radial smoothing on the result.
/// Promises: out.positions keeps its first vertex_count(depth) vertices' indices (their
/// positions change only by the smoothing) and appends the new ones; out.triangles and
/// out.tex_coords hold the refined surface (at most adaptive.max_triangles triangles, each inside
/// the control triangle its parent lay in, no T-junctions); every vertex stays in its home cone
/// within the margin and every triangle's determinant about frame.c stays above det_floor, so the
/// surface is inside the bounding volume and free of self-intersection. When nothing bends above
/// the threshold, or when the refined and smoothed surface's largest neighbour angle is above
/// the uniform one's, the surface stays uniform (triangles empty, positions as they came), so
/// it is never rougher than the uniform surface by that measure. Never throws; reuses
/// work.adaptive's memory; thread-safe for distinct `work` and `out`.
/// `volume_weight` is the radial smoothing's outward push for the cell (radial_volume_weight_for).
/// `uniform_smallest_cosine` is smallest_neighbour_cosine of `out` where the caller measured it
/// (smooth_radially), NaN otherwise: at or above the threshold's cosine nothing bends, and the
/// surface stays uniform without its edges being built (the same result, sooner).
void refine_adaptively(const SurfaceTopology& topo, const Frame& frame, double det_floor,
                       double volume_weight, double uniform_smallest_cosine,
                       const SurfaceOptions& options, SurfaceWorkspace& work, Surface& out);

}  // namespace bubbles::geometry::internal
