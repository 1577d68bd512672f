#pragma once
// Steady inviscid potential flow around a closed obstacle mesh by a constant-strength
// source-panel method on its triangles (Hess and Smith 1967), as in the paper's Fig. 12: a wing
// in a free stream (docs/flow.md).
//
//   v(p) = U + sum_j sigma_j grad Phi_j(p),   Phi_j(p) = -1/(4 pi) int_{T_j} dA(q) / |p - q|,
//
// i.e. triangle j carries a uniform source density sigma_j. The sigma_j make the normal velocity
// vanish at every panel centroid (the Neumann condition, collocation at the centroids); a flat
// panel induces sigma / 2 normal velocity on its own centroid's outer side. This is a dense
// N x N system, solved once at construction with Eigen's PartialPivLU.
//
// Panel influence: the exact closed form of the velocity induced by a flat triangle of unit
// source density (the vector form of Hess-Smith / Newman): the normal part is the solid angle
// the triangle subtends (Van Oosterom-Strackee), the in-plane part the sum over the three edges
// of edge-normal * ln((r_a + r_b + l) / (r_a + r_b - l)). Beyond `far_field_factor` panel
// diameters (longest edge) from the centroid the panel is replaced by a point source of the
// same total strength at its centroid; its dipole moment about the centroid is zero, so the
// error is the quadrupole term, relative error O((diameter / distance)^2). Measured worst case
// over random triangles (tests/flow/panel_flow_test.cpp): 1.1% of that panel's induced velocity
// at 4 diameters, 0.27% at 8. The switch makes the field jump by that much across the switch
// sphere; set far_field_factor to infinity for the exact (slower) formula everywhere.
//
// The field is defined everywhere outside the obstacle (unbounded bounds()); points inside or on
// the surface (Obstacle::inside, exact) are Validity::inside_obstacle with zero velocity. On the
// mesh's edges the velocity of constant-strength panels is log-singular (a property of the
// method, not of the flow); the argument of the log is clamped there so that the result stays
// finite.
//
// A zero free stream is allowed: sigma = 0 and the flow is zero everywhere outside.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flow/field.h"
#include "geometry/obstacle.h"

namespace bubbles::flow {

struct PanelFlowOptions {
  /// Largest panel count accepted. The dense system costs 8 N^2 bytes (200 MB at 5000) and
  /// O(N^3) time to factor (about 10 s at 5000 on one core); more is InvalidInput.
  int max_panels = 5000;
  /// The point-source approximation is used beyond this many panel diameters from a panel's
  /// centroid (see the file comment for its error). Must be >= 2 (may be infinity).
  double far_field_factor = 4;
};

class PanelPotentialFlow final : public VectorField {
 public:
  /// Solves for the panel strengths of `obstacle` (shared: erosion and splitting may use the
  /// same one) in `free_stream`. Throws InvalidInput (message starting "panel_flow '<name>'")
  /// for a null obstacle, a non-finite free stream, more than options.max_panels triangles,
  /// bad options, or a singular system.
  PanelPotentialFlow(std::shared_ptr<const geometry::Obstacle> obstacle, const Vec3& free_stream,
                     const PanelFlowOptions& options = {});
  /// Builds the Obstacle (validated: closed, outward, non self-intersecting; see Obstacle's
  /// constructor for its errors) from the mesh, then solves as above.
  PanelPotentialFlow(std::string name, std::vector<Vec3> positions,
                     std::vector<geometry::Tri> triangles, const Vec3& free_stream,
                     const PanelFlowOptions& options = {});

  /// Thread-safe const; O(panels) per point outside the obstacle.
  void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
              std::int64_t* hints = nullptr) const override;
  /// "panel_flow(mesh='<name>', panels=N, U=(x, y, z), residual=r)".
  std::string describe() const override;

  const geometry::Obstacle& obstacle() const { return *obstacle_; }
  const std::shared_ptr<const geometry::Obstacle>& obstacle_ptr() const { return obstacle_; }
  const Vec3& free_stream() const { return free_stream_; }
  const PanelFlowOptions& options() const { return options_; }
  std::size_t panel_count() const { return panels_.size(); }
  /// Source density of each triangle, in Obstacle::triangles() order.
  const std::vector<double>& sigma() const { return sigma_; }
  /// Largest |normal velocity| at a panel centroid after the solve, by the same influence
  /// coefficients the system was built from (so it measures the linear solve, not the
  /// discretisation), in velocity units.
  double neumann_residual() const { return residual_; }

  /// Velocity induced at `p` by unit source density on panel `j` alone, exact formula (no
  /// far-field switch); for tests. `p` must not be on the panel's edges.
  Vec3 panel_velocity_exact(std::size_t j, const Vec3& p) const;
  /// The same, by the far-field point-source approximation.
  Vec3 panel_velocity_far(std::size_t j, const Vec3& p) const;

  struct Panel {
    Vec3 v[3];       // corners
    Vec3 normal;     // outward unit normal
    Vec3 edge_n[3];  // in-plane outward unit normal of edge (v[k], v[k+1])
    double len[3];   // edge lengths
    Vec3 centroid;
    double area;
    double far2;  // squared switch distance to the point-source approximation
  };

 private:
  void solve();

  std::shared_ptr<const geometry::Obstacle> obstacle_;
  Vec3 free_stream_;
  PanelFlowOptions options_;
  std::vector<Panel> panels_;
  std::vector<double> sigma_;
  double residual_ = 0;
};

}  // namespace bubbles::flow
