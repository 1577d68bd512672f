#include "apps/commands.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/loop_reference.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace bubbles::apps {
namespace g = bubbles::geometry;

namespace {
const std::set<std::string> kFlags = {"help", "ascii", "no-hibernate", "quiet"};

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "': no such file or not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kCellHelp =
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
  return o;
}

const char* kSurfaceOptionsHelp =
    "surface options:\n"
    "  --depth D              refinement depth 0..6, 48*4^D triangles (default 2)\n"
    "  --fairing OP           none | umbrella | curvature-weighted (default curvature-weighted)\n"
    "  --iterations N         fairing passes after each split (default 2)\n"
    "  --final-iterations N   extra passes at the finest level (default 0)\n"
    "  --lambda L             umbrella damping, 0 < L < 1 (default 0.5)\n"
    "  --hard-rule R          reflex-hex-edges | concave-skeleton | none (default "
    "reflex-hex-edges)\n"
    "  --no-hibernate         let face centres move at every level\n";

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
    << ",\n  \"moves_reverted\": " << s.stats.moves_reverted << ",\n  \"verdict\": \""
    << r.verdict() << "\",\n  \"valid\": " << (r.valid() ? "true" : "false") << "\n}\n";
  return j.str();
}

// Merges vertices with bit-identical positions (a PLY written with texture seams repeats them)
// so the verifier sees one closed surface. Returns how many were merged.
int weld_identical_vertices(io::MeshData& mesh) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(mesh.positions.size());
  std::vector<g::Vec3> kept;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const g::Vec3& p = mesh.positions[v];
    const auto [it, inserted] =
        index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(kept.size()));
    if (inserted) kept.push_back(p);
    remap[v] = it->second;
  }
  const int merged = static_cast<int>(mesh.positions.size() - kept.size());
  for (g::Tri& t : mesh.triangles) {
    for (int& i : t) i = remap[i];
  }
  mesh.positions = std::move(kept);
  return merged;
}

}  // namespace

Args Args::parse(int argc, char** argv) {
  Args a;
  for (int i = 0; i < argc; ++i) {
    std::string t = argv[i];
    if (t.rfind("--", 0) == 0) {
      std::string name = t.substr(2), value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        a.values_[name] = value;
      } else if (kFlags.count(name)) {
        a.flags_[name] = true;
      } else {
        if (i + 1 >= argc) throw InvalidInput("option --" + name + " needs a value");
        a.values_[name] = argv[++i];
      }
    } else {
      a.positional.push_back(t);
    }
  }
  return a;
}

bool Args::flag(const std::string& name) {
  used_[name] = true;
  return flags_.count(name) > 0;
}

std::string Args::str(const std::string& name, const std::string& fallback) {
  used_[name] = true;
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

int Args::integer(const std::string& name, int fallback, int lo, int hi) {
  used_[name] = true;
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end != '\0') {
    throw InvalidInput("--" + name + " '" + it->second + "' is not an integer");
  }
  if (v < lo || v > hi) {
    throw InvalidInput("--" + name + " " + it->second + " is out of range " + std::to_string(lo) +
                       ".." + std::to_string(hi));
  }
  return static_cast<int>(v);
}

double Args::number(const std::string& name, double fallback, double lo, double hi) {
  used_[name] = true;
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw InvalidInput("--" + name + " '" + it->second + "' is not a number");
  }
  if (v < lo || v > hi) {
    std::ostringstream m;
    m << "--" << name << " " << it->second << " is out of range [" << lo << ", " << hi << "]";
    throw InvalidInput(m.str());
  }
  return v;
}

void Args::reject_unknown(const std::string& command) const {
  for (const auto& [k, v] : values_) {
    if (!used_.count(k)) throw InvalidInput("unknown option --" + k + " for '" + command + "'");
  }
  for (const auto& [k, v] : flags_) {
    if (!used_.count(k)) throw InvalidInput("unknown option --" + k + " for '" + command + "'");
  }
}

