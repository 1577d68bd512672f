#include "io/scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <utility>

#include "flow/analytic.h"
#include "flow/integrate.h"
#include "geometry/exceptions.h"
#include "geometry/obstacle_shapes.h"
#include "geometry/topology.h"
#include "io/grid_fields.h"
#include "io/mesh_io.h"
#include "io/scene_error.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml_reader.h"

namespace bubbles::io {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Keys = std::vector<std::string>;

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

const char* to_string(SceneSeed::Kind kind) {
  switch (kind) {
    case SceneSeed::Kind::box:
      return "box";
    case SceneSeed::Kind::grid_cell:
      return "grid_cell";
    case SceneSeed::Kind::rake:
      return "rake";
    case SceneSeed::Kind::cell:
      return "cell";
  }
  return "?";
}


namespace {

// ---- Messages ----------------------------------------------------------------------------------

struct Ctx {
  std::string file;  // the scene, as named in messages
  fs::path dir;      // relative paths resolve here
};

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string at(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string where(const std::string& path) {
  return path.empty() ? "(top level)" : path;
}

[[noreturn]] void fail(const Ctx& c, const std::string& path, const std::string& what) {
  throw InvalidInput("scene '" + c.file + "': " + where(path) + ": " + what);
}
[[noreturn]] void fail_io(const Ctx& c, const std::string& path, const std::string& what) {
  throw IoError("scene '" + c.file + "': " + where(path) + ": " + what);
}

// What the file holds there, for "expected X, got Y" (short: long values are cut).
std::string got(const json& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + text;
}

// "a, b or c" (or "a, b and c").
std::string list(const Keys& words, const char* last = " or ") {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += i + 1 == words.size() ? last : ", ";
    out += words[i];
  }
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the closest option within a few edits, else "".
std::string did_you_mean(const std::string& word, const Keys& options) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& o : options) {
    const std::size_t d = edit_distance(word, o);
    if (d < best_d && d < std::max(word.size(), o.size())) {
      best_d = d;
      best = o;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// ---- Values ------------------------------------------------------------------------------------

double number(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_number()) fail(c, path, "expected a number, got " + got(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(c, path, "expected a finite number, got " + got(j));
  return v;
}

int integer(const Ctx& c, const json& j, const std::string& path) {
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v < -2147483647 || v > 2147483647) fail(c, path, "integer out of range: " + j.dump());
    return static_cast<int>(v);
  }
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 2147483647.0)
      return static_cast<int>(v);
  }
  fail(c, path, "expected an integer, got " + got(j));
}

bool boolean(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_boolean()) fail(c, path, "expected true or false, got " + got(j));
  return j.get<bool>();
}

std::string text(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_string()) fail(c, path, "expected a string, got " + got(j));
  return j.get<std::string>();
}

Vec3 vec3(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    fail(c, path, "expected an array of 3 numbers [x, y, z], got " + got(j));
  return Vec3(number(c, j[0], at(path, 0)), number(c, j[1], at(path, 1)),
              number(c, j[2], at(path, 2)));
}

// One of `options`, as its index.
std::size_t choice(const Ctx& c, const json& j, const std::string& path, const Keys& options,
                   const std::string& what) {
  const std::string s = text(c, j, path);
  for (std::size_t i = 0; i < options.size(); ++i)
    if (s == options[i]) return i;
  fail(c, path,
       "unknown " + what + " '" + s + "'" + did_you_mean(s, options) + "; expected " +
           list(options));
}

