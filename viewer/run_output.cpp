#include "viewer/run_output.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "io/point_arrays.h"
#include "io/vtk_xml.h"

namespace bubbles::viewer {
namespace {

namespace fs = std::filesystem;

// bubbles_NNNNN.ply -> NNNNN, or -1.
int step_of(const fs::path& p) {
  const std::string stem = p.stem().string();
  if (stem.rfind("bubbles_", 0) != 0 || stem.size() == 8) return -1;
  const std::string digits = stem.substr(8);
  if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return -1;
  return std::stoi(digits);
}

// ---- a PLY reader for the run's own files: scalar vertex properties, list face properties ----

struct Property {
  std::string name, type, count_type;  // count_type set for a list
};
struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

class Reader {
 public:
  Reader(const std::string& path, const std::string& bytes, std::size_t at, bool ascii, bool big)
      : path_(path), bytes_(bytes), at_(at), ascii_(ascii), big_(big) {
    if (ascii_) text_.str(bytes_.substr(at_));
  }
  double value(const std::string& type) {
    if (ascii_) {
      double v = 0;
      if (!(text_ >> v))
        throw IoError("'" + path_ + "': PLY data ends early or holds a non-number");
      return v;
    }
    const int n = type_size(type);
    if (at_ + static_cast<std::size_t>(n) > bytes_.size())
      throw IoError("'" + path_ + "': PLY data is truncated at byte " + std::to_string(at_));
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    if (big_) std::reverse(b, b + n);
    const std::string& t = type;
    if (t == "char" || t == "int8") return static_cast<signed char>(b[0]);
    if (t == "uchar" || t == "uint8") return b[0];
    if (t == "short" || t == "int16") return get<std::int16_t>(b);
    if (t == "ushort" || t == "uint16") return get<std::uint16_t>(b);
    if (t == "int" || t == "int32") return get<std::int32_t>(b);
    if (t == "uint" || t == "uint32") return get<std::uint32_t>(b);
    if (t == "float" || t == "float32") return get<float>(b);
    return get<double>(b);
  }

 private:
  template <class T>
  static double get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  const std::string& path_;
  const std::string& bytes_;
  std::size_t at_;
  bool ascii_, big_;
  std::istringstream text_;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::size_t RunOutput::index_of(int step) const {
  if (steps.empty()) throw InvalidInput("run output '" + directory + "' has no steps");
  if (step > steps.back().step) {
    throw InvalidInput("--step " + std::to_string(step) + " is beyond the last step written in '" +
                       directory + "', step " + std::to_string(steps.back().step));
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].step == step) return i;
    if (steps[i].step > step) {
      throw InvalidInput("--step " + std::to_string(step) + " was not written in '" + directory +
                         "': the nearest written steps are " +
                         (i > 0 ? std::to_string(steps[i - 1].step) + " and " : std::string()) +
                         std::to_string(steps[i].step));
    }
  }
  return steps.size() - 1;
}

bool is_run_output(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_regular_file(p, ec)) return p.extension() == ".pvd";
  if (!fs::is_directory(p, ec)) return false;
  if (fs::exists(p / "bubbles.pvd", ec)) return true;
  for (const auto& e : fs::directory_iterator(p, ec))
    if (e.path().extension() == ".ply" && step_of(e.path()) >= 0) return true;
  return false;
}

RunOutput open_run_output(const std::string& path) {
  RunOutput out;
  std::error_code ec;
  fs::path pvd = fs::path(path);
  if (fs::is_directory(pvd, ec)) {
    out.directory = pvd.string();
    pvd /= "bubbles.pvd";
  } else {
    out.directory = pvd.parent_path().string();
  }
  if (fs::exists(pvd, ec)) {
    for (const io::PvdEntry& e : io::read_pvd(pvd.string())) {
      if (e.part != 0) continue;
      const fs::path file = pvd.parent_path() / e.file;
      const fs::path ply = fs::path(file).replace_extension(".ply");
      const int step = step_of(ply);
      if (step < 0) continue;  // not a bubbles step (another dataset in the collection)
      if (!fs::exists(ply, ec)) {
        throw IoError("'" + pvd.string() + "' lists '" + e.file + "' but '" + ply.string() +
                      "' is missing (render and view read the PLY files: the scene's output "
                      "formats need \"ply\")");
      }
      out.steps.push_back({step, e.time, ply.string()});
    }
  } else {
    for (const auto& e : fs::directory_iterator(out.directory, ec)) {
      const int step = step_of(e.path());
      if (e.path().extension() == ".ply" && step >= 0)
        out.steps.push_back({step, 0, e.path().string()});
    }
  }
  std::sort(out.steps.begin(), out.steps.end(),
            [](const OutputStep& a, const OutputStep& b) { return a.step < b.step; });
  if (out.steps.empty()) {
    throw IoError("'" + path + "' holds no bubble steps (bubbles_NNNNN.ply of a `bubbles run`)");
  }
  // What the run coloured by: colour.array is the .vtp's active scalars (io/series_writer.cpp).
  const fs::path vtp = fs::path(out.steps.front().ply).replace_extension(".vtp");
  if (fs::exists(vtp, ec)) out.colour_array = vtp_active_scalars(vtp.string());
  return out;
}

