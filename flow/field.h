#pragma once
// A steady vector field sampled in batches: one virtual call for many points, never one per
// point, and every point answers whether there is valid data there (outside the domain, inside
// an obstacle or blanked is invalid, never a silent zero).
#include <cstddef>
#include <cstdint>
#include <string>

#include "geometry/types.h"

namespace bubbles::flow {

using geometry::Vec3;

enum class Validity : std::uint8_t {
  valid,
  outside_domain,   ///< beyond the field's domain (an open boundary or the grid's extent)
  inside_obstacle,  ///< inside a solid the field knows about (e.g. the sphere of Stokes flow)
  blanked,          ///< masked by the data (PLOT3D IBLANK = 0)
};
const char* to_string(Validity v);

/// Axis-aligned bounds of a field's domain (infinite for unbounded analytic fields).
struct Bounds {
  Vec3 lo = Vec3::Constant(-INFINITY), hi = Vec3::Constant(INFINITY);
  bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

class VectorField {
 public:
  virtual ~VectorField() = default;
  /// Velocity at each of the `n` points. `velocity[i]` is meaningful only where
  /// `validity[i] == Validity::valid`; elsewhere it is set to zero. `hints`, when not null, is
  /// an array of n per-point cache slots (e.g. the grid cell a point was last found in) that a
  /// field may read and update to speed up the next call for the same points; initialise them
  /// to -1. Thread-safe for concurrent calls with distinct output and hint arrays.
  virtual void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
                      std::int64_t* hints = nullptr) const = 0;
  virtual Bounds bounds() const { return {}; }
  /// One line naming the field and its parameters, for logs and errors.
  virtual std::string describe() const = 0;
};

}  // namespace bubbles::flow
