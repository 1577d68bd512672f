// The uniform surface's last stages after the finishing (docs/fairing.md, "Radial smoothing",
// "Refinishing" and "The volume floor"): the radial smoothing in the cell's frame, the
// refinishing rounds on a surface that still bends above their threshold, and a larger outward
// push for one that lost too much of its cell's volume. Every stage is a pass of fairing_pass.h
// or the radial smoothing, so the cones and the orientation guard hold throughout.
#include <cmath>
#include <limits>

#include "geometry/fairing_pass.h"
#include "geometry/metrics.h"

namespace bubbles::geometry::internal {

void triangle_areas(const std::vector<Vec3>& p, const std::vector<Tri>& tris,
                    std::vector<Vec3>& area, std::vector<double>& length) {
  area.resize(tris.size());
  length.resize(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& q = tris[t];
    area[t] = (p[q[1]] - p[q[0]]).cross(p[q[2]] - p[q[0]]);
    length[t] = area[t].norm();
  }
}

double smallest_neighbour_cosine(const std::vector<Vec3>& p, const std::vector<Tri>& tris,
                                 const std::vector<std::array<int, 2>>& edge_triangles,
                                 std::vector<Vec3>& area, std::vector<double>& length) {
  triangle_areas(p, tris, area, length);
  double smallest = 1;
  for (const std::array<int, 2>& two : edge_triangles) {
    smallest = std::min(smallest, area_cosine(area, length, two[0], two[1]));
  }
  return smallest;
}

void finishing_pass(const SurfaceTopology& topo, const DepthPlan& plan, int i, const Frame& f,
                    const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  const bool last = i == 2 * o.finishing_pairs - 1;
  const double step = i % 2 == 0 ? o.finishing_lambda : o.finishing_mu;
  fair_pass(topo, plan, PassPlan::finishing_pass(o.depth, step, last), f, o, w, out);
}

RadialFinish smooth_radially(const SurfaceTopology& topo, const DepthPlan& plan, Frame& cell_frame,
                             double det_floor, bool rays, double push, double bounding_volume,
                             const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  radial_smoothing(topo, plan, cell_frame, det_floor, o, o.radial_iterations, push, w, out);
  double smallest_cosine = std::numeric_limits<double>::quiet_NaN();
  if (o.refinish_rounds > 0 && o.refinish_threshold_deg > 0) {
    smallest_cosine = smallest_neighbour_cosine(out.positions, topo.finest().triangles,
                                                plan.edge_triangles, w.area, w.area_length);
  }
  const bool refinish = o.refinish_rounds > 0 &&
                        (o.refinish_threshold_deg == 0 ||
                         smallest_cosine < std::cos(o.refinish_threshold_deg * (M_PI / 180.0)));
  if (refinish) {
    smallest_cosine = std::numeric_limits<double>::quiet_NaN();
    if (rays) add_dependent_rays(topo, plan.cone, w.fixed, cell_frame);
    out.stats.refinish_rounds = o.refinish_rounds;
    for (int round = 0; round < o.refinish_rounds; ++round) {
      for (int i = 0; i < 2 * o.finishing_pairs; ++i) {
        finishing_pass(topo, plan, i, cell_frame, o, w, out);
      }
      radial_smoothing(topo, plan, cell_frame, det_floor, o, o.radial_iterations, push, w, out);
    }
  }
  if (o.radial_volume_floor > 0 && o.radial_volume_weight_floor > push &&
      enclosed_volume(out.positions, topo.finest().triangles) <
          o.radial_volume_floor * bounding_volume) {
    push = o.radial_volume_weight_floor;
    out.stats.volume_floor = true;
    smallest_cosine = std::numeric_limits<double>::quiet_NaN();
    radial_smoothing(topo, plan, cell_frame, det_floor, o, o.radial_iterations, push, w, out);
  }
  return {push, smallest_cosine};
}

}  // namespace bubbles::geometry::internal