int run_surface(Args& a) {
  if (a.flag("help")) {
    std::cout << "usage: bubbles surface [cell] [surface options] [--out FILE.off|FILE.ply] "
                 "[--ascii] [--metrics FILE.json]\n\n"
                 "Builds the bubble of one cell, prints its metrics and the exact verification "
                 "verdict, and\nwrites it (PLY binary unless --ascii; colours show how far each "
                 "vertex moved from the\ncontrol surface). Exit 0 if the surface verifies, 2 "
                 "if not.\n\n"
              << kCellHelp << kSurfaceOptionsHelp;
    return 0;
  }
  const g::HexCell cell = cell_from(a);
  const g::SurfaceOptions o = surface_options_from(a);
  const std::string out = a.str("out", "");
  const std::string metrics_path = a.str("metrics", "");
  const bool ascii = a.flag("ascii");
  a.reject_unknown("surface");
  if (!a.positional.empty()) throw InvalidInput("unexpected argument '" + a.positional[0] + "'");

  const g::Surface s = g::make_surface(cell, o);
  const g::SurfaceTopology& topo = g::surface_topology(o.depth);
  const auto& tris = topo.finest().triangles;
  const g::SurfaceMetrics m = g::surface_metrics(s.positions, tris, cell);
  const g::VerifyReport r = g::verify_surface(s.positions, tris, cell);
  std::cout << std::setprecision(6) << "bubble: depth " << o.depth << ", "
            << topo.finest().n_vertices << " vertices, " << tris.size() << " triangles, fairing "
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
            << ", reverted " << s.stats.moves_reverted << "\n";
  print_report(std::cout, r);
  if (!out.empty()) {
    io::ExportOptions eo;
    eo.binary = !ascii;
    const auto control = g::refined_control_positions(cell, o.depth);
    eo.scalar.resize(s.positions.size());
    double top = 0;
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      eo.scalar[v] = (s.positions[v] - control[v]).norm();
      top = std::max(top, eo.scalar[v]);
    }
    eo.scalar_min = 0;
    eo.scalar_max = top > 0 ? top : 1;
    io::write_surface(out, topo, s.positions, eo);
    std::cout << "wrote " << out << "\n";
  }
  if (!metrics_path.empty()) {
    io::write_file_atomically(metrics_path, metrics_json(m, r, s));
    std::cout << "wrote " << metrics_path << "\n";
  }
  return r.valid() && s.status == g::SurfaceStatus::ok ? 0 : 2;
}

int run_verify(Args& a) {
  if (a.flag("help")) {
    std::cout << "usage: bubbles verify MESH [cell]\n\n"
                 "Exact (CGAL predicates) report of a closed triangle mesh (OFF, PLY, OBJ, STL) "
                 "against a cell's\nbounding volume: vertices outside, triangles crossing the "
                 "boundary, self-intersecting\ntriangle pairs. Exit 0 if valid, 2 if not.\n\n"
              << kCellHelp;
    return 0;
  }
  if (a.positional.size() != 1) throw InvalidInput("verify needs exactly one mesh file");
  const g::HexCell cell = cell_from(a);
  a.reject_unknown("verify");
  io::MeshData mesh = io::read_mesh(a.positional[0]);
  const int welded = weld_identical_vertices(mesh);
  const g::VerifyReport r = g::verify_surface(mesh.positions, mesh.triangles, cell);
  std::cout << a.positional[0] << ": " << mesh.positions.size() << " vertices, "
            << mesh.triangles.size() << " triangles";
  if (welded > 0) std::cout << " (" << welded << " duplicate seam vertices merged)";
  std::cout << "\n";
  {
    // Every edge of a closed surface has two triangles; say so when the mesh is open.
    std::map<std::pair<int, int>, int> edges;
    for (const g::Tri& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        ++edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
      }
    }
    int open = 0;
    for (const auto& [e, n] : edges) open += n != 2;
    if (open > 0) {
      std::cout << "warning: the mesh is not closed (" << open
                << " edges without exactly two triangles)\n";
    }
  }
  print_report(std::cout, r);
  for (int v : r.outside_vertices) std::cout << "  outside: vertex " << v << "\n";
  for (const auto& p : r.intersecting_pairs) {
    std::cout << "  intersecting: triangles " << p[0] << " and " << p[1] << "\n";
  }
  return r.valid() ? 0 : 2;
}