std::string vtp_active_scalars(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "'");
  // The PointData tag opens the piece (io/vtk_xml.cpp): the head of the file holds it.
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const std::size_t tag = head.find("<PointData");
  if (tag == std::string::npos) return "";
  const std::size_t end = head.find('>', tag);
  const std::size_t at = head.find(" Scalars=\"", tag);
  if (at == std::string::npos || end == std::string::npos || at > end) return "";
  const std::size_t first = at + 10, last = head.find('"', first);
  if (last == std::string::npos || last > end) return "";
  std::string name;
  for (std::size_t i = first; i < last; ++i) {  // undo xml_escape
    if (head[i] != '&') {
      name += head[i];
      continue;
    }
    static const std::pair<const char*, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool known = false;
    for (const auto& [entity, c] : kEntities) {
      if (head.compare(i, std::strlen(entity), entity) == 0) {
        name += c;
        i += std::strlen(entity) - 1;
        known = true;
        break;
      }
    }
    if (!known) name += '&';
  }
  return name;
}

OutputBubbles read_output_bubbles(const std::string& path, const std::string& array) {
  const std::string bytes = read_all(path);
  const auto fail = [&](const std::string& what) { return IoError("'" + path + "': " + what); };
  if (bytes.rfind("ply", 0) != 0) throw fail("not a PLY file");
  const std::size_t end = bytes.find("end_header");
  if (end == std::string::npos) throw fail("PLY header has no end_header");
  std::size_t data = bytes.find('\n', end);
  if (data == std::string::npos) throw fail("PLY header has no end_header line");
  ++data;
  std::istringstream header(bytes.substr(0, end));
  std::string line, format;
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream w(line);
    std::string key;
    w >> key;
    if (key == "format") {
      w >> format;
    } else if (key == "element") {
      Element e;
      w >> e.name >> e.count;
      if (!w) throw fail("malformed PLY element line");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) throw fail("PLY property before any element");
      Property p;
      std::string type;
      w >> type;
      if (type == "list") {
        w >> p.count_type >> p.type >> p.name;
        if (!type_size(p.count_type)) throw fail("PLY list of unknown count type");
      } else {
        p.type = type;
        w >> p.name;
      }
      if (!w || !type_size(p.type)) throw fail("PLY property '" + p.name + "' of unknown type");
      elements.back().properties.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    throw fail("unknown PLY format");
  Reader r(path, bytes, data, ascii, format == "binary_big_endian");

  OutputBubbles out;
  bool has_vertices = false;
  std::string array_property;
  std::map<std::int64_t, flow::RecordedBubble> bubbles;
  for (const Element& e : elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    std::map<std::string, int> at;
    for (std::size_t i = 0; i < e.properties.size(); ++i)
      at[e.properties[i].name] = static_cast<int>(i);
    if (vertex) {
      has_vertices = true;
      for (const char* need : {"x", "y", "z", "bubble_id", "volume", "relative_volume", "speed"})
        if (!at.count(need))
          throw fail(std::string("PLY vertices have no '") + need + "' property");
      if (!array.empty()) {
        // The array by its own name, else by the name the run gave its PLY property.
        array_property = at.count(array) ? array : io::ply_property_name(array);
        if (!at.count(array_property)) {
          std::string names;
          for (const Property& p : e.properties) names += (names.empty() ? "" : ", ") + p.name;
          throw fail("PLY vertices have no property '" + array_property +
                     "' for the point array '" + array + "' (its vertex properties: " + names +
                     "; a run writes a point array per vertex when its scene names it in "
                     "colour.array or output.point_arrays)");
        }
        out.vertex_array = array;
        out.vertex_values.reserve(e.count);
      }
      if (e.count > bytes.size()) throw fail("PLY vertex count exceeds the file");
      out.positions.reserve(e.count);
      out.vertex_bubble.reserve(e.count);
    }
    if (face && e.count > bytes.size()) throw fail("PLY face count exceeds the file");
    std::vector<double> v(e.properties.size());
    for (std::size_t k = 0; k < e.count; ++k) {
      std::vector<int> indices;
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (p.count_type.empty()) {
          v[i] = r.value(p.type);
          continue;
        }
        const double n = r.value(p.count_type);
        if (!(n >= 0 && n <= 255)) throw fail("PLY list of " + std::to_string(n) + " items");
        for (int j = 0; j < static_cast<int>(n); ++j) {
          const double x = r.value(p.type);
          if (face && p.name == "vertex_indices") indices.push_back(static_cast<int>(x));
        }
      }
      if (vertex) {
        const Vec3 pos(v[at["x"]], v[at["y"]], v[at["z"]]);
        if (!pos.allFinite()) throw fail("vertex " + std::to_string(k) + " is not finite");
        out.positions.push_back(pos);
        if (!array_property.empty()) out.vertex_values.push_back(v[at[array_property]]);
        if (at.count("nx") && at.count("ny") && at.count("nz"))
          out.normals.emplace_back(v[at["nx"]], v[at["ny"]], v[at["nz"]]);
        const auto id = static_cast<std::int64_t>(v[at["bubble_id"]]);
        out.vertex_bubble.push_back(id);
        flow::RecordedBubble& b = bubbles[id];
        if (b.id < 0) {
          b.id = id;
          b.volume = v[at["volume"]];
          const double rel = v[at["relative_volume"]];
          b.initial_volume = rel > 0 ? b.volume / rel : b.volume;
          b.speed = v[at["speed"]];
          for (Vec3& c : b.cell.corners) c = pos;
        }
        for (int c = 0; c < 8; ++c) {  // the cell stands in as the surface's bounding box
          const Vec3& q = b.cell.corners[static_cast<std::size_t>(c)];
          b.cell.corners[static_cast<std::size_t>(c)] =
              Vec3((c & 1) ? std::max(q.x(), pos.x()) : std::min(q.x(), pos.x()),
                   (c & 2) ? std::max(q.y(), pos.y()) : std::min(q.y(), pos.y()),
                   (c & 4) ? std::max(q.z(), pos.z()) : std::min(q.z(), pos.z()));
        }
      } else if (face) {
        if (indices.size() != 3) throw fail("face " + std::to_string(k) + " is not a triangle");
        for (const int i : indices)
          if (i < 0 || static_cast<std::size_t>(i) >= out.positions.size())
            throw fail("face " + std::to_string(k) + " names a vertex out of range");
        out.triangles.push_back({indices[0], indices[1], indices[2]});
      }
    }
  }
  if (!has_vertices) throw fail("PLY has no vertex element");
  if (out.normals.size() != out.positions.size()) out.normals.clear();
  for (auto& [id, b] : bubbles) {
    // The corners above are in bit order (x fastest); the viewer only needs their bounds.
    out.bubbles.push_back(b);
  }
  return out;
}

