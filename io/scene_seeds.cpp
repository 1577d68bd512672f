// The "seeds" section of a scene (docs/scenes.md, seeds): each entry read into an io::SceneSeed
// through the key reader of io/scene_json.h, whose message rules hold here too; a "cell" seed's
// and a "cells" seed's corner files are read here, and their messages name the file and the
// line but never quote its text (a scene can name any file; io/message_text.h).
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "flow/seeds.h"
#include "geometry/exceptions.h"
#include "io/scene.h"
#include "io/scene_json.h"

namespace bubbles::io {

using namespace scene_detail;  // NOLINT: the key reader is this file's vocabulary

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
    case SceneSeed::Kind::grid:
      return "grid";
    case SceneSeed::Kind::cells:
      return "cells";
  }
  return "?";
}

std::size_t seed_cell_count(const SceneSeed& s) {
  switch (s.kind) {
    case SceneSeed::Kind::rake:
      return s.sizes.size();
    case SceneSeed::Kind::grid:
      return static_cast<std::size_t>(s.counts[0]) * static_cast<std::size_t>(s.counts[1]) *
             static_cast<std::size_t>(s.counts[2]);
    case SceneSeed::Kind::cells:
      return s.cells.size();
    case SceneSeed::Kind::box:
    case SceneSeed::Kind::grid_cell:
    case SceneSeed::Kind::cell:
      break;
  }
  return 1;
}

namespace {

const char* kCellNumbers = "24 numbers (8 corners x y z in VTK hexahedron order)";

// A file's text; IoError naming the key when it cannot be read.
std::string read_text(const Ctx& c, const fs::path& file, const std::string& key) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_io(c, key, "cannot read '" + file.string() + "'");
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) fail_io(c, key, "cannot read '" + file.string() + "'");
  return s.str();
}

// The text of a line without its '#' comment.
std::string_view uncommented(std::string_view line) {
  return line.substr(0, line.find('#'));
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
    const std::string text = read_text(c, file, o.key("file"));
    std::string content;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      content += std::string(uncommented(line)) + "\n";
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

// A "cells" seed's file: one cell of 24 numbers on each line that is not blank once its '#'
// comment is cut off. One cell a line (not 24 numbers in any layout) so that a message can name
// the line of the cell that is wrong.
void parse_cells_file(const Ctx& c, const Obj& o, SceneSeed& s) {
  const std::string key = o.key("file");
  s.file =
      file_path(c, o.need("file", "a text file of " + std::string(kCellNumbers) + " a line"), key);
  const std::string text = read_text(c, s.file, key);
  const std::string where = "cells file '" + s.file.string() + "'";
  std::size_t begin = 0;
  for (int line = 1; begin < text.size(); ++line) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view body = uncommented(std::string_view(text).substr(begin, end - begin));
    begin = end + 1;
    if (body.find_first_not_of(" \t\r\v\f,") == std::string_view::npos) continue;
    if (static_cast<long long>(s.cells.size()) >= flow::kMaxSeedCells)
      fail(c, key,
           where + ", line " + std::to_string(line) + ": more than " +
               std::to_string(flow::kMaxSeedCells) + " cells (the most one seed may make)");
    try {
      s.cells.push_back(geometry::parse_cell(body, where + ", line " + std::to_string(line)));
    } catch (const InvalidInput& e) {
      fail(c, key, e.what());
    }
    s.lines.push_back(line);
  }
  if (s.cells.empty())
    fail(c, key, where + ": no cells (expected one cell of " + kCellNumbers + " a line)");
}

// A rake's cube sizes: `sizes`, one per cube, or `count` cubes of one `size`.
void parse_rake_sizes(const Ctx& c, const Obj& o, SceneSeed& s) {
  const bool list = o.has("sizes"), counted = o.has("count") || o.has("size");
  if (list && counted)
    fail(c, o.path(), "give either 'sizes' (one per cube) or 'count' and 'size', not both");
  if (!list && !counted)
    fail(c, o.key("sizes"),
         "missing key (give 'sizes', one cube edge length per cube, or 'count' and 'size')");
  if (counted) {
    const int count =
        int_in(c, o.need("count", "a rake with 'size' needs 'count', the number of cubes"),
               o.key("count"), 1, static_cast<int>(flow::kMaxSeedCells));
    const double size = positive(
        c, o.need("size", "a rake with 'count' needs 'size', the cube edge length"), o.key("size"));
    s.sizes.assign(static_cast<std::size_t>(count), size);
    s.rake_count = true;
    return;
  }
  const json& sizes = *o.find("sizes");
  const std::string p = o.key("sizes");
  if (!sizes.is_array() || sizes.empty())
    fail(c, p, "expected a non-empty array of cube edge lengths, got " + got(sizes));
  if (static_cast<long long>(sizes.size()) > flow::kMaxSeedCells)
    require(c, p, false, "at most " + std::to_string(flow::kMaxSeedCells) + " sizes",
            static_cast<double>(sizes.size()));
  for (std::size_t i = 0; i < sizes.size(); ++i) s.sizes.push_back(positive(c, sizes[i], at(p, i)));
}