int run_fairing_study(Args& a) {
  if (a.flag("help")) {
    std::cout
        << "usage: bubbles fairing-study [--cells N] [--seed S] [--depths 2,3] --out table.csv "
           "[--summary FILE.md]\n\n"
           "For each fairing operator and depth, over N random cells of each kind (convex, "
           "concave,\nthin, twisted): containment and self-intersection rates (exact), volume "
           "ratio, smoothness,\nHausdorff distance to the Loop limit surface (relative to the "
           "cell's diagonal), how often\nthe Loop surface leaves the bounding volume, and time "
           "per bubble. Writes CSV and a\nMarkdown summary (default: the CSV path with .md).\n";
    return 0;
  }
  const int n = a.integer("cells", 100, 1, 1000000);
  const int seed = a.integer("seed", 1, 0, 2000000000);
  const std::string out = a.str("out", "");
  std::string summary = a.str("summary", "");
  const std::string depths_text = a.str("depths", "2,3");
  a.reject_unknown("fairing-study");
  if (out.empty()) throw InvalidInput("fairing-study needs --out table.csv");
  if (summary.empty()) {
    summary = out.size() > 4 && out.substr(out.size() - 4) == ".csv"
                  ? out.substr(0, out.size() - 4) + ".md"
                  : out + ".md";
  }
  std::vector<int> depths;
  {
    std::stringstream ss(depths_text);
    for (std::string t; std::getline(ss, t, ',');) {
      char* end = nullptr;
      const long d = std::strtol(t.c_str(), &end, 10);
      if (end == t.c_str() || *end || d < 0 || d > 4) {
        throw InvalidInput("--depths '" + depths_text +
                           "': expected depths 0..4 separated by commas");
      }
      depths.push_back(static_cast<int>(d));
    }
  }
  const g::FairingOperator ops[] = {g::FairingOperator::umbrella,
                                    g::FairingOperator::curvature_weighted};
  const g::CellKind kinds[] = {g::CellKind::convex, g::CellKind::concave, g::CellKind::thin,
                               g::CellKind::twisted};
  struct Row {
    std::string op, kind;
    int depth = 0, cells = 0, contained = 0, self_free = 0, must_break = 0, loop_leaves = 0;
    double volume_ratio = 0, mean_dihedral = 0, max_dihedral = 0, willmore = 0, loop_dist = 0,
           max_loop_dist = 0, micros = 0;
  };
  std::vector<Row> rows;
  for (int depth : depths) {
    const auto& tris = g::surface_topology(depth).finest().triangles;
    for (g::CellKind kind : kinds) {
      Row r_ops[2];
      for (int k = 0; k < 2; ++k) {
        r_ops[k].op = std::string(g::to_string(ops[k]));
        r_ops[k].kind = std::string(g::to_string(kind));
        r_ops[k].depth = depth;
      }
      int loop_leaves = 0;
      g::SurfaceWorkspace w;
      g::Surface s;
      for (int i = 0; i < n; ++i) {
        const g::HexCell cell =
            g::random_cell(kind, static_cast<std::uint64_t>(seed) * 1000003u + i);
        g::Vec3 lo = cell.corners[0], hi = cell.corners[0];
        for (const auto& p : cell.corners) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
        const double diag = (hi - lo).norm();
        const auto limit = g::loop_limit_positions(cell, depth);
        if (!g::verify_surface(limit, tris, cell, {0, false}).contained()) ++loop_leaves;
        for (int k = 0; k < 2; ++k) {
          g::SurfaceOptions o;
          o.depth = depth;
          o.fairing = ops[k];
          const auto t0 = std::chrono::steady_clock::now();
          g::make_surface(cell, o, w, s);
          const auto t1 = std::chrono::steady_clock::now();
          Row& r = r_ops[k];
          r.micros += std::chrono::duration<double, std::micro>(t1 - t0).count();
          ++r.cells;
          if (s.status != g::SurfaceStatus::ok) ++r.must_break;
          const g::VerifyReport rep = g::verify_surface(s.positions, tris, cell);
          r.contained += rep.contained();
          r.self_free += rep.self_intersecting_pairs == 0;
          const g::SurfaceMetrics m = g::surface_metrics(s.positions, tris, cell);
          r.volume_ratio += m.volume_ratio;
          r.mean_dihedral += m.smooth.mean_dihedral_deg;
          r.max_dihedral = std::max(r.max_dihedral, m.smooth.max_dihedral_deg);
          r.willmore += m.smooth.willmore;
          const double hd = g::hausdorff_distance(s.positions, tris, limit, tris) / diag;
          r.loop_dist += hd;
          r.max_loop_dist = std::max(r.max_loop_dist, hd);
        }
      }
      for (Row& r : r_ops) {
        r.loop_leaves = loop_leaves;
        rows.push_back(r);
      }
      std::cerr << "fairing-study: depth " << depth << " " << g::to_string(kind) << " done\n";
    }
  }
  std::ostringstream csv, md;
  csv << "operator,depth,kind,cells,containment_rate,self_intersection_rate,must_break_rate,"
         "volume_ratio,mean_dihedral_deg,max_dihedral_deg,willmore,hausdorff_to_loop_limit,"
         "max_hausdorff_to_loop_limit,loop_leaves_rate,us_per_bubble\n";
  md << "| operator | depth | kind | cells | contained | self-intersecting | volume ratio | mean "
        "dihedral (deg) | max dihedral (deg) | Willmore | Hausdorff to Loop limit / diag | Loop "
        "leaves volume | us/bubble |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:"
        "|---:|\n";
  csv << std::setprecision(6);
  md << std::fixed;
  for (const Row& r : rows) {
    const double c = r.cells;
    csv << r.op << "," << r.depth << "," << r.kind << "," << r.cells << "," << r.contained / c
        << "," << (r.cells - r.self_free) / c << "," << r.must_break / c << ","
        << r.volume_ratio / c << "," << r.mean_dihedral / c << "," << r.max_dihedral << ","
        << r.willmore / c << "," << r.loop_dist / c << "," << r.max_loop_dist << ","
        << r.loop_leaves / c << "," << r.micros / c << "\n";
    md << "| " << r.op << " | " << r.depth << " | " << r.kind << " | " << r.cells << " | "
       << std::setprecision(1) << 100.0 * r.contained / c << "% | "
       << 100.0 * (r.cells - r.self_free) / c << "% | " << std::setprecision(3)
       << r.volume_ratio / c << " | " << std::setprecision(1) << r.mean_dihedral / c << " | "
       << r.max_dihedral << " | " << r.willmore / c << " | " << std::setprecision(4)
       << r.loop_dist / c << " | " << std::setprecision(1) << 100.0 * r.loop_leaves / c << "% | "
       << r.micros / c << " |\n";
  }
  io::write_file_atomically(out, csv.str());
  io::write_file_atomically(summary, md.str());
  std::cout << md.str() << "wrote " << out << " and " << summary << "\n";
  return 0;
}

}  // namespace bubbles::apps
