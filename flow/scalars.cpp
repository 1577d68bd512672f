#include "flow/scalars.h"

#include <cmath>
#include <limits>
#include <string>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"

namespace bubbles::flow {

double volume(const geometry::HexCell& cell) {
  return geometry::bounding_volume(cell);
}

double relative_volume(const geometry::HexCell& cell, double v0) {
  if (!std::isfinite(v0) || !(v0 > 0))
    throw InvalidInput("relative_volume: reference volume " + std::to_string(v0) +
                       " must be finite and > 0");
  return volume(cell) / v0;
}

double mean_speed(const VectorField& field, const geometry::HexCell& cell) {
  Vec3 velocity[8];
  Validity validity[8];
  field.sample(cell.corners.data(), 8, velocity, validity);
  double sum = 0;
  int count = 0;
  for (int c = 0; c < 8; ++c)
    if (validity[c] == Validity::valid) {
      sum += velocity[c].norm();
      ++count;
    }
  return count ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace bubbles::flow