std::string show(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void require(const Ctx& c, const std::string& path, bool ok, const std::string& rule, double v) {
  if (!ok) fail(c, path, "out of range: must be " + rule + ", got " + show(v));
}
double positive(const Ctx& c, const json& j, const std::string& path) {
  const double v = number(c, j, path);
  require(c, path, v > 0, "> 0", v);
  return v;
}
double non_negative(const Ctx& c, const json& j, const std::string& path) {
  const double v = number(c, j, path);
  require(c, path, v >= 0, ">= 0", v);
  return v;
}
int int_at_least(const Ctx& c, const json& j, const std::string& path, int lo) {
  const int v = integer(c, j, path);
  require(c, path, v >= lo, ">= " + std::to_string(lo), v);
  return v;
}
int int_in(const Ctx& c, const json& j, const std::string& path, int lo, int hi) {
  const int v = integer(c, j, path);
  require(c, path, v >= lo && v <= hi, "in " + std::to_string(lo) + ".." + std::to_string(hi), v);
  return v;
}

// A file the scene refers to: absolute (relative paths against the scene's directory), and it
// must exist as a file.
fs::path file_path(const Ctx& c, const json& j, const std::string& path) {
  const std::string s = text(c, j, path);
  if (s.empty()) fail(c, path, "expected a file name, got an empty string");
  fs::path p(s);
  if (p.is_relative()) p = c.dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::exists(p, ec)) fail_io(c, path, "file not found: '" + p.string() + "'");
  if (fs::is_directory(p, ec)) fail_io(c, path, "'" + p.string() + "' is a directory, not a file");
  if (!fs::is_regular_file(p, ec)) {
    fail_io(c, path, "'" + p.string() + "' is not a regular file (a FIFO, socket or device)");
  }
  return p;
}

