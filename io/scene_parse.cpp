// Scene files to io::Scene: the JSON text parsed (comments allowed, duplicate keys rejected), then
// each section read through the key reader of io/scene_json.h, whose message rules hold here too.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "flow/analytic.h"
#include "flow/integrate.h"
#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "io/scene.h"
#include "io/scene_json.h"

namespace bubbles::io {

using namespace scene_detail;  // NOLINT: the key reader is this file's vocabulary

const char* to_string(SceneShape::Kind kind) {
  switch (kind) {
    case SceneShape::Kind::sphere:
      return "sphere";
    case SceneShape::Kind::box:
      return "box";
    case SceneShape::Kind::cylinder:
      return "cylinder";
  }
  return "?";
}

const char* to_string(SceneField::Kind kind) {
  switch (kind) {
    case SceneField::Kind::analytic:
      return "analytic";
    case SceneField::Kind::vtk:
      return "vtk";
    case SceneField::Kind::plot3d:
      return "plot3d";
    case SceneField::Kind::panel_flow:
      return "panel_flow";
  }
  return "?";
}

namespace {

// ---- Sections ----------------------------------------------------------------------------------

const Keys kShapeKinds = {"sphere", "box", "cylinder"};

SceneShape parse_shape(const Ctx& c, const json& j, const std::string& path) {
  SceneShape s;
  const std::size_t kind = choice(c, j.at("shape"), join(path, "shape"), kShapeKinds, "shape");
  s.kind = static_cast<SceneShape::Kind>(kind);
  return s;
}

// The surface keys of an obstacle or a panel-flow body (`extra` are the caller's own keys).
SceneSurface parse_surface(const Ctx& c, const json& j, const std::string& path, Keys extra,
                           const std::string& context) {
  if (!j.is_object()) fail(c, path, "expected an object, got " + got(j));
  SceneSurface s;
  const bool mesh = j.contains("mesh"), shape = j.contains("shape");
  if (mesh && shape) fail(c, path, "give either 'mesh' (a file) or 'shape', not both");
  if (!mesh && !shape)
    fail(c, join(path, "mesh"),
         "missing key (give 'mesh', a mesh file, or 'shape': " + list(kShapeKinds) + ")");
  Keys keys = std::move(extra);
  if (mesh) {
    for (const char* k : {"mesh", "scale", "translate", "reorient", "check_self_intersection"})
      keys.push_back(k);
    const Obj o(c, j, path, keys, context);
    s.file = file_path(c, o.need("mesh"), o.key("mesh"));
    s.scale = o.pos("scale", 1);
    s.translate = o.v3("translate", Vec3::Zero());
    s.options.reorient = o.flag("reorient", false);
    s.options.check_self_intersection = o.flag("check_self_intersection", true);
    return s;
  }
  s.shape = parse_shape(c, j, path);
  SceneShape& sh = s.shape;
  keys.push_back("shape");
  keys.push_back("centre");
  switch (sh.kind) {
    case SceneShape::Kind::sphere:
      keys.insert(keys.end(), {"radius", "subdivisions"});
      break;
    case SceneShape::Kind::box:
      keys.insert(keys.end(), {"size"});
      break;
    case SceneShape::Kind::cylinder:
      keys.insert(keys.end(), {"radius", "axis", "length", "segments"});
      break;
  }
  const Obj o(c, j, path, keys, "for a " + std::string(to_string(sh.kind)) + " shape");
  sh.centre = vec3(c, o.need("centre"), o.key("centre"));
  switch (sh.kind) {
    case SceneShape::Kind::sphere:
      sh.radius = positive(c, o.need("radius"), o.key("radius"));
      sh.subdivisions = o.int_range("subdivisions", 3, 0, 8);
      break;
    case SceneShape::Kind::box:
      sh.size = box_size(c, o.need("size"), o.key("size"));
      break;
    case SceneShape::Kind::cylinder:
      sh.radius = positive(c, o.need("radius"), o.key("radius"));
      sh.length = positive(c, o.need("length"), o.key("length"));
      sh.axis = o.v3("axis", Vec3(0, 0, 1));
      if (!(sh.axis.norm() > 0)) fail(c, o.key("axis"), "out of range: the axis must not be zero");
      sh.axis.normalize();
      sh.segments = o.int_min("segments", 32, 3);
      break;
  }
  return s;
}

// The "name" of an obstacle or a panel-flow body, else its mesh file's stem or its shape kind.
std::string surface_name(const Ctx& c, const json& j, const std::string& path,
                         const SceneSurface& s) {
  if (j.contains("name")) return text(c, j["name"], join(path, "name"));
  return s.file.empty() ? to_string(s.shape.kind) : s.file.stem().string();
}

Plot3dOptions::Choice auto_yes_no(const Ctx& c, const json& j, const std::string& path) {
  if (j.is_boolean()) return j.get<bool>() ? Plot3dOptions::Choice::yes : Plot3dOptions::Choice::no;
  if (j.is_string() && j.get<std::string>() == "auto") return Plot3dOptions::Choice::automatic;
  fail(c, path, "expected \"auto\", true or false, got " + got(j));
}

// "walls": {"sides": ["i-", ...], "speed_fraction": 1e-3, "blanked": true, "obstacle": true} of
// a gridded field.
void parse_walls(const Ctx& c, const json& j, const std::string& path, SceneField& f) {
  const Obj o(c, j, path, {"sides", "speed_fraction", "blanked", "obstacle"}, "for walls");
  f.walls = flow::WallOptions{};
  if (const json* v = o.find("sides")) {
    if (!v->is_array()) fail(c, o.key("sides"), "expected an array of sides, got " + got(*v));
    const Keys sides = {"i-", "i+", "j-", "j+", "k-", "k+"};
    for (std::size_t i = 0; i < v->size(); ++i)
      f.walls.wall_sides[choice(c, (*v)[i], at(o.key("sides"), i), sides, "grid side")] = true;
  }
  f.walls.wall_speed_fraction = o.nonneg("speed_fraction", f.walls.wall_speed_fraction);
  f.walls.blanked_walls = o.flag("blanked", f.walls.blanked_walls);
  f.walls_are_obstacles = o.flag("obstacle", f.walls_are_obstacles);
}

SceneField parse_field(const Ctx& c, const json& j, const std::string& path, SceneField f = {}) {
  const Keys types = {"analytic", "vtk", "plot3d", "panel_flow"};
  f.kind = static_cast<SceneField::Kind>(type_of(c, j, path, types, "field type"));
  const std::string context = "for a field of type " + types[static_cast<std::size_t>(f.kind)];
  switch (f.kind) {
    case SceneField::Kind::analytic: {
      const Obj o(c, j, path, {"type", "name", "parameters"}, context);
      const Keys& names = flow::analytic_field_names();
      f.name = names[choice(c, o.need("name", "one of " + list(names)), o.key("name"), names,
                            "analytic field")];
      Keys known;
      for (const flow::FieldParameter& p : flow::analytic_field_defaults(f.name))
        known.push_back(p.name);
      if (const json* params = o.find("parameters")) {
        const std::string pp = o.key("parameters");
        const Obj po(c, *params, pp, known, "for the " + f.name + " field");
        for (auto it = params->begin(); it != params->end(); ++it)
          f.parameters[it.key()] = number(c, it.value(), join(pp, it.key()));
        // Range checks belong to the field; build it now so that they report here.
        try {
          flow::make_analytic_field(f.name, f.parameters);
        } catch (const InvalidInput& e) {
          const std::string what = e.what();
          std::string key = pp;  // the parameter's own key when the message names it
          for (const auto& [name, value] : f.parameters)
            if (what.find("'" + name + "'") != std::string::npos) key = join(pp, name);
          fail(c, key, "out of range: " + what);
        }
      }
      break;
    }
    case SceneField::Kind::vtk: {
      const Obj o(c, j, path, {"type", "file", "vectors", "walls"}, context);
      f.file = file_path(c, o.need("file"), o.key("file"));
      f.vectors = o.str("vectors", "");
      if (const json* v = o.find("walls")) parse_walls(c, *v, o.key("walls"), f);
      break;
    }
    case SceneField::Kind::plot3d: {
      const Obj o(c, j, path,
                  {"type", "grid", "solution", "byte_order", "precision", "record_markers",
                   "multi_block", "iblank", "bad_density", "walls"},
                  context);
      if (const json* v = o.find("walls")) parse_walls(c, *v, o.key("walls"), f);
      f.grid = file_path(c, o.need("grid"), o.key("grid"));
      f.solution =
          file_path(c, o.need("solution", "the Q file: it holds the velocity"), o.key("solution"));
      Plot3dOptions& p = f.plot3d;
      if (const json* v = o.find("byte_order"))
        p.byte_order = static_cast<Plot3dOptions::ByteOrder>(
            choice(c, *v, o.key("byte_order"), {"auto", "big", "little"}, "byte order"));
      if (const json* v = o.find("precision"))
        p.precision = static_cast<Plot3dOptions::Precision>(
            choice(c, *v, o.key("precision"), {"auto", "float32", "float64"}, "precision"));
      if (const json* v = o.find("record_markers"))
        p.record_markers = auto_yes_no(c, *v, o.key("record_markers"));
      if (const json* v = o.find("multi_block"))
        p.multi_block = auto_yes_no(c, *v, o.key("multi_block"));
      if (const json* v = o.find("iblank")) p.iblank = auto_yes_no(c, *v, o.key("iblank"));
      if (const json* v = o.find("bad_density"))
        p.bad_density = static_cast<Plot3dOptions::BadDensity>(
            choice(c, *v, o.key("bad_density"), {"error", "blank"}, "bad_density rule"));
      break;
    }
    case SceneField::Kind::panel_flow: {
      const Keys own = {"type",           "name", "free_stream", "max_panels", "far_field_factor",
                        "add_as_obstacle"};
      f.body = parse_surface(c, j, path, own, context);
      // parse_surface checked the keys (its own and these); read the panel-flow ones.
      f.body_name = surface_name(c, j, path, f.body);
      if (j.contains("free_stream"))
        f.free_stream = vec3(c, j["free_stream"], join(path, "free_stream"));
      if (j.contains("max_panels"))
        f.panel.max_panels = int_at_least(c, j["max_panels"], join(path, "max_panels"), 1);
      if (j.contains("far_field_factor")) {
        const std::string k = join(path, "far_field_factor");
        const json& v = j["far_field_factor"];
        if (v.is_string() && v.get<std::string>() == "infinity") {
          f.panel.far_field_factor = INFINITY;
        } else {
          f.panel.far_field_factor = number(c, v, k);
          require(c, k, f.panel.far_field_factor >= 2, ">= 2 (or \"infinity\")",
                  f.panel.far_field_factor);
        }
      }
      if (j.contains("add_as_obstacle"))
        f.add_as_obstacle = boolean(c, j["add_as_obstacle"], join(path, "add_as_obstacle"));
      break;
    }
  }
  return f;
}

SceneObstacle parse_obstacle(const Ctx& c, const json& j, const std::string& path) {
  SceneObstacle ob;
  ob.key = path;
  ob.surface = parse_surface(c, j, path, {"name"}, "for an obstacle");
  ob.name = surface_name(c, j, path, ob.surface);
  if (ob.name.empty()) fail(c, join(path, "name"), "expected a non-empty name");
  return ob;
}

void parse_integration(const Ctx& c, const json& j, const std::string& path, Scene& s) {
  const Obj o(c, j, path, {"method", "dt", "steps"});
  if (const json* m = o.find("method"))
    s.simulation.method = flow::parse_method(
        Keys{"euler", "rk2",
             "rk4"}[choice(c, *m, o.key("method"), {"euler", "rk2", "rk4"}, "integration method")]);
  s.simulation.dt = o.pos("dt", s.simulation.dt);
  s.steps = o.int_min("steps", s.steps, 0);
}

void parse_surface_options(const Ctx& c, const json& j, const std::string& path, Scene& s) {
  const Obj o(c, j, path,
              {"depth", "fairing", "iterations_per_level", "final_iterations", "finishing_pairs",
               "finishing_lambda", "finishing_mu", "normalised_frame", "radial_iterations",
               "radial_threshold_deg", "radial_volume_weight", "radial_volume_weight_hard",
               "radial_volume_floor", "radial_volume_weight_floor", "refinish_rounds",
               "refinish_threshold_deg", "sliver_edge_ratio", "lambda", "hibernate_face_centres", "hard_rule",
               "containment_margin", "adaptive"});
  geometry::SurfaceOptions& so = s.surface;
  so.depth = o.int_range("depth", so.depth, 0, geometry::kMaxDepth);
  if (const json* f = o.find("fairing")) {
    const Keys ops = {"none", "umbrella", "curvature-weighted"};
    so.fairing = geometry::parse_fairing_operator(
        ops[choice(c, *f, o.key("fairing"), ops, "fairing operator")]);
  }
  so.iterations_per_level = o.int_min("iterations_per_level", so.iterations_per_level, 0);
  so.final_iterations = o.int_min("final_iterations", so.final_iterations, 0);
  so.finishing_pairs = o.int_min("finishing_pairs", so.finishing_pairs, 0);
  if (const json* l = o.find("finishing_lambda")) {
    so.finishing_lambda = number(c, *l, o.key("finishing_lambda"));
    require(c, o.key("finishing_lambda"), so.finishing_lambda > 0 && so.finishing_lambda < 1,
            "in (0, 1)", so.finishing_lambda);
  }
  if (const json* m = o.find("finishing_mu")) {
    so.finishing_mu = number(c, *m, o.key("finishing_mu"));
    require(c, o.key("finishing_mu"),
            so.finishing_mu > -1 && so.finishing_mu < -so.finishing_lambda,
            "in (-1, -finishing_lambda)", so.finishing_mu);
  }
  so.normalised_frame = o.flag("normalised_frame", so.normalised_frame);
  so.radial_iterations = o.int_min("radial_iterations", so.radial_iterations, 0);
  if (const json* t = o.find("radial_threshold_deg")) {
    so.radial_threshold_deg = number(c, *t, o.key("radial_threshold_deg"));
    require(c, o.key("radial_threshold_deg"),
            so.radial_threshold_deg >= 0 && so.radial_threshold_deg < 90, "in [0, 90)",
            so.radial_threshold_deg);
  }
  so.radial_volume_weight = o.nonneg("radial_volume_weight", so.radial_volume_weight);
  so.radial_volume_weight_hard =
      o.nonneg("radial_volume_weight_hard", so.radial_volume_weight_hard);
  if (const json* f = o.find("radial_volume_floor")) {
    so.radial_volume_floor = number(c, *f, o.key("radial_volume_floor"));
    require(c, o.key("radial_volume_floor"),
            so.radial_volume_floor >= 0 && so.radial_volume_floor < 1, "in [0, 1)",
            so.radial_volume_floor);
  }
  so.radial_volume_weight_floor =
      o.nonneg("radial_volume_weight_floor", so.radial_volume_weight_floor);
  so.refinish_rounds = o.int_range("refinish_rounds", so.refinish_rounds, 0, 100);
  if (const json* t = o.find("refinish_threshold_deg")) {
    so.refinish_threshold_deg = number(c, *t, o.key("refinish_threshold_deg"));
    require(c, o.key("refinish_threshold_deg"),
            so.refinish_threshold_deg >= 0 && so.refinish_threshold_deg < 180, "in [0, 180)",
            so.refinish_threshold_deg);
  }
  if (const json* r = o.find("sliver_edge_ratio")) {
    so.sliver_edge_ratio = number(c, *r, o.key("sliver_edge_ratio"));
    require(c, o.key("sliver_edge_ratio"), so.sliver_edge_ratio >= 0 && so.sliver_edge_ratio <= 0.5,
            "in [0, 0.5]", so.sliver_edge_ratio);
  }
  if (const json* l = o.find("lambda")) {
    so.lambda = number(c, *l, o.key("lambda"));
    require(c, o.key("lambda"), so.lambda > 0 && so.lambda < 1, "in (0, 1)", so.lambda);
  }
  so.hibernate_face_centres = o.flag("hibernate_face_centres", so.hibernate_face_centres);
  if (const json* h = o.find("hard_rule"))
    so.hard_rule = static_cast<geometry::HardRule>(choice(
        c, *h, o.key("hard_rule"), {"reflex_hex_edges", "concave_skeleton", "none"}, "hard rule"));
  if (const json* m = o.find("containment_margin")) {
    so.containment_margin = number(c, *m, o.key("containment_margin"));
    require(c, o.key("containment_margin"), so.containment_margin >= 0 && so.containment_margin < 1,
            "in [0, 1)", so.containment_margin);
  }
  if (const json* a = o.find("adaptive")) {
    geometry::AdaptiveOptions& ad = so.adaptive;
    if (const json* q = switch_section(c, *a, o.key("adaptive"), ad.enabled)) {
      const Obj ao(
          c, *q, o.key("adaptive"),
          {"enabled", "max_triangles", "angle_threshold_deg", "rounds", "radial_iterations"});
      ad.enabled = ao.flag("enabled", true);
      ad.max_triangles = ao.int_range("max_triangles", ad.max_triangles, 0,
                                      geometry::triangle_count(geometry::kMaxDepth));
      require(c, ao.key("max_triangles"),
              ad.max_triangles == 0 || ad.max_triangles >= geometry::triangle_count(so.depth),
              "0 (twice the uniform count) or at least the uniform count of the depth",
              ad.max_triangles);
      if (const json* t = ao.find("angle_threshold_deg")) {
        ad.angle_threshold_deg = number(c, *t, ao.key("angle_threshold_deg"));
        require(c, ao.key("angle_threshold_deg"),
                ad.angle_threshold_deg >= 0 && ad.angle_threshold_deg < 180, "in [0, 180)",
                ad.angle_threshold_deg);
      }
      ad.rounds = ao.int_range("rounds", ad.rounds, 1, 8);
      ad.radial_iterations = ao.int_range("radial_iterations", ad.radial_iterations, 0, 10000);
    }
    require(c, o.key("adaptive"), !ad.enabled || so.depth >= 1, "used with depth 1 or more",
            so.depth);
  }
}

void parse_lifecycle(const Ctx& c, const json& j, const std::string& path, Scene& s) {
  const Obj o(c, j, path, {"erode", "split", "break", "max_bubbles"});
  flow::SimulationOptions& so = s.simulation;
  if (const json* e = o.find("erode")) {
    if (const json* q = switch_section(c, *e, o.key("erode"), so.erode)) {
      const Obj eo(c, *q, o.key("erode"), {"enabled", "clearance", "max_iterations"});
      so.erode = eo.flag("enabled", true);
      so.erode_options.clearance = eo.pos("clearance", so.erode_options.clearance);
      so.erode_options.max_iterations =
          eo.int_min("max_iterations", so.erode_options.max_iterations, 1);
    }
  }
  if (const json* e = o.find("split")) {
    if (const json* q = switch_section(c, *e, o.key("split"), so.split)) {
      const Obj so2(c, *q, o.key("split"), {"enabled", "clearance", "min_child_fraction"});
      so.split = so2.flag("enabled", true);
      so.split_options.clearance = so2.pos("clearance", so.split_options.clearance);
      if (const json* m = so2.find("min_child_fraction")) {
        const double v = number(c, *m, so2.key("min_child_fraction"));
        require(c, so2.key("min_child_fraction"), v >= 0 && v < 1, "in [0, 1)", v);
        so.split_options.min_child_fraction = v;
      }
    }
  }
  if (const json* e = o.find("break")) {
    if (const json* q = switch_section(c, *e, o.key("break"), so.break_enabled)) {
      const Obj bo(c, *q, o.key("break"), {"enabled", "min_size", "max_aspect_ratio"});
      so.break_enabled = bo.flag("enabled", true);
      so.break_options.min_size = bo.nonneg("min_size", so.break_options.min_size);
      if (const json* m = bo.find("max_aspect_ratio")) {
        const double v = number(c, *m, bo.key("max_aspect_ratio"));
        require(c, bo.key("max_aspect_ratio"), v >= 1, ">= 1", v);
        so.break_options.max_aspect_ratio = v;
      }
    }
  }
  so.max_bubbles = o.int_min("max_bubbles", so.max_bubbles, 1);
}

void parse_colour(const Ctx& c, const json& j, const std::string& path, Scene& s) {
  const Obj o(c, j, path, {"scalar", "map", "range", "checker", "array"});
  SceneColour& col = s.colour;
  if (const json* v = o.find("array")) {
    if (o.find("scalar"))
      fail(c, o.key("array"),
           "give either scalar (a per-bubble value) or array (a point array of the field), not "
           "both");
    if (!v->is_string() || v->get<std::string>().empty())
      fail(c, o.key("array"), "expected the name of a point array of the field, got " + got(*v));
    col.array = v->get<std::string>();
  }
  if (const json* v = o.find("scalar"))
    col.scalar = static_cast<ColourScalar>(
        choice(c, *v, o.key("scalar"), {"volume", "relative_volume", "speed"}, "colour scalar"));
  if (const json* v = o.find("map")) {
    const Keys maps = {"viridis", "coolwarm", "grey", "gray"};
    col.map = maps[choice(c, *v, o.key("map"), maps, "colour map")];
    if (col.map == "gray") col.map = "grey";
  }
  if (const json* r = o.find("range")) {
    const std::string k = o.key("range");
    if (r->is_string() && r->get<std::string>() == "auto") {
      col.auto_range = true;
    } else if (r->is_array() && r->size() == 2) {
      col.auto_range = false;
      col.range_min = number(c, (*r)[0], at(k, 0));
      col.range_max = number(c, (*r)[1], at(k, 1));
      if (!(col.range_min < col.range_max))
        fail(c, k,
             "out of range: must be [lo, hi] with lo < hi, got [" + show(col.range_min) + ", " +
                 show(col.range_max) + "]");
    } else {
      fail(c, k, "expected \"auto\" or [lo, hi], got " + got(*r));
    }
  }
  col.checker = o.flag("checker", col.checker);
}

void parse_output(const Ctx& c, const json& j, const std::string& path, Scene& s) {
  const Obj o(c, j, path,
              {"formats", "every", "ply_binary", "precision", "traces", "spline_reference",
               "point_arrays"});
  SceneOutput& out = s.output;
  if (const json* v = o.find("point_arrays")) {
    const std::string k = o.key("point_arrays");
    if (v->is_string() && v->get<std::string>() == "all") {
      out.all_point_arrays = true;
    } else if (v->is_array()) {
      for (std::size_t i = 0; i < v->size(); ++i) {
        const json& e = (*v)[i];
        if (!e.is_string() || e.get<std::string>().empty())
          fail(c, at(k, i), "expected the name of a point array of the field, got " + got(e));
        const std::string name = e.get<std::string>();
        if (std::find(out.point_arrays.begin(), out.point_arrays.end(), name) !=
            out.point_arrays.end())
          fail(c, at(k, i), "names an array given before");
        out.point_arrays.push_back(name);
      }
    } else {
      fail(c, k, "expected \"all\" or an array of point-array names, got " + got(*v));
    }
  }
  if (const json* f = o.find("formats")) {
    const std::string k = o.key("formats");
    if (!f->is_array())
      fail(c, k, "expected an array of \"ply\", \"off\", \"vtp\", got " + got(*f));
    out.ply = out.off = out.vtp = false;
    for (std::size_t i = 0; i < f->size(); ++i) {
      bool* slot[] = {&out.ply, &out.off, &out.vtp};
      bool& on = *slot[choice(c, (*f)[i], at(k, i), {"ply", "off", "vtp"}, "output format")];
      if (on) fail(c, at(k, i), "duplicate format " + (*f)[i].dump());
      on = true;
    }
  }
  out.every = o.int_min("every", out.every, 1);
  out.ply_binary = o.flag("ply_binary", out.ply_binary);
  if (const json* p = o.find("precision")) {
    out.precision = choice(c, *p, o.key("precision"), {"float64", "float32"}, "precision") == 1
                        ? PositionPrecision::float32
                        : PositionPrecision::float64;
  }
  out.spline_reference = o.flag("spline_reference", out.spline_reference);
  if (const json* t = o.find("traces")) {
    const Obj to(c, *t, o.key("traces"), {"streamlines", "ribbons", "tubes"});
    if (const json* v = to.find("streamlines")) {
      if (v->is_boolean()) {
        out.streamlines.clear();
        if (v->get<bool>())
          for (int i = 0; i < 8; ++i) out.streamlines.push_back(i);
      } else {
        out.streamlines = index_list(c, *v, to.key("streamlines"), 7, "corners (0..7) or a bool");
      }
    }
    if (const json* v = to.find("ribbons")) {
      const std::string k = to.key("ribbons");
      if (!v->is_array()) fail(c, k, "expected an array of hex edges [a, b], got " + got(*v));
      for (std::size_t i = 0; i < v->size(); ++i) {
        const std::string ki = at(k, i);
        const json& e = (*v)[i];
        if (!e.is_array() || e.size() != 2)
          fail(c, ki, "expected a hex edge [a, b] (two corners 0..7), got " + got(e));
        const std::array<int, 2> edge{int_in(c, e[0], at(ki, 0), 0, 7),
                                      int_in(c, e[1], at(ki, 1), 0, 7)};
        const bool is_edge =
            std::any_of(geometry::kHexEdges.begin(), geometry::kHexEdges.end(), [&](auto he) {
              return (he[0] == edge[0] && he[1] == edge[1]) ||
                     (he[0] == edge[1] && he[1] == edge[0]);
            });
        if (!is_edge)
          fail(c, ki,
               "out of range: corners " + std::to_string(edge[0]) + " and " +
                   std::to_string(edge[1]) + " are not the ends of a hex edge (VTK order)");
        out.ribbons.push_back(edge);
      }
    }
    if (const json* v = to.find("tubes"))
      out.tubes = index_list(c, *v, to.key("tubes"), 5, "hex faces (0..5)");
  }
}
}  // namespace

Scene parse_scene(const std::string& text_in, const fs::path& source, const fs::path& directory) {
  Ctx c{source.string(), fs::absolute(directory).lexically_normal()};
  const json root = parse_json(c, text_in);

  const Obj top(c, root, "",
                {"description", "field", "obstacles", "seeds", "integration", "surface",
                 "lifecycle", "colour", "output", "threads"});
  Scene s;
  s.source = source;
  s.directory = c.dir;
  s.description = top.str("description", "");
  s.field = parse_field(c, top.need("field"), "field");
  if (const json* obs = top.find("obstacles")) {
    if (!obs->is_array()) fail(c, "obstacles", "expected an array of obstacles, got " + got(*obs));
    for (std::size_t i = 0; i < obs->size(); ++i)
      s.obstacles.push_back(parse_obstacle(c, (*obs)[i], at("obstacles", i)));
  }
  if (const json* seeds = top.find("seeds")) {
    if (!seeds->is_array()) fail(c, "seeds", "expected an array of seeds, got " + got(*seeds));
    for (std::size_t i = 0; i < seeds->size(); ++i)
      s.seeds.push_back(parse_seed(c, (*seeds)[i], at("seeds", i)));
  }
  if (const json* v = top.find("integration")) parse_integration(c, *v, "integration", s);
  if (const json* v = top.find("surface")) parse_surface_options(c, *v, "surface", s);
  if (const json* v = top.find("lifecycle")) parse_lifecycle(c, *v, "lifecycle", s);
  if (const json* v = top.find("colour")) parse_colour(c, *v, "colour", s);
  if (const json* v = top.find("output")) parse_output(c, *v, "output", s);
  s.simulation.threads = top.int_min("threads", 0, 0);
  return s;
}

Scene load_scene(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("scene '" + path.string() + "': file not found");
  if (fs::is_directory(path, ec))
    throw IoError("scene '" + path.string() + "': is a directory, not a scene file");
  if (!fs::is_regular_file(path, ec)) {
    throw IoError("scene '" + path.string() + "': not a regular file (a FIFO, socket or device)");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  if (!in) throw IoError("scene '" + path.string() + "': cannot read the file");
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  return parse_scene(content.str(), path, dir);
}

}  // namespace bubbles::io
