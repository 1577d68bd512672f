// `bubbles fairing-study`: fairing operators compared over many random cells of every kind.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/cell_options.h"
#include "apps/commands.h"
#include "geometry/exceptions.h"
#include "geometry/loop_reference.h"
#include "geometry/topology.h"
#include "io/atomic_file.h"

namespace bubbles::apps {
namespace g = bubbles::geometry;

namespace {

// The paper's two operators on its schedule alone (no finishing, normalised frame or radial
// smoothing); the finishing alone as it was the default before the normalised frame and the
// radial smoothing (5 pairs, docs/fairing.md); then the default settings, without and with
// adaptive subdivision.
struct Config {
  const char* name;
  g::FairingOperator op;
  int finishing_pairs;
  bool normalised_frame;
  int radial_iterations;
  bool adaptive;
};
constexpr int kConfigs = 5;

struct Row {
  std::string op, kind;
  int depth = 0, cells = 0, contained = 0, self_free = 0, must_break = 0, loop_leaves = 0;
  double volume_ratio = 0, mean_dihedral = 0, max_dihedral = 0, willmore = 0, loop_dist = 0,
         max_loop_dist = 0, micros = 0;
  std::vector<double> maxes, p95s, ratios;  // per bubble, for the medians
};

// The element at rank floor(q n) of the sorted values (q = 0.5: the median as the study has
// always taken it).
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}
double median(const std::vector<double>& v) {
  return quantile(v, 0.5);
}

std::vector<int> parse_depths(const std::string& text) {
  std::vector<int> depths;
  std::stringstream ss(text);
  for (std::string t; std::getline(ss, t, ',');) {
    char* end = nullptr;
    const long d = std::strtol(t.c_str(), &end, 10);
    if (end == t.c_str() || *end || d < 0 || d > 4) {
      throw InvalidInput("--depths '" + text + "': expected depths 0..4 separated by commas");
    }
    depths.push_back(static_cast<int>(d));
  }
  return depths;
}

std::vector<g::CellKind> parse_kinds(const std::string& text) {
  if (text == "all") return {g::kCellKinds.begin(), g::kCellKinds.end()};
  std::vector<g::CellKind> kinds;
  std::stringstream ss(text);
  for (std::string t; std::getline(ss, t, ',');) {
    try {
      kinds.push_back(g::parse_cell_kind(t));
    } catch (const InvalidInput&) {
      std::string names;
      for (g::CellKind k : g::kCellKinds)
        names += (names.empty() ? "" : ", ") + std::string(g::to_string(k));
      throw InvalidInput("--kinds '" + text + "': '" + t + "' is not a cell kind (" + names +
                         ", or all)");
    }
  }
  if (kinds.empty()) throw InvalidInput("--kinds '" + text + "': no cell kind named");
  return kinds;
}

// One bubble of every configuration for each of n cells of `kind`: the rows' sums and samples.
void study_kind(int depth, g::CellKind kind, int n, int seed, const Config (&configs)[kConfigs],
                const g::AdaptiveOptions& adaptive, std::vector<Row>& rows) {
  const auto& tris = g::surface_topology(depth).finest().triangles;
  Row r_ops[kConfigs];
  for (int k = 0; k < kConfigs; ++k) {
    r_ops[k].op = configs[k].name;
    r_ops[k].kind = std::string(g::to_string(kind));
    r_ops[k].depth = depth;
  }
  int loop_leaves = 0;
  g::SurfaceWorkspace w;
  g::Surface s;
  for (int i = 0; i < n; ++i) {
    const g::HexCell cell = g::random_cell(kind, static_cast<std::uint64_t>(seed) * 1000003u + i);
    g::Vec3 lo = cell.corners[0], hi = cell.corners[0];
    for (const auto& p : cell.corners) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double diag = (hi - lo).norm();
    const auto limit = g::loop_limit_positions(cell, depth);
    if (!g::verify_surface(limit, tris, cell, {0, false}).contained()) ++loop_leaves;
    for (int k = 0; k < kConfigs; ++k) {
      g::SurfaceOptions o;
      o.depth = depth;
      o.fairing = configs[k].op;
      o.finishing_pairs = configs[k].finishing_pairs;
      o.normalised_frame = configs[k].normalised_frame;
      o.radial_iterations = configs[k].radial_iterations;
      o.adaptive = adaptive;
      o.adaptive.enabled = configs[k].adaptive;
      const auto t0 = std::chrono::steady_clock::now();
      g::make_surface(cell, o, w, s);
      const auto t1 = std::chrono::steady_clock::now();
      Row& r = r_ops[k];
      r.micros += std::chrono::duration<double, std::micro>(t1 - t0).count();
      ++r.cells;
      if (s.status != g::SurfaceStatus::ok) ++r.must_break;
      const auto& st = g::surface_triangles(s);
      const g::VerifyReport rep = g::verify_surface(s.positions, st, cell);
      r.contained += rep.contained();
      r.self_free += rep.self_intersecting_pairs == 0;
      const g::SurfaceMetrics m = g::surface_metrics(s.positions, st, cell);
      r.volume_ratio += m.volume_ratio;
      r.mean_dihedral += m.smooth.mean_dihedral_deg;
      r.max_dihedral = std::max(r.max_dihedral, m.smooth.max_dihedral_deg);
      r.willmore += m.smooth.willmore;
      r.maxes.push_back(m.smooth.max_dihedral_deg);
      r.p95s.push_back(m.smooth.p95_dihedral_deg);
      r.ratios.push_back(m.volume_ratio);
      const double hd = g::hausdorff_distance(s.positions, st, limit, tris) / diag;
      r.loop_dist += hd;
      r.max_loop_dist = std::max(r.max_loop_dist, hd);
    }
  }
  for (Row& r : r_ops) {
    r.loop_leaves = loop_leaves;
    rows.push_back(r);
  }
}

void write_tables(const std::vector<Row>& rows, const std::string& out,
                  const std::string& summary) {
  std::ostringstream csv, md;
  csv << "operator,depth,kind,cells,containment_rate,self_intersection_rate,must_break_rate,"
         "volume_ratio,mean_dihedral_deg,max_dihedral_deg,willmore,hausdorff_to_loop_limit,"
         "max_hausdorff_to_loop_limit,loop_leaves_rate,us_per_bubble,median_max_dihedral_deg,"
         "median_p95_dihedral_deg,median_volume_ratio,p90_max_dihedral_deg\n";
  md << "| operator | depth | kind | cells | contained | self-intersecting | volume ratio | "
        "median volume ratio | median max angle (deg) | p90 of max angle (deg) | median p95 "
        "angle (deg) | mean "
        "dihedral (deg) | max dihedral (deg) | Willmore | Hausdorff to Loop limit / diag | Loop "
        "leaves volume | us/bubble |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:"
        "|---:|---:|---:|---:|---:|\n";
  csv << std::setprecision(6);
  md << std::fixed;
  for (const Row& r : rows) {
    const double c = r.cells;
    csv << r.op << "," << r.depth << "," << r.kind << "," << r.cells << "," << r.contained / c
        << "," << (r.cells - r.self_free) / c << "," << r.must_break / c << ","
        << r.volume_ratio / c << "," << r.mean_dihedral / c << "," << r.max_dihedral << ","
        << r.willmore / c << "," << r.loop_dist / c << "," << r.max_loop_dist << ","
        << r.loop_leaves / c << "," << r.micros / c << "," << median(r.maxes) << ","
        << median(r.p95s) << "," << median(r.ratios) << "," << quantile(r.maxes, 0.9) << "\n";
    md << "| " << r.op << " | " << r.depth << " | " << r.kind << " | " << r.cells << " | "
       << std::setprecision(1) << 100.0 * r.contained / c << "% | "
       << 100.0 * (r.cells - r.self_free) / c << "% | " << std::setprecision(3)
       << r.volume_ratio / c << " | " << median(r.ratios) << " | " << std::setprecision(1)
       << median(r.maxes) << " | " << quantile(r.maxes, 0.9) << " | " << median(r.p95s) << " | "
       << r.mean_dihedral / c << " | " << r.max_dihedral << " | " << r.willmore / c << " | "
       << std::setprecision(4) << r.loop_dist / c << " | " << std::setprecision(1)
       << 100.0 * r.loop_leaves / c << "% | " << r.micros / c << " |\n";
  }
  io::write_file_atomically(out, csv.str());
  io::write_file_atomically(summary, md.str());
  std::cout << md.str() << "wrote " << out << " and " << summary << "\n";
}

}  // namespace