// An object whose keys must all be in `known` (checked first, so that a typo is reported as
// such rather than as the missing key it was meant to be).
class Obj {
 public:
  Obj(const Ctx& c, const json& j, std::string path, Keys known, const std::string& context = "")
      : c_(c), j_(j), path_(std::move(path)), known_(std::move(known)) {
    if (!j.is_object()) fail(c, path_, "expected an object, got " + got(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
      fail(c, join(path_, it.key()),
           "unknown key" + (context.empty() ? "" : " " + context) + did_you_mean(it.key(), known_) +
               "; known keys: " + list(known_, " and "));
    }
  }
  const json* find(const std::string& key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  bool has(const std::string& key) const { return find(key) != nullptr; }
  const json& need(const std::string& key, const std::string& why = "") const {
    const json* p = find(key);
    if (!p) fail(c_, join(path_, key), "missing key" + (why.empty() ? "" : " (" + why + ")"));
    return *p;
  }
  std::string key(const std::string& k) const { return join(path_, k); }
  const std::string& path() const { return path_; }

  // Optional values: `fn(json, path)` when present, else `fallback`.
  template <class T, class Fn>
  T get(const std::string& k, T fallback, Fn&& fn) const {
    const json* p = find(k);
    return p ? fn(*p, key(k)) : fallback;
  }
  double num(const std::string& k, double fallback) const {
    return get(k, fallback, [&](const json& j, const std::string& p) { return number(c_, j, p); });
  }
  double pos(const std::string& k, double fallback) const {
    return get(k, fallback,
               [&](const json& j, const std::string& p) { return positive(c_, j, p); });
  }
  double nonneg(const std::string& k, double fallback) const {
    return get(k, fallback,
               [&](const json& j, const std::string& p) { return non_negative(c_, j, p); });
  }
  int int_min(const std::string& k, int fallback, int lo) const {
    return get(k, fallback,
               [&](const json& j, const std::string& p) { return int_at_least(c_, j, p, lo); });
  }
  int int_range(const std::string& k, int fallback, int lo, int hi) const {
    return get(k, fallback,
               [&](const json& j, const std::string& p) { return int_in(c_, j, p, lo, hi); });
  }
  bool flag(const std::string& k, bool fallback) const {
    return get(k, fallback, [&](const json& j, const std::string& p) { return boolean(c_, j, p); });
  }
  std::string str(const std::string& k, std::string fallback) const {
    return get(k, fallback, [&](const json& j, const std::string& p) { return text(c_, j, p); });
  }
  Vec3 v3(const std::string& k, const Vec3& fallback) const {
    return get(k, fallback, [&](const json& j, const std::string& p) { return vec3(c_, j, p); });
  }

 private:
  const Ctx& c_;
  const json& j_;
  std::string path_;
  Keys known_;
};

// The "type" of a polymorphic object, as an index into `types`.
std::size_t type_of(const Ctx& c, const json& j, const std::string& path, const Keys& types,
                    const std::string& what) {
  if (!j.is_object()) fail(c, path, "expected an object, got " + got(j));
  const auto it = j.find("type");
  if (it == j.end())
    fail(c, join(path, "type"), "missing key (the " + what + ": " + list(types) + ")");
  return choice(c, *it, join(path, "type"), types, what);
}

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
    case SceneShape::Kind::box: {
      const json& size = o.need("size");
      if (size.is_number()) {
        sh.size = Vec3::Constant(positive(c, size, o.key("size")));
      } else {
        sh.size = vec3(c, size, o.key("size"));
        for (std::size_t a = 0; a < 3; ++a)
          require(c, at(o.key("size"), a), sh.size[a] > 0, "> 0", sh.size[a]);
      }
      break;
    }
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

Plot3dOptions::Choice auto_yes_no(const Ctx& c, const json& j, const std::string& path) {
  if (j.is_boolean()) return j.get<bool>() ? Plot3dOptions::Choice::yes : Plot3dOptions::Choice::no;
  if (j.is_string() && j.get<std::string>() == "auto") return Plot3dOptions::Choice::automatic;
  fail(c, path, "expected \"auto\", true or false, got " + got(j));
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
      const Obj o(c, j, path, {"type", "file", "vectors"}, context);
      f.file = file_path(c, o.need("file"), o.key("file"));
      f.vectors = o.str("vectors", "");
      break;
    }
    case SceneField::Kind::plot3d: {
      const Obj o(c, j, path,
                  {"type", "grid", "solution", "byte_order", "precision", "record_markers",
                   "multi_block", "iblank", "bad_density"},
                  context);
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
      f.body_name = j.contains("name")    ? text(c, j["name"], join(path, "name"))
                    : f.body.file.empty() ? to_string(f.body.shape.kind)
                                          : f.body.file.stem().string();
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
  ob.name = j.contains("name")        ? text(c, j["name"], join(path, "name"))
            : ob.surface.file.empty() ? to_string(ob.surface.shape.kind)
                                      : ob.surface.file.stem().string();
  if (ob.name.empty()) fail(c, join(path, "name"), "expected a non-empty name");
  return ob;
}

// A rotation given as {"axis": [x, y, z], "degrees": a} or as a 3x3 matrix, row by row.
Eigen::Matrix3d parse_orientation(const Ctx& c, const json& j, const std::string& path) {
  Eigen::Matrix3d r;
  if (j.is_object()) {
    const Obj o(c, j, path, {"axis", "degrees"}, "for an axis-angle orientation");
    const Vec3 axis = vec3(c, o.need("axis"), o.key("axis"));
    if (!(axis.norm() > 0)) fail(c, o.key("axis"), "out of range: the axis must not be zero");
    const double degrees = number(c, o.need("degrees"), o.key("degrees"));
    r = Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
    return r;
  }
  if (!j.is_array() || j.size() != 3)
    fail(c, path,
         "expected {\"axis\": [x, y, z], \"degrees\": a} or a 3x3 rotation matrix (3 rows of 3 "
         "numbers), got " +
             got(j));
  for (std::size_t row = 0; row < 3; ++row) {
    const Vec3 v = vec3(c, j[row], at(path, row));
    r.row(static_cast<Eigen::Index>(row)) = v.transpose();
  }
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (!(orthogonality <= 1e-9))
    fail(c, path,
         "out of range: not a rotation (R^T R differs from the identity by " + show(orthogonality) +
             "; the rows must be orthonormal to 1e-9)");
  if (!(r.determinant() > 0))
    fail(c, path, "out of range: a reflection (determinant -1), not a rotation");
  return r;
}

// The corners of a "cell" seed: inline, from a file of 24 numbers ('#' comments), or a preset.
geometry::HexCell parse_cell_corners(const Ctx& c, const Obj& o) {
  const int sources = int(o.has("corners")) + int(o.has("file")) + int(o.has("preset"));
  if (sources != 1)
    fail(c, sources ? o.path() : o.key("corners"),
         sources ? "give one of 'corners', 'file' or 'preset', not several"
                 : "missing key (give 'corners', 8 points, or 'file' or 'preset')");
  geometry::HexCell cell;
  if (const json* j = o.find("corners")) {
    const std::string p = o.key("corners");
    if (!j->is_array() || j->size() != 8)
      fail(c, p, "expected 8 points [x, y, z] in VTK hexahedron order, got " + got(*j));
    for (std::size_t i = 0; i < 8; ++i) cell.corners[i] = vec3(c, (*j)[i], at(p, i));
  } else if (const json* j = o.find("file")) {
    const fs::path file = file_path(c, *j, o.key("file"));
    std::ifstream in(file);
    if (!in) fail_io(c, o.key("file"), "cannot read '" + file.string() + "'");
    std::string content, line;
    while (std::getline(in, line)) content += line.substr(0, line.find('#')) + "\n";
    try {
      cell = geometry::parse_cell(content, file.string());
    } catch (const InvalidInput& e) {
      fail(c, o.key("file"), e.what());
    }
  } else {
    const Keys presets = {"cube", "concave", "twisted", "thin", "random"};
    const std::string name =
        presets[choice(c, *o.find("preset"), o.key("preset"), presets, "cell preset")];
    const int seed = o.int_min("random_seed", 1, 0);
    cell = geometry::preset_cell(name, static_cast<std::uint64_t>(seed));
  }
  const double scale = o.pos("scale", 1);
  const Vec3 translate = o.v3("translate", Vec3::Zero());
  for (Vec3& p : cell.corners) p = scale * p + translate;
  return cell;
}

SceneSeed parse_seed(const Ctx& c, const json& j, const std::string& path) {
  const Keys types = {"box", "grid_cell", "rake", "cell"};
  SceneSeed s;
  s.kind = static_cast<SceneSeed::Kind>(type_of(c, j, path, types, "seed type"));
  s.key = path;
  const std::string context = "for a " + types[static_cast<std::size_t>(s.kind)] + " seed";
  Keys keys = {"type", "name"};
  switch (s.kind) {
    case SceneSeed::Kind::box:
      keys.insert(keys.end(), {"centre", "size", "orientation"});
      break;
    case SceneSeed::Kind::grid_cell:
      keys.insert(keys.end(), {"i", "j", "k"});
      break;
    case SceneSeed::Kind::rake:
      keys.insert(keys.end(), {"start", "end", "sizes"});
      break;
    case SceneSeed::Kind::cell:
      keys.insert(keys.end(), {"corners", "file", "preset", "random_seed", "scale", "translate"});
      break;
  }
  const Obj o(c, j, path, keys, context);
  s.name = o.str("name", path);
  if (s.name.empty()) fail(c, o.key("name"), "expected a non-empty name");
  switch (s.kind) {
    case SceneSeed::Kind::box: {
      s.box.centre = vec3(c, o.need("centre"), o.key("centre"));
      const json& size = o.need("size");
      if (size.is_number()) {
        s.box.size = Vec3::Constant(positive(c, size, o.key("size")));
      } else {
        s.box.size = vec3(c, size, o.key("size"));
        for (std::size_t a = 0; a < 3; ++a)
          require(c, at(o.key("size"), a), s.box.size[a] > 0, "> 0", s.box.size[a]);
      }
      if (const json* r = o.find("orientation"))
        s.box.orientation = parse_orientation(c, *r, o.key("orientation"));
      break;
    }
    case SceneSeed::Kind::grid_cell:
      for (std::size_t a = 0; a < 3; ++a) {
        const std::string k(1, "ijk"[a]);
        s.index[a] = int_at_least(c, o.need(k), o.key(k), 0);
      }
      break;
    case SceneSeed::Kind::rake: {
      s.start = vec3(c, o.need("start"), o.key("start"));
      s.end = vec3(c, o.need("end"), o.key("end"));
      const json& sizes = o.need("sizes");
      const std::string p = o.key("sizes");
      if (!sizes.is_array() || sizes.empty())
        fail(c, p, "expected a non-empty array of cube edge lengths, got " + got(sizes));
      for (std::size_t i = 0; i < sizes.size(); ++i)
        s.sizes.push_back(positive(c, sizes[i], at(p, i)));
      break;
    }
    case SceneSeed::Kind::cell:
      s.cell = parse_cell_corners(c, o);
      break;
  }
  return s;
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
              {"depth", "fairing", "iterations_per_level", "final_iterations", "lambda",
               "hibernate_face_centres", "hard_rule", "containment_margin"});
  geometry::SurfaceOptions& so = s.surface;
  so.depth = o.int_range("depth", so.depth, 0, geometry::kMaxDepth);
  if (const json* f = o.find("fairing")) {
    const Keys ops = {"none", "umbrella", "curvature-weighted"};
    so.fairing = geometry::parse_fairing_operator(
        ops[choice(c, *f, o.key("fairing"), ops, "fairing operator")]);
  }
  so.iterations_per_level = o.int_min("iterations_per_level", so.iterations_per_level, 0);
  so.final_iterations = o.int_min("final_iterations", so.final_iterations, 0);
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
}

// A life-cycle switch: true / false, or an object of options (enabled unless "enabled": false).
// Returns the object to read the options from, or null.
const json* switch_section(const Ctx& c, const json& j, const std::string& path, bool& enabled) {
  if (j.is_boolean()) {
    enabled = j.get<bool>();
    return nullptr;
  }
  if (!j.is_object()) fail(c, path, "expected true, false or an object of options, got " + got(j));
  enabled = true;
  return &j;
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
  const Obj o(c, j, path, {"scalar", "map", "range", "checker"});
  SceneColour& col = s.colour;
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

// A list of small integers in [0, hi], each once.
std::vector<int> index_list(const Ctx& c, const json& j, const std::string& path, int hi,
                            const std::string& what) {
  if (!j.is_array()) fail(c, path, "expected an array of " + what + ", got " + got(j));
  std::vector<int> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const int v = int_in(c, j[i], at(path, i), 0, hi);
    if (std::find(out.begin(), out.end(), v) != out.end())
      fail(c, at(path, i), "duplicate " + std::to_string(v));
    out.push_back(v);
  }
  return out;
}

void parse_output(const Ctx& c, const json& j, const std::string& path, Scene& s) {
  const Obj o(c, j, path, {"formats", "every", "ply_binary", "traces", "spline_reference"});
  SceneOutput& out = s.output;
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

// ---- JSON syntax -------------------------------------------------------------------------------

// Rejects a key given twice in one object (the JSON library would keep the last silently),
// naming its key path. Runs as the parser's callback.
class DuplicateKeys {
 public:
  explicit DuplicateKeys(const Ctx& c) : c_(c) {}
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames_.push_back({event == json::parse_event_t::array_start, child_path(), {}, "", -1});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.last_key = parsed.get<std::string>();
        if (!f.keys.insert(f.last_key).second)
          fail(c_, join(f.path, f.last_key), "duplicate key (given twice in the same object)");
        break;
      }
      case json::parse_event_t::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::string path;
    std::set<std::string> keys;
    std::string last_key;
    long index;
  };
  // The path of a container that starts now, as the current frame's next element.
  std::string child_path() {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    if (f.array) return at(f.path, static_cast<std::size_t>(++f.index));
    return join(f.path, f.last_key);
  }
  const Ctx& c_;
  std::vector<Frame> frames_;
};

}  // namespace