namespace {

// The vertex values that colour `in` under `options`, or null when its bubbles' scalar does.
const std::vector<double>* colouring_values(const OutputBubbles& in, const FrameOptions& options) {
  if (options.colour_array.empty()) return nullptr;
  if (in.vertex_array != options.colour_array) {
    throw InvalidInput("a run's step coloured by the point array '" + options.colour_array +
                       "' was read " +
                       (in.vertex_array.empty() ? std::string("without point arrays")
                                                : "with '" + in.vertex_array + "'"));
  }
  return &in.vertex_values;
}

}  // namespace

std::pair<double, double> output_values(const OutputBubbles& in, const FrameOptions& options) {
  double lo = INFINITY, hi = -INFINITY;
  const auto see = [&](double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  };
  if (const std::vector<double>* values = colouring_values(in, options)) {
    for (const double v : *values) see(v);
  } else {
    for (const flow::RecordedBubble& b : in.bubbles) see(bubble_scalar(b, options.scalar));
  }
  return {lo, hi};
}

flow::ColourRange output_colour_range(double lo, double hi, const FrameOptions& options) {
  if (!options.colour_array.empty())
    return flow::colour_range(options.scalar_min, options.scalar_max, lo, hi);
  return flow::colour_range(options.scalar_min, options.scalar_max, lo, hi, options.scalar);
}

std::pair<double, double> output_values_of(const std::vector<OutputBubbles>& steps,
                                           const FrameOptions& options) {
  double lo = INFINITY, hi = -INFINITY;
  for (const OutputBubbles& s : steps) {
    const auto [a, z] = output_values(s, options);
    lo = std::min(lo, a);
    hi = std::max(hi, z);
  }
  return {lo, hi};
}

flow::ColourRange output_range(const std::vector<OutputBubbles>& steps,
                               const FrameOptions& options) {
  const auto [lo, hi] = output_values_of(steps, options);
  return output_colour_range(lo, hi, options);
}

