// `bubbles surface`: the bubble of one cell, its metrics, its exact verdict and its file.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/cell_options.h"
#include "apps/commands.h"
#include "geometry/exceptions.h"
#include "geometry/float_margin.h"
#include "geometry/topology.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace bubbles::apps {
namespace g = bubbles::geometry;

int run_surface(Args& a) {
  if (a.flag("help")) {
    std::cout << "usage: bubbles surface [cell] [surface options] [--out FILE.off|FILE.ply] "
                 "[--ascii] [--float32] [--metrics FILE.json]\n\n"
                 "Builds the bubble of one cell, prints its metrics and the exact verification "
                 "verdict, and\nwrites it (PLY binary unless --ascii; colours show how far each "
                 "vertex moved from the\ncontrol surface; PLY texture coordinates per face "
                 "corner). Positions are written as\nfloat64 (exact); --float32 writes floats "
                 "and widens the margin to float32's spacing of the\ncoordinates. The file is "
                 "verified exactly as written: a surface that does not verify as it\nwould be "
                 "written (a cell too small or too far out for the precision) is not written.\n"
                 "Exit 0 if the surface verifies, 2 if not.\n\n"
              << kCellHelp << kSurfaceOptionsHelp;
    return 0;
  }
  const g::HexCell cell = cell_from(a);
  g::SurfaceOptions o = surface_options_from(a);
  const std::string out = a.str("out", "");
  const std::string metrics_path = a.str("metrics", "");
  const bool ascii = a.flag("ascii");
  const io::PositionPrecision precision =
      a.flag("float32") ? io::PositionPrecision::float32 : io::PositionPrecision::float64;
  a.reject_unknown("surface");
  if (!a.positional.empty()) throw InvalidInput("unexpected argument '" + a.positional[0] + "'");

  g::Surface s = g::make_surface(cell, o);
  std::string unrepresentable;
  if (precision == io::PositionPrecision::float32) {
    g::SurfaceWorkspace work;
    const double needed = g::fit_for_float32(cell, o, work, s);
    if (needed > g::kMaxContainmentMargin) {
      std::ostringstream m;
      m << "the cell is too small or too far from the origin for float32 (it needs a margin of "
        << needed << " of its size; at most " << g::kMaxContainmentMargin << "): write float64";
      unrepresentable = m.str();
    }
  }
  const auto& tris = g::surface_triangles(s);
  const g::SurfaceMetrics m = g::surface_metrics(s.positions, tris, cell);
  // The verdict is that of the positions as the file holds them (float32: rounded).
  const g::VerifyReport r = g::verify_surface(io::as_written(s.positions, precision), tris, cell);
  if (unrepresentable.empty() && !r.valid()) {
    unrepresentable = precision == io::PositionPrecision::float32
                          ? "the surface does not verify after rounding to float32: write float64"
                          : "the surface does not verify";
  }
  std::cout << std::setprecision(6) << "bubble: depth " << o.depth
            << (g::is_adaptive(s) ? " adaptive" : "") << ", " << s.positions.size()
            << " vertices, " << tris.size() << " triangles, fairing "
            << g::to_string(o.fairing) << "\n"
            << "  status "
            << (s.status == g::SurfaceStatus::ok ? "ok"
                                                 : "must_break (the cell "
                                                   "is not star-shaped: "
                                                   "break it down)")
            << "\n  volume " << m.volume << " of bounding volume " << m.bounding_volume
            << " (ratio " << m.volume_ratio << ")\n  principal extents " << m.axes.extents[0] << " "
            << m.axes.extents[1] << " " << m.axes.extents[2] << ", aspect ratio "
            << m.axes.aspect_ratio << "\n  dihedral angles mean " << m.smooth.mean_dihedral_deg
            << " deg, 95% " << m.smooth.p95_dihedral_deg << " deg, max "
            << m.smooth.max_dihedral_deg << " deg; Willmore energy " << m.smooth.willmore
            << "\n  moves " << s.stats.moves << ", shortened " << s.stats.moves_shortened
            << ", reverted " << s.stats.moves_reverted << "; refinishing rounds "
            << s.stats.refinish_rounds << (s.stats.volume_floor ? ", under the volume floor" : "")
            << "\n";
  print_report(std::cout, r);
  if (!out.empty() && !unrepresentable.empty()) {
    std::cout << "not written: " << out << ": " << unrepresentable << "\n";
  } else if (!out.empty()) {
    io::ExportOptions eo;
    eo.binary = !ascii;
    eo.precision = precision;
    const auto control = g::refined_control_positions(cell, o.depth);
    eo.scalar.assign(s.positions.size(), 0.0);
    double top = 0;
    for (std::size_t v = 0; v < control.size(); ++v) {
      eo.scalar[v] = (s.positions[v] - control[v]).norm();
      top = std::max(top, eo.scalar[v]);
    }
    // Vertices added by adaptive subdivision have no control position: each shows the mean of
    // its neighbours made before it (it is the midpoint of an edge between two of them).
    std::vector<double> sum(s.positions.size(), 0.0);
    std::vector<int> count(s.positions.size(), 0);
    std::vector<std::vector<int>> earlier(s.positions.size());
    for (const g::Tri& t : tris) {
      for (int k = 0; k < 3; ++k) {
        const int v = t[k], u = t[(k + 1) % 3];
        if (static_cast<std::size_t>(std::max(u, v)) >= control.size()) {
          earlier[std::max(u, v)].push_back(std::min(u, v));
        }
      }
    }
    for (std::size_t v = control.size(); v < s.positions.size(); ++v) {
      for (int u : earlier[v]) {
        sum[v] += eo.scalar[u];
        ++count[v];
      }
      eo.scalar[v] = count[v] > 0 ? sum[v] / count[v] : 0.0;
    }
    eo.scalar_min = 0;
    eo.scalar_max = top > 0 ? top : 1;
    io::write_surface(out, s, eo);
    std::cout << "wrote " << out << "\n";
  }
  if (!metrics_path.empty()) {
    io::write_file_atomically(metrics_path, metrics_json(m, r, s));
    std::cout << "wrote " << metrics_path << "\n";
  }
  return r.valid() && s.status == g::SurfaceStatus::ok && unrepresentable.empty() ? 0 : 2;
}

}  // namespace bubbles::apps