Scene parse_scene(const std::string& text_in, const fs::path& source, const fs::path& directory) {
  Ctx c{source.string(), fs::absolute(directory).lexically_normal()};
  json root;
  try {
    root = json::parse(text_in, DuplicateKeys(c), /*allow_exceptions=*/true,
                       /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    // Line and column of the byte where the parser stopped.
    const std::size_t stop = std::min<std::size_t>(e.byte, text_in.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < stop; ++i) {
      if (text_in[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const std::size_t colon = what.find(": ");  // drop the library's own position prefix
    if (colon != std::string::npos) what = what.substr(colon + 2);
    // The library quotes what it last read ("last read: '...'"): not repeated, a message names
    // the place but never shows a file's contents.
    const std::size_t quoted = what.find("; last read:");
    if (quoted != std::string::npos) what = what.substr(0, quoted);
    throw IoError("scene '" + c.file + "': JSON syntax error at line " + std::to_string(line) +
                  ", column " + std::to_string(column) + ": " + what);
  } catch (const json::exception& e) {
    // E.g. out_of_range 406, a number too large for a double (found by fuzz/fuzz_scene.cpp);
    // the library gives no position for these.
    std::string what = e.what();
    const std::size_t end = what.find("] ");  // drop the library's "[json.exception...] "
    if (end != std::string::npos) what = what.substr(end + 2);
    throw IoError("scene '" + c.file + "': JSON error: " + what);
  }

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
  s.simulation.record_history = s.output.traces();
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

// ---- Building ----------------------------------------------------------------------------------

namespace {

geometry::ShapeMesh surface_mesh(const SceneSurface& s) {
  if (!s.file.empty()) {
    MeshData m = read_mesh(s.file.string());
    for (Vec3& p : m.positions) p = s.scale * p + s.translate;
    return {std::move(m.positions), std::move(m.triangles)};
  }
  const SceneShape& sh = s.shape;
  switch (sh.kind) {
    case SceneShape::Kind::sphere:
      return geometry::icosphere(sh.centre, sh.radius, sh.subdivisions);
    case SceneShape::Kind::box:
      return geometry::box_mesh(sh.centre - 0.5 * sh.size, sh.centre + 0.5 * sh.size);
    case SceneShape::Kind::cylinder:
      return geometry::cylinder_mesh(sh.centre - 0.5 * sh.length * sh.axis,
                                     sh.centre + 0.5 * sh.length * sh.axis, sh.radius, sh.segments);
  }
  return {};
}

std::shared_ptr<const geometry::Obstacle> make_obstacle(const std::string& name,
                                                        const SceneSurface& s) {
  geometry::ShapeMesh m = surface_mesh(s);
  try {
    return std::make_shared<const geometry::Obstacle>(name, std::move(m.positions),
                                                      std::move(m.triangles), s.options);
  } catch (const InvalidInput& e) {
    // Name the mesh file too: the obstacle's name is only its stem.
    if (s.file.empty()) throw;
    throw InvalidInput("mesh file '" + s.file.string() + "': " + e.what());
  }
}

}  // namespace

SceneObjects build_scene(const Scene& scene) {
  using scene_detail::with_key;
  const std::string file = scene.source.string();
  SceneObjects out;
  out.source = scene.source;
  out.steps = scene.steps;
  out.simulation = scene.simulation;
  out.surface = scene.surface;

  const SceneField& f = scene.field;
  with_key(file, "field", [&] {
    switch (f.kind) {
      case SceneField::Kind::analytic:
        out.field = flow::make_analytic_field(f.name, f.parameters);
        break;
      case SceneField::Kind::vtk: {
        VtkReadOptions options;
        options.vectors = f.vectors;
        out.field = make_field(read_vtk_dataset(f.file.string(), options));  // legacy or XML
        break;
      }
      case SceneField::Kind::plot3d:
        out.field = make_grid_field(read_plot3d(f.grid.string(), f.solution.string(), f.plot3d));
        break;
      case SceneField::Kind::panel_flow: {
        auto body = make_obstacle(f.body_name, f.body);
        out.field = std::make_shared<const flow::PanelPotentialFlow>(body, f.free_stream, f.panel);
        if (f.add_as_obstacle) out.obstacles.push_back(body);
        break;
      }
    }
  });

  for (const SceneObstacle& ob : scene.obstacles)
    with_key(file, ob.key, [&] { out.obstacles.push_back(make_obstacle(ob.name, ob.surface)); });

  for (const SceneSeed& s : scene.seeds) {
    std::vector<SceneSeedCell> cells;
    with_key(file, s.key, [&] {
      switch (s.kind) {
        case SceneSeed::Kind::box:
          cells.push_back({s.key, s.name, flow::seed_box(s.box)});
          break;
        case SceneSeed::Kind::grid_cell: {
          const auto* grid = dynamic_cast<const flow::CurvilinearGridField*>(out.field.get());
          if (!grid)
            throw InvalidInput(
                "a grid_cell seed needs a curvilinear grid field (PLOT3D, or VTK "
                "STRUCTURED_GRID); the field is " +
                out.field->describe());
          cells.push_back(
              {s.key, s.name, flow::seed_grid_cell(*grid, s.index[0], s.index[1], s.index[2])});
          break;
        }
        case SceneSeed::Kind::rake: {
          const std::vector<geometry::HexCell> cubes = flow::seed_rake(s.start, s.end, s.sizes);
          for (std::size_t k = 0; k < cubes.size(); ++k)
            cells.push_back({s.key + ".sizes[" + std::to_string(k) + "]",
                             s.name + "[" + std::to_string(k) + "]", cubes[k]});
          break;
        }
        case SceneSeed::Kind::cell:
          cells.push_back({s.key, s.name, s.cell});
          break;
      }
    });
    for (const SceneSeedCell& cell : cells) {
      with_key(file, cell.key, [&] {
        if (out.obstacles.empty()) flow::check_seed(cell.cell, *out.field, nullptr, cell.name);
        for (const auto& ob : out.obstacles)
          flow::check_seed(cell.cell, *out.field, ob.get(), cell.name);
      });
      out.seeds.push_back(cell);
    }
  }
  return out;
}

}  // namespace bubbles::io
