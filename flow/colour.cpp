#include "flow/colour.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/exceptions.h"

namespace bubbles::flow {
namespace {

// Piecewise-linear colour tables: stops (t, r, g, b) with increasing t from 0 to 1.
using Stop = std::array<double, 4>;
// viridis (matplotlib / R) at t = 0, 1/8, ..., 1 plus t = 240/255 for the dip of blue.
constexpr std::array<Stop, 10> kViridis = {{{0.0, 0.267004, 0.004874, 0.329415},
                                            {0.125, 0.278431, 0.176471, 0.482353},
                                            {0.25, 0.229739, 0.322361, 0.545706},
                                            {0.375, 0.172719, 0.448791, 0.557885},
                                            {0.5, 0.127568, 0.566949, 0.550556},
                                            {0.625, 0.157851, 0.683765, 0.501686},
                                            {0.75, 0.369214, 0.788888, 0.382914},
                                            {0.875, 0.678489, 0.863742, 0.189503},
                                            {240.0 / 255.0, 0.845561, 0.887322, 0.099702},
                                            {1.0, 0.993248, 0.906157, 0.143936}}};
// Moreland's diverging cool-warm map (matplotlib's coolwarm) at t = 0, 1/8, ..., 1.
constexpr std::array<Stop, 9> kCoolwarm = {{{0.0, 0.229806, 0.298718, 0.753683},
                                            {0.125, 0.383013, 0.509419, 0.917388},
                                            {0.25, 0.552953, 0.688929, 0.995376},
                                            {0.375, 0.722193, 0.813953, 0.976575},
                                            {0.5, 0.865395, 0.865410, 0.865396},
                                            {0.625, 0.958853, 0.769768, 0.678008},
                                            {0.75, 0.958003, 0.602842, 0.481776},
                                            {0.875, 0.869187, 0.378313, 0.300267},
                                            {1.0, 0.705673, 0.015556, 0.150233}}};

template <std::size_t N>
Vec3 lookup(const std::array<Stop, N>& table, double t) {
  std::size_t i = 0;
  while (i + 2 < N && t > table[i + 1][0]) ++i;
  const Stop& a = table[i];
  const Stop& b = table[i + 1];
  const double w = (t - a[0]) / (b[0] - a[0]);
  return Vec3((1 - w) * a[1] + w * b[1], (1 - w) * a[2] + w * b[2], (1 - w) * a[3] + w * b[3]);
}

}  // namespace

const char* to_string(ColourScalar scalar) {
  switch (scalar) {
    case ColourScalar::volume:
      return "volume";
    case ColourScalar::relative_volume:
      return "relative_volume";
    case ColourScalar::speed:
      return "speed";
  }
  return "?";
}

ColourScalar parse_colour_scalar(std::string_view name) {
  if (name == "volume") return ColourScalar::volume;
  if (name == "relative_volume" || name == "relative-volume") return ColourScalar::relative_volume;
  if (name == "speed") return ColourScalar::speed;
  throw InvalidInput("colour scalar '" + std::string(name) +
                     "' is unknown (expected volume, relative_volume or speed)");
}

double scalar_value(ColourScalar scalar, double volume, double initial_volume, double speed) {
  switch (scalar) {
    case ColourScalar::volume:
      return volume;
    case ColourScalar::relative_volume:
      return volume / initial_volume;
    case ColourScalar::speed:
      return speed;
  }
  return NAN;
}

ColourRange colour_range(double lo, double hi, double observed_min, double observed_max,
                         ColourScalar scalar) {
  return colour_range(lo, hi, observed_min, observed_max,
                      scalar == ColourScalar::relative_volume ? 1.0 : 0.0);
}

ColourRange colour_range(double lo, double hi, double observed_min, double observed_max,
                         double no_data) {
  if (std::isnan(lo) || std::isnan(hi)) {
    double a = observed_min, z = observed_max;
    if (!(a <= z)) a = z = no_data;
    if (std::isnan(lo)) lo = a;
    if (std::isnan(hi)) hi = z;
  }
  if (!(hi > lo)) {
    const double mid = 0.5 * (lo + hi), h = std::max(0.05 * std::abs(mid), 1e-9);
    lo = mid - h;
    hi = mid + h;
  }
  return {lo, hi};
}

Vec3 colour_map(double t, const std::string& name) {
  if (std::isnan(t)) throw InvalidInput("colour_map: t is NaN");
  t = std::clamp(t, 0.0, 1.0);
  if (name == "viridis") return lookup(kViridis, t);
  if (name == "coolwarm") return lookup(kCoolwarm, t);
  if (name == "grey" || name == "gray") return Vec3(t, t, t);
  throw InvalidInput("colour_map: unknown colour map '" + name +
                     "' (expected viridis, coolwarm or grey)");
}

Vec3 colour_of(double value, const ColourRange& range, const std::string& map) {
  if (!std::isfinite(value)) return Vec3::Constant(0.5);
  return colour_map((value - range.min) / (range.max - range.min), map);
}

}  // namespace bubbles::flow
