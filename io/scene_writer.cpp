#include "io/scene_writer.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "flow/analytic.h"
#include "flow/integrate.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"
#include "io/atomic_file.h"

namespace bubbles::io {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the order written, like docs/scenes.md

namespace {

json vec(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// Relative to `dir` when the two share a first component below the root (so "../real/x" for a
// neighbouring folder, but "/usr/share/x" rather than "../../usr/share/x" from /tmp/scene).
std::string path_text(const fs::path& p, const fs::path& dir) {
  if (dir.empty() || p.is_relative()) return p.generic_string();
  const fs::path rel = p.lexically_relative(dir);
  auto pi = p.begin(), di = dir.begin();
  const bool root = pi != p.end() && di != dir.end() && *pi == *di;
  if (root) ++pi, ++di;
  const bool shared = root && pi != p.end() && di != dir.end() && *pi == *di;
  if (rel.empty() || !shared) return p.generic_string();
  return rel.generic_string();
}

json auto_yes_no(Plot3dOptions::Choice c) {
  switch (c) {
    case Plot3dOptions::Choice::yes:
      return true;
    case Plot3dOptions::Choice::no:
      return false;
    case Plot3dOptions::Choice::automatic:
      break;
  }
  return "auto";
}

// The surface keys of an obstacle or a panel-flow body, appended to `o`.
void put_surface(json& o, const SceneSurface& s, const fs::path& dir) {
  if (!s.file.empty()) {
    o["mesh"] = path_text(s.file, dir);
    o["scale"] = s.scale;
    o["translate"] = vec(s.translate);
    o["reorient"] = s.options.reorient;
    o["check_self_intersection"] = s.options.check_self_intersection;
    return;
  }
  const SceneShape& sh = s.shape;
  o["shape"] = to_string(sh.kind);
  o["centre"] = vec(sh.centre);
  switch (sh.kind) {
    case SceneShape::Kind::sphere:
      o["radius"] = sh.radius;
      o["subdivisions"] = sh.subdivisions;
      break;
    case SceneShape::Kind::box:
      o["size"] = vec(sh.size);
      break;
    case SceneShape::Kind::cylinder:
      o["radius"] = sh.radius;
      o["axis"] = vec(sh.axis);
      o["length"] = sh.length;
      o["segments"] = sh.segments;
      break;
  }
}

json walls_json(const SceneField& f) {
  json sides = json::array();
  for (std::size_t s = 0; s < 6; ++s)
    if (f.walls.wall_sides[s]) sides.push_back(flow::to_string(static_cast<flow::GridSide>(s)));
  json o;
  o["sides"] = sides;
  o["speed_fraction"] = f.walls.wall_speed_fraction;
  o["blanked"] = f.walls.blanked_walls;
  o["obstacle"] = f.walls_are_obstacles;
  return o;
}

json field_json(const SceneField& f, const fs::path& dir) {
  json o;
  o["type"] = to_string(f.kind);
  switch (f.kind) {
    case SceneField::Kind::analytic: {
      o["name"] = f.name;
      json p = json::object();
      for (const flow::FieldParameter& d : flow::analytic_field_defaults(f.name)) {
        const auto it = f.parameters.find(d.name);
        p[d.name] = it == f.parameters.end() ? d.value : it->second;
      }
      o["parameters"] = p;
      break;
    }
    case SceneField::Kind::vtk:
      o["file"] = path_text(f.file, dir);
      o["vectors"] = f.vectors;
      o["walls"] = walls_json(f);
      break;
    case SceneField::Kind::plot3d: {
      o["grid"] = path_text(f.grid, dir);
      o["solution"] = path_text(f.solution, dir);
      const Plot3dOptions& p = f.plot3d;
      const char* orders[] = {"auto", "big", "little"};
      const char* precisions[] = {"auto", "float32", "float64"};
      o["byte_order"] = orders[static_cast<int>(p.byte_order)];
      o["precision"] = precisions[static_cast<int>(p.precision)];
      o["record_markers"] = auto_yes_no(p.record_markers);
      o["multi_block"] = auto_yes_no(p.multi_block);
      o["iblank"] = auto_yes_no(p.iblank);
      o["bad_density"] = p.bad_density == Plot3dOptions::BadDensity::blank ? "blank" : "error";
      o["walls"] = walls_json(f);
      break;
    }
    case SceneField::Kind::panel_flow:
      o["name"] = f.body_name;
      put_surface(o, f.body, dir);
      o["free_stream"] = vec(f.free_stream);
      o["max_panels"] = f.panel.max_panels;
      if (std::isinf(f.panel.far_field_factor))
        o["far_field_factor"] = "infinity";
      else
        o["far_field_factor"] = f.panel.far_field_factor;
      o["add_as_obstacle"] = f.add_as_obstacle;
      break;
  }
  return o;
}

json seed_json(const SceneSeed& s, const fs::path& dir) {
  json o;
  o["type"] = to_string(s.kind);
  o["name"] = s.name;
  switch (s.kind) {
    case SceneSeed::Kind::box: {
      o["centre"] = vec(s.box.centre);
      o["size"] = vec(s.box.size);
      json rows = json::array();
      for (int r = 0; r < 3; ++r) rows.push_back(vec(s.box.orientation.row(r).transpose()));
      o["orientation"] = rows;
      break;
    }
    case SceneSeed::Kind::grid_cell:
      o["i"] = s.index[0];
      o["j"] = s.index[1];
      o["k"] = s.index[2];
      if (s.block != 0) o["block"] = s.block;
      break;
    case SceneSeed::Kind::rake:
      o["start"] = vec(s.start);
      o["end"] = vec(s.end);
      if (s.rake_count && !s.sizes.empty()) {
        o["count"] = s.sizes.size();
        o["size"] = s.sizes.front();
      } else {
        o["sizes"] = s.sizes;
      }
      break;
    case SceneSeed::Kind::grid: {
      json box;
      box["centre"] = vec(s.box.centre);
      box["size"] = vec(s.box.size);
      json rows = json::array();
      for (int r = 0; r < 3; ++r) rows.push_back(vec(s.box.orientation.row(r).transpose()));
      box["orientation"] = rows;
      o["box"] = box;
      o["counts"] = json::array({s.counts[0], s.counts[1], s.counts[2]});
      o["fill"] = s.fill;
      break;
    }
    case SceneSeed::Kind::cells:
      o["file"] = path_text(s.file, dir);
      break;
    case SceneSeed::Kind::cell: {
      json corners = json::array();
      for (const Vec3& p : s.cell.corners) corners.push_back(vec(p));
      o["corners"] = corners;
      o["scale"] = 1;
      o["translate"] = vec(Vec3::Zero());
      break;
    }
  }
  return o;
}

json lifecycle_json(const flow::SimulationOptions& so) {
  json o;
  o["erode"] = {{"enabled", so.erode},
                {"clearance", so.erode_options.clearance},
                {"max_iterations", so.erode_options.max_iterations}};
  o["split"] = {{"enabled", so.split},
                {"clearance", so.split_options.clearance},
                {"min_child_fraction", so.split_options.min_child_fraction}};
  o["break"] = {{"enabled", so.break_enabled},
                {"min_size", so.break_options.min_size},
                {"max_aspect_ratio", so.break_options.max_aspect_ratio}};
  o["max_bubbles"] = so.max_bubbles;
  return o;
}

json output_json(const SceneOutput& out) {
  json o;
  json formats = json::array();
  if (out.ply) formats.push_back("ply");
  if (out.off) formats.push_back("off");
  if (out.vtp) formats.push_back("vtp");
  o["formats"] = formats;
  o["every"] = out.every;
  o["ply_binary"] = out.ply_binary;
  o["precision"] = out.precision == PositionPrecision::float32 ? "float32" : "float64";
  json ribbons = json::array();
  for (const auto& r : out.ribbons) ribbons.push_back(json::array({r[0], r[1]}));
  o["traces"] = {{"streamlines", out.streamlines}, {"ribbons", ribbons}, {"tubes", out.tubes}};
  o["spline_reference"] = out.spline_reference;
  if (out.all_point_arrays) o["point_arrays"] = "all";
  if (!out.point_arrays.empty()) o["point_arrays"] = out.point_arrays;
  return o;
}

json scene_json(const Scene& s, const fs::path& dir) {
  json o;
  o["description"] = s.description;
  o["field"] = field_json(s.field, dir);
  json obstacles = json::array();
  for (const SceneObstacle& ob : s.obstacles) {
    json j;
    j["name"] = ob.name;
    put_surface(j, ob.surface, dir);
    obstacles.push_back(j);
  }
  o["obstacles"] = obstacles;
  json seeds = json::array();
  for (const SceneSeed& seed : s.seeds) seeds.push_back(seed_json(seed, dir));
  o["seeds"] = seeds;
  o["integration"] = {{"method", flow::to_string(s.simulation.method)},
                      {"dt", s.simulation.dt},
                      {"steps", s.steps}};
  const geometry::SurfaceOptions& so = s.surface;
  const char* hard_rules[] = {"reflex_hex_edges", "concave_skeleton", "none"};
  o["surface"] = {{"depth", so.depth},
                  {"fairing", std::string(geometry::to_string(so.fairing))},
                  {"iterations_per_level", so.iterations_per_level},
                  {"final_iterations", so.final_iterations},
                  {"finishing_pairs", so.finishing_pairs},
                  {"finishing_lambda", so.finishing_lambda},
                  {"finishing_mu", so.finishing_mu},
                  {"normalised_frame", so.normalised_frame},
                  {"radial_iterations", so.radial_iterations},
                  {"radial_threshold_deg", so.radial_threshold_deg},
                  {"radial_volume_weight", so.radial_volume_weight},
                  {"radial_volume_weight_hard", so.radial_volume_weight_hard},
                  {"radial_volume_floor", so.radial_volume_floor},
                  {"radial_volume_weight_floor", so.radial_volume_weight_floor},
                  {"refinish_rounds", so.refinish_rounds},
                  {"refinish_threshold_deg", so.refinish_threshold_deg},
                  {"sliver_edge_ratio", so.sliver_edge_ratio},
                  {"lambda", so.lambda},
                  {"hibernate_face_centres", so.hibernate_face_centres},
                  {"hard_rule", hard_rules[static_cast<int>(so.hard_rule)]},
                  {"containment_margin", so.containment_margin},
                  {"adaptive",
                   {{"enabled", so.adaptive.enabled},
                    {"max_triangles", so.adaptive.max_triangles},
                    {"angle_threshold_deg", so.adaptive.angle_threshold_deg},
                    {"rounds", so.adaptive.rounds},
                    {"radial_iterations", so.adaptive.radial_iterations}}}};
  o["lifecycle"] = lifecycle_json(s.simulation);
  const SceneColour& c = s.colour;
  json range = c.auto_range ? json("auto") : json::array({c.range_min, c.range_max});
  o["colour"] = {
      {"scalar", to_string(c.scalar)}, {"map", c.map}, {"range", range}, {"checker", c.checker}};
  if (!c.array.empty()) {  // a point array colours instead of the scalar (never both)
    o["colour"].erase("scalar");
    o["colour"]["array"] = c.array;
  }
  o["output"] = output_json(s.output);
  o["threads"] = s.simulation.threads;
  return o;
}

// An array on one line when it holds no object and fits; objects one key a line.
std::string flat(const json& j) {
  if (!j.is_array()) return j.dump();
  std::string out = "[";
  for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + flat(j[i]);
  return out + "]";
}

bool has_object(const json& j) {
  if (j.is_object()) return true;
  if (j.is_array())
    for (const json& e : j)
      if (has_object(e)) return true;
  return false;
}

void print(const json& j, std::size_t indent, std::string& out) {
  const std::string pad(indent + 2, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    std::size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
      out += pad + json(it.key()).dump() + ": ";
      print(it.value(), indent + 2, out);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + "}";
    return;
  }
  if (j.is_array() && !j.empty()) {
    const std::string line = flat(j);
    if (!has_object(j) && indent + line.size() <= 90) {
      out += line;
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad;
      print(j[i], indent + 2, out);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + "]";
    return;
  }
  out += j.dump();  // scalars; doubles in the shortest form that reads back exactly
}

}  // namespace

std::string to_json(const Scene& scene, const fs::path& relative_to) {
  const fs::path dir = relative_to.empty() ? fs::path() : relative_to.lexically_normal();
  std::string out;
  print(scene_json(scene, dir), 0, out);
  return out + "\n";
}

void save_scene(const Scene& scene, const fs::path& path) {
  fs::path dir = fs::absolute(path).parent_path().lexically_normal();
  const std::string text = to_json(scene, dir);
  // The reader's own checks, so that a file that would not load is never written.
  parse_scene(text, path, dir);
  write_file_atomically(path.string(), text);
}

SceneSeed seed_from_cell(const std::string& name, const geometry::HexCell& cell) {
  SceneSeed s;
  s.name = name;
  const auto& c = cell.corners;
  const Vec3 e[3] = {c[1] - c[0], c[3] - c[0], c[4] - c[0]};
  Vec3 size(e[0].norm(), e[1].norm(), e[2].norm());
  if (size.minCoeff() > 0 && size.allFinite()) {
    Eigen::Matrix3d r;
    for (int a = 0; a < 3; ++a) r.col(a) = e[a] / size[a];
    // Axis-aligned boxes keep an exact identity (a matrix of 1e-17s helps nobody reading).
    if ((r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12)
      r = Eigen::Matrix3d::Identity();
    const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
    if (orthogonality < 1e-10 && r.determinant() > 0) {
      Vec3 centre = Vec3::Zero();
      for (const Vec3& p : c) centre += p / 8.0;
      flow::BoxSeed box{centre, size, r};
      const geometry::HexCell rebuilt = flow::seed_box(box);
      double error = 0;
      for (int k = 0; k < 8; ++k) error = std::max(error, (rebuilt.corners[k] - c[k]).norm());
      if (error <= 1e-9 * size.minCoeff()) {
        s.kind = SceneSeed::Kind::box;
        s.box = box;
        return s;
      }
    }
  }
  s.kind = SceneSeed::Kind::cell;
  s.cell = cell;
  return s;
}

}  // namespace bubbles::io
