#pragma once
// Colouring bubbles, in one place for every output (PLY and VTP files, PNG frames, the window):
// which bubble scalar colours, its value for a bubble, the colour range rule and the colour maps
// (a dataset's point array at the vertices, flow/point_arrays.h, is coloured by the same rule).
// Below io and viewer so that both use the same rule (docs/architecture.md).
#include <cstdint>
#include <string>
#include <string_view>

#include "geometry/types.h"

namespace bubbles::flow {

using geometry::Vec3;

/// The per-bubble scalar that colours a bubble.
enum class ColourScalar : std::uint8_t { volume, relative_volume, speed };

/// "volume", "relative_volume" or "speed".
const char* to_string(ColourScalar scalar);
/// Parses the names of to_string (and "relative-volume"); throws InvalidInput otherwise.
ColourScalar parse_colour_scalar(std::string_view name);

/// The value of `scalar` for a bubble with this volume, reference volume and mean corner speed:
/// volume, volume / initial_volume, or speed (NaN when the bubble has no valid speed sample).
double scalar_value(ColourScalar scalar, double volume, double initial_volume, double speed);

/// A colour range [min, max] with max > min.
struct ColourRange {
  double min = 0, max = 1;
};

/// The one range rule: NaN ends are taken from the finite values seen (`observed_min`,
/// `observed_max`; when none was seen, `no_data`); then an empty or inverted range is widened
/// about its middle by 5% of it (at least 1e-9) each way. For any value coloured, a bubble's
/// scalar or a point array at the vertices (flow/point_arrays.h).
ColourRange colour_range(double requested_min, double requested_max, double observed_min,
                         double observed_max, double no_data = 0);
/// The rule above for a bubble scalar: `no_data` is 1 for relative volume, 0 otherwise.
ColourRange colour_range(double requested_min, double requested_max, double observed_min,
                         double observed_max, ColourScalar scalar);

/// RGB in [0, 1] of the colour map `name` ("viridis", "coolwarm", "grey"/"gray") at t (clamped
/// to [0, 1]). Throws InvalidInput for a NaN t or an unknown map. Thread-safe.
Vec3 colour_map(double t, const std::string& name = "viridis");

/// The colour of `value` in `range` through `map`; mid grey for a non-finite value (no data).
Vec3 colour_of(double value, const ColourRange& range, const std::string& map);

}  // namespace bubbles::flow