int run_fairing_study(Args& a) {
  if (a.flag("help")) {
    std::cout
        << "usage: bubbles fairing-study [--cells N] [--seed S] [--depths 2,3] [--kinds all]\n"
           "                             [adaptive options] --out table.csv [--summary FILE.md]\n\n"
           "For each fairing operator and depth (umbrella and curvature-weighted on the paper's "
           "schedule,\nthe finishing alone (an earlier default), \"uniform\": normalised frame, "
           "finishing and\nradial smoothing at uniform depth, and \"adaptive\", the default: the "
           "same with adaptive\nsubdivision), over N random cells of each "
           "kind\n(geometry::kCellKinds): containment and self-intersection rates (exact), "
           "volume ratio,\nsmoothness (medians of each bubble's largest and 95th-percentile "
           "neighbour angle),\nHausdorff distance to the Loop limit surface (relative to the "
           "cell's diagonal), how often the\nLoop surface leaves the bounding volume, and time "
           "per bubble. Writes CSV and a Markdown\nsummary (default: the CSV path with .md).\n\n"
           "  --kinds K,K,...        the cell kinds studied (default all: convex, concave, thin,\n"
           "                         twisted, needle, sheared, reflex, slab, concave-two)\n"
           "adaptive options (the \"adaptive\" row; defaults as for bubbles surface):\n"
           "  --max-triangles N  --adaptive-threshold A  --adaptive-rounds N\n"
           "  --adaptive-radial-iterations N\n";
    return 0;
  }
  const int n = a.integer("cells", 100, 1, 1000000);
  const int seed = a.integer("seed", 1, 0, 2000000000);
  const std::string out = a.str("out", "");
  std::string summary = a.str("summary", "");
  const std::vector<int> depths = parse_depths(a.str("depths", "2,3"));
  const std::vector<g::CellKind> kinds = parse_kinds(a.str("kinds", "all"));
  const g::AdaptiveOptions adaptive = adaptive_options_from(a);
  a.reject_unknown("fairing-study");
  if (out.empty()) throw InvalidInput("fairing-study needs --out table.csv");
  if (summary.empty()) {
    summary = out.size() > 4 && out.substr(out.size() - 4) == ".csv"
                  ? out.substr(0, out.size() - 4) + ".md"
                  : out + ".md";
  }
  const g::SurfaceOptions d;
  const Config configs[kConfigs] = {
      {"umbrella", g::FairingOperator::umbrella, 0, false, 0, false},
      {"curvature-weighted", g::FairingOperator::curvature_weighted, 0, false, 0, false},
      {"finishing-only", g::FairingOperator::curvature_weighted, 5, false, 0, false},
      {"uniform", d.fairing, d.finishing_pairs, d.normalised_frame, d.radial_iterations, false},
      {"adaptive", d.fairing, d.finishing_pairs, d.normalised_frame, d.radial_iterations, true}};
  std::vector<Row> rows;
  for (int depth : depths) {
    for (g::CellKind kind : kinds) {
      study_kind(depth, kind, n, seed, configs, adaptive, rows);
      std::cerr << "fairing-study: depth " << depth << " " << g::to_string(kind) << " done\n";
    }
  }
  write_tables(rows, out, summary);
  return 0;
}

}  // namespace bubbles::apps
