#pragma once
// What the one-cell commands (surface, verify, fairing-study) share: the cell and surface options
// and how a verdict and metrics are reported.
#include <iosfwd>
#include <string>

#include "apps/commands.h"
#include "geometry/hex_cell.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"

namespace bubbles::apps {

/// Help text of the cell options (--cell, --cell-file, --preset, --seed).
extern const char* const kCellHelp;
/// Help text of the surface options (--depth, --fairing, ...).
extern const char* const kSurfaceOptionsHelp;

/// The whole text of a regular file; IoError naming it otherwise.
std::string read_text_file(const std::string& path);
/// The cell the options name (default the cube preset); InvalidInput / InvalidCell otherwise.
geometry::HexCell cell_from(Args& a);
/// SurfaceOptions from the options, defaults as in geometry/surface.h.
geometry::SurfaceOptions surface_options_from(Args& a);
/// The adaptive subdivision options alone (--adaptive, --uniform, --max-triangles,
/// --adaptive-threshold, --adaptive-rounds, --adaptive-radial-iterations), defaults as in
/// geometry/surface.h (on; --uniform turns it off); InvalidInput naming the option for a value
/// out of range or for both --adaptive and --uniform.
geometry::AdaptiveOptions adaptive_options_from(Args& a);
/// The verdict and its counts, two lines.
void print_report(std::ostream& os, const geometry::VerifyReport& r);
/// The metrics, status and verdict as a JSON object.
std::string metrics_json(const geometry::SurfaceMetrics& m, const geometry::VerifyReport& r,
                         const geometry::Surface& s);

}  // namespace bubbles::apps