void output_frame(const OutputStep& step, const OutputBubbles& in, const FrameOptions& options,
                  const flow::ColourRange& range, const Box& domain,
                  const std::vector<std::shared_ptr<const geometry::Obstacle>>& obstacles,
                  Frame& out) {
  flow::colour_map(0.0, options.colour_map);  // an unknown map is refused first
  const std::vector<double>* values = colouring_values(in, options);
  out = Frame();
  out.step = step.step;
  out.time = step.time;
  out.scalar = options.scalar;
  out.colour_array = options.colour_array;
  out.colour_map = options.colour_map;
  out.scalar_min = range.min;
  out.scalar_max = range.max;
  out.drawn_bubbles = in.bubbles;
  // Triangles grouped by bubble (in drawn_bubbles order), for picking.
  std::map<std::int64_t, std::size_t> slot;
  for (std::size_t b = 0; b < in.bubbles.size(); ++b) slot[in.bubbles[b].id] = b;
  std::vector<std::vector<std::uint32_t>> per(in.bubbles.size());
  for (const geometry::Tri& t : in.triangles) {
    auto& dst = per[slot[in.vertex_bubble[static_cast<std::size_t>(t[0])]]];
    for (const int i : t) dst.push_back(static_cast<std::uint32_t>(i));
  }
  out.first_index.assign(1, 0);
  for (const auto& p : per) {
    out.bubbles.indices.insert(out.bubbles.indices.end(), p.begin(), p.end());
    out.first_index.push_back(static_cast<std::uint32_t>(out.bubbles.indices.size()));
  }
  std::vector<Vec3> normals = in.normals;
  if (normals.empty()) {
    normals.assign(in.positions.size(), Vec3::Zero());
    for (const geometry::Tri& t : in.triangles) {
      const Vec3 n =
          (in.positions[t[1]] - in.positions[t[0]]).cross(in.positions[t[2]] - in.positions[t[0]]);
      for (const int i : t) normals[static_cast<std::size_t>(i)] += n;
    }
  }
  std::vector<Vec3> colours(in.bubbles.size());
  for (std::size_t b = 0; b < in.bubbles.size(); ++b)
    colours[b] =
        flow::colour_of(bubble_scalar(in.bubbles[b], options.scalar), range, options.colour_map);
  out.bubbles.vertices.resize(in.positions.size());
  for (std::size_t v = 0; v < in.positions.size(); ++v) {
    MeshVertex& m = out.bubbles.vertices[v];
    const Vec3 n = normals[v].norm() > 0 ? Vec3(normals[v].normalized()) : Vec3(Vec3::UnitZ());
    const Vec3 c = values ? flow::colour_of((*values)[v], range, options.colour_map)
                          : colours[slot[in.vertex_bubble[v]]];
    for (int k = 0; k < 3; ++k) {
      m.position[k] = static_cast<float>(in.positions[v][k]);
      m.normal[k] = static_cast<float>(n[k]);
      m.colour[k] = static_cast<float>(c[k]);
    }
  }
  for (const Vec3& p : in.positions) out.bubble_bounds.add(p);
  out.bounds = out.bubble_bounds;
  if (!domain.empty()) {
    const std::array<Vec3, 2> c{domain.lo, domain.hi};
    for (const auto& e : geometry::kHexEdges) {
      Vec3 a, b;
      for (int k = 0; k < 3; ++k) {
        a[k] = c[(geometry::kUnitCubeCorners[e[0]][k])][k];
        b[k] = c[(geometry::kUnitCubeCorners[e[1]][k])][k];
      }
      LineVertex va{}, vb{};
      for (int k = 0; k < 3; ++k) {
        va.position[k] = static_cast<float>(a[k]);
        vb.position[k] = static_cast<float>(b[k]);
        va.colour[k] = vb.colour[k] = k == 2 ? 0.6f : 0.55f;
      }
      out.domain.vertices.push_back(va);
      out.domain.vertices.push_back(vb);
    }
    out.bounds.add(domain);
  }
  for (const auto& obstacle : obstacles) {
    const Mesh m = flat_mesh(obstacle->positions(), obstacle->triangles(), kObstacleColour);
    const auto base = static_cast<std::uint32_t>(out.obstacles.vertices.size());
    out.obstacles.vertices.insert(out.obstacles.vertices.end(), m.vertices.begin(),
                                  m.vertices.end());
    for (const std::uint32_t i : m.indices) out.obstacles.indices.push_back(base + i);
    out.bounds.add(obstacle->bounds().lo);
    out.bounds.add(obstacle->bounds().hi);
  }
}

}  // namespace bubbles::viewer