// A grid seed: the box it fills (a box seed's keys), the counts along its axes and the fill.
void parse_grid(const Ctx& c, const Obj& o, SceneSeed& s) {
  const Obj box(c, o.need("box", "the box the grid fills: 'centre', 'size', 'orientation'"),
                o.key("box"), {"centre", "size", "orientation"}, "for a grid seed's box");
  s.box.centre = vec3(c, box.need("centre"), box.key("centre"));
  s.box.size = box_size(c, box.need("size"), box.key("size"));
  if (const json* r = box.find("orientation"))
    s.box.orientation = rotation_matrix(c, *r, box.key("orientation"));

  const json& counts = o.need("counts", "bubbles along the box's axes: [nx, ny, nz]");
  const std::string p = o.key("counts");
  if (counts.is_number()) {
    s.counts.fill(int_at_least(c, counts, p, 1));
  } else if (counts.is_array() && counts.size() == 3) {
    for (std::size_t a = 0; a < 3; ++a) s.counts[a] = int_at_least(c, counts[a], at(p, a), 1);
  } else {
    fail(c, p, "expected 3 integers [nx, ny, nz] >= 1, or one for all three, got " + got(counts));
  }
  const double total = double(s.counts[0]) * double(s.counts[1]) * double(s.counts[2]);
  require(c, p, total <= double(flow::kMaxSeedCells),
          "at most " + std::to_string(flow::kMaxSeedCells) + " bubbles in all (nx ny nz)", total);
  if (const json* f = o.find("fill")) {
    s.fill = number(c, *f, o.key("fill"));
    require(c, o.key("fill"), s.fill > 0 && s.fill <= 1, "in (0, 1]", s.fill);
  }
}

}  // namespace

namespace scene_detail {

SceneSeed parse_seed(const Ctx& c, const json& j, const std::string& path) {
  const Keys types = {"box", "grid_cell", "rake", "cell", "grid", "cells"};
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
      keys.insert(keys.end(), {"i", "j", "k", "block"});
      break;
    case SceneSeed::Kind::rake:
      keys.insert(keys.end(), {"start", "end", "sizes", "count", "size"});
      break;
    case SceneSeed::Kind::cell:
      keys.insert(keys.end(), {"corners", "file", "preset", "random_seed", "scale", "translate"});
      break;
    case SceneSeed::Kind::grid:
      keys.insert(keys.end(), {"box", "counts", "fill"});
      break;
    case SceneSeed::Kind::cells:
      keys.insert(keys.end(), {"file"});
      break;
  }
  const Obj o(c, j, path, keys, context);
  s.name = o.str("name", path);
  if (s.name.empty()) fail(c, o.key("name"), "expected a non-empty name");
  switch (s.kind) {
    case SceneSeed::Kind::box: {
      s.box.centre = vec3(c, o.need("centre"), o.key("centre"));
      s.box.size = box_size(c, o.need("size"), o.key("size"));
      if (const json* r = o.find("orientation"))
        s.box.orientation = rotation_matrix(c, *r, o.key("orientation"));
      break;
    }
    case SceneSeed::Kind::grid_cell:
      for (std::size_t a = 0; a < 3; ++a) {
        const std::string k(1, "ijk"[a]);
        s.index[a] = int_at_least(c, o.need(k), o.key(k), 0);
      }
      if (const json* b = o.find("block")) s.block = int_at_least(c, *b, o.key("block"), 0);
      break;
    case SceneSeed::Kind::rake:
      s.start = vec3(c, o.need("start"), o.key("start"));
      s.end = vec3(c, o.need("end"), o.key("end"));
      parse_rake_sizes(c, o, s);
      break;
    case SceneSeed::Kind::cell:
      s.cell = parse_cell_corners(c, o);
      break;
    case SceneSeed::Kind::grid:
      parse_grid(c, o, s);
      break;
    case SceneSeed::Kind::cells:
      parse_cells_file(c, o, s);
      break;
  }
  return s;
}

}  // namespace scene_detail

}  // namespace bubbles::io
