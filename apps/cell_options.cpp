#include "apps/cell_options.h"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "geometry/exceptions.h"

namespace bubbles::apps {
namespace g = bubbles::geometry;

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw IoError("cannot read '" + path + "': not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "': no such file or not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* const kCellHelp =
    "cell (one of):\n"
    "  --cell \"x0 y0 z0 ... x7 y7 z7\"  24 numbers, corners in VTK hexahedron order\n"
    "  --cell-file FILE                a file holding those 24 numbers ('#' starts a comment)\n"
    "  --preset NAME                   cube | concave | twisted | thin | random  (default cube)\n"
    "  --seed S                        seed of the random preset (default 1)\n";

g::HexCell cell_from(Args& a) {
  const int given = a.has("cell") + a.has("cell-file") + a.has("preset");
  if (given > 1) throw InvalidInput("give only one of --cell, --cell-file and --preset");
  g::HexCell cell;
  if (a.has("cell")) {
    cell = g::parse_cell(a.str("cell", ""), "--cell");
  } else if (a.has("cell-file")) {
    const std::string path = a.str("cell-file", "");
    std::string text = read_text_file(path), clean;
    // Strip comments.
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      clean += line.substr(0, line.find('#')) + "\n";
    }
    cell = g::parse_cell(clean, path);
  } else {
    const int seed = a.integer("seed", 1, 0, 2000000000);
    cell = g::preset_cell(a.str("preset", "cube"), static_cast<std::uint64_t>(seed));
  }
  const g::CellCheck check = g::check_cell(cell);
  if (!check.ok()) throw InvalidCell(check.message);
  return cell;
}

g::SurfaceOptions surface_options_from(Args& a) {
  g::SurfaceOptions o;
  o.depth = a.integer("depth", o.depth, 0, g::kMaxDepth);
  o.fairing = g::parse_fairing_operator(a.str("fairing", "curvature-weighted"));
  o.iterations_per_level = a.integer("iterations", o.iterations_per_level, 0, 1000);
  o.final_iterations = a.integer("final-iterations", o.final_iterations, 0, 1000);
  o.finishing_pairs = a.integer("finishing-pairs", o.finishing_pairs, 0, 1000);
  const std::string frame = a.str("normalised-frame", "on");
  if (frame != "on" && frame != "off") {
    throw InvalidInput("--normalised-frame '" + frame + "': expected on or off");
  }
  o.normalised_frame = frame == "on";
  o.radial_iterations = a.integer("radial-iterations", o.radial_iterations, 0, 10000);
  o.radial_threshold_deg = a.number("radial-threshold", o.radial_threshold_deg, 0, 89.999);
  o.radial_volume_weight = a.number("radial-volume-weight", o.radial_volume_weight, 0, 100);
  o.radial_volume_weight_hard =
      a.number("radial-volume-weight-hard", o.radial_volume_weight_hard, 0, 100);
  o.radial_volume_floor = a.number("radial-volume-floor", o.radial_volume_floor, 0, 0.999999);
  o.radial_volume_weight_floor =
      a.number("radial-volume-weight-floor", o.radial_volume_weight_floor, 0, 100);
  o.refinish_rounds = a.integer("refinish-rounds", o.refinish_rounds, 0, 100);
  o.refinish_threshold_deg = a.number("refinish-threshold", o.refinish_threshold_deg, 0, 179.999);
  o.sliver_edge_ratio = a.number("sliver-edge-ratio", o.sliver_edge_ratio, 0, 0.5);
  o.lambda = a.number("lambda", o.lambda, 1e-9, 1 - 1e-9);
  const std::string hard = a.str("hard-rule", "reflex-hex-edges");
  if (hard == "reflex-hex-edges") {
    o.hard_rule = g::HardRule::reflex_hex_edges;
  } else if (hard == "concave-skeleton") {
    o.hard_rule = g::HardRule::concave_skeleton;
  } else if (hard == "none") {
    o.hard_rule = g::HardRule::none;
  } else {
    throw InvalidInput("--hard-rule '" + hard +
                       "': expected reflex-hex-edges, concave-skeleton or none");
  }
  o.hibernate_face_centres = !a.flag("no-hibernate");
  const bool asked_adaptive = a.flag("adaptive");
  o.adaptive = adaptive_options_from(a);
  if (asked_adaptive && o.depth < 1) {
    throw InvalidInput(
        "--adaptive needs --depth 1 or more (it refines the uniform surface of "
        "that depth; at depth 0 the surface is the control mesh)");
  }
  return o;
}

g::AdaptiveOptions adaptive_options_from(Args& a) {
  g::AdaptiveOptions o;
  const bool on = a.flag("adaptive"), off = a.flag("uniform");
  if (on && off) throw InvalidInput("--adaptive and --uniform: give one of them");
  o.enabled = !off;
  o.max_triangles = a.integer("max-triangles", o.max_triangles, 0, g::triangle_count(g::kMaxDepth));
  o.angle_threshold_deg = a.number("adaptive-threshold", o.angle_threshold_deg, 0, 179.999);
  o.rounds = a.integer("adaptive-rounds", o.rounds, 1, 8);
  o.radial_iterations = a.integer("adaptive-radial-iterations", o.radial_iterations, 0, 10000);
  return o;
}

const char* const kSurfaceOptionsHelp =
    "surface options:\n"
    "  --depth D              refinement depth 0..6, 48*4^D triangles (default 2)\n"
    "  --fairing OP           none | umbrella | curvature-weighted (default curvature-weighted)\n"
    "  --iterations N         fairing passes after each split (default 2)\n"
    "  --final-iterations N   extra passes at the finest level (default 0)\n"
    "  --finishing-pairs N    Taubin lambda|mu pairs of scale-dependent umbrella passes after\n"
    "                         them (default 2; 0 = the paper's schedule alone)\n"
    "  --normalised-frame on|off  fair in the cell's affinely normalised frame (default on)\n"
    "  --radial-iterations N  radial smoothing iterations at most after the finishing (default\n"
    "                         100, fewer once converged; 0 = off)\n"
    "  --radial-threshold A   neighbour angles below A degrees cost it nothing (default 10)\n"
    "  --radial-volume-weight W  its outward push (default 0.02)\n"
    "  --radial-volume-weight-hard W  the push instead for a cell with hard vertices (a reflex\n"
    "                         hex edge; default 0.04)\n"
    "  --radial-volume-floor F  a bubble under F of its cell's volume after it is smoothed\n"
    "                         again with the push below (default 0.8; 0 = off)\n"
    "  --radial-volume-weight-floor W  the push under the floor (default 0.025)\n"
    "  --refinish-rounds N    rounds of the finishing again, in the cell's frame, and the radial\n"
    "                         smoothing after it (default 1; 0 = off; docs/fairing.md)\n"
    "  --refinish-threshold A  refinish only bubbles bending above A degrees after the radial\n"
    "                         smoothing (default 20; 0 = every bubble)\n"
    "  --sliver-edge-ratio R  control triangles thinner than R (shortest over longest side) are\n"
    "                         slivers: their vertices move along rays only (default 0.05; 0 off)\n"
    "  --lambda L             umbrella damping, 0 < L < 1 (default 0.5)\n"
    "  --hard-rule R          reflex-hex-edges | concave-skeleton | none (default "
    "reflex-hex-edges)\n"
    "  --no-hibernate         let face centres move at every level\n"
    "  --uniform              uniform depth only: 48*4^D triangles, no adaptive subdivision\n"
    "  --adaptive             refine where the surface bends after the uniform depth (the\n"
    "                         default at depth 1 or more; docs/adaptive-subdivision.md)\n"
    "  --max-triangles N      adaptive triangle budget (default 0: twice the uniform count,\n"
    "                         1536 at depth 2)\n"
    "  --adaptive-threshold A refine edges whose neighbour angle exceeds A degrees (default 20)\n"
    "  --adaptive-rounds N    refinement rounds, 1..8 (default 3)\n"
    "  --adaptive-radial-iterations N  radial smoothing steps on the refined surface (default "
    "400)\n";

void print_report(std::ostream& os, const g::VerifyReport& r) {
  os << "verification: " << r.verdict() << "\n"
     << "  vertices outside " << r.vertices_outside << ", on boundary " << r.vertices_on_boundary
     << ", triangles crossing the boundary " << r.triangles_crossing << ", self-intersecting pairs "
     << r.self_intersecting_pairs << "\n";
}

std::string metrics_json(const g::SurfaceMetrics& m, const g::VerifyReport& r,
                         const g::Surface& s) {
  std::ostringstream j;
  j << std::setprecision(10);
  j << "{\n  \"volume\": " << m.volume << ",\n  \"bounding_volume\": " << m.bounding_volume
    << ",\n  \"volume_ratio\": " << m.volume_ratio
    << ",\n  \"aspect_ratio\": " << m.axes.aspect_ratio << ",\n  \"extents\": ["
    << m.axes.extents[0] << ", " << m.axes.extents[1] << ", " << m.axes.extents[2]
    << "],\n  \"mean_dihedral_deg\": " << m.smooth.mean_dihedral_deg
    << ",\n  \"p95_dihedral_deg\": " << m.smooth.p95_dihedral_deg
    << ",\n  \"max_dihedral_deg\": " << m.smooth.max_dihedral_deg
    << ",\n  \"willmore\": " << m.smooth.willmore << ",\n  \"status\": \""
    << (s.status == g::SurfaceStatus::ok ? "ok" : "must_break")
    << "\",\n  \"moves\": " << s.stats.moves
    << ",\n  \"moves_shortened\": " << s.stats.moves_shortened
    << ",\n  \"moves_reverted\": " << s.stats.moves_reverted
    << ",\n  \"refinish_rounds\": " << s.stats.refinish_rounds
    << ",\n  \"volume_floor\": " << (s.stats.volume_floor ? "true" : "false")
    << ",\n  \"verdict\": \"" << r.verdict()
    << "\",\n  \"valid\": " << (r.valid() ? "true" : "false") << "\n}\n";
  return j.str();
}

}  // namespace bubbles::apps
