// The PLY reader (ASCII and binary, either byte order) of read_mesh (io/mesh_io.h).
//
// The project's own rather than OpenMesh's: OpenMesh 9's PLY reader skips an unknown face list
// property as a single scalar, so it misreads every PLY that carries per-corner texture
// coordinates (`property list uchar float texcoord`, MeshLab's wedge coordinates, which the
// writers use to keep bubbles closed), and it trusts its input (a malformed header looped
// forever, an overflowing ASCII list count read forever: fuzz findings 11 and 13). This reader
// checks every count against the file's size before allocating, every number against its type,
// every face index against the vertices, and names the file and line (ASCII) or byte offset
// (binary) of what is wrong.
#include "io/ply_read.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "io/mesh_text.h"
#include "io/message_text.h"

namespace bubbles::io::detail {
namespace {

struct PlyProperty {
  bool list = false;
  std::string_view count_type, type;  // count_type only for lists
  std::string_view name;
};
struct PlyElement {
  std::string_view name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  bool ascii = false, big_endian = false;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0, body_line = 0;  // where the data starts
};

PlyHeader check_ply_header(const std::string& path, const std::string& text) {
  static const std::set<std::string_view> kTypes = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  LineChecker in(path, text);
  Tokens t;
  PlyHeader header;
  if (!in.next(t) || t.size() != 1 || t[0] != "ply") in.fail("not a PLY file (no 'ply' line)");
  while (in.next(t)) {
    if (t.empty()) continue;
    const std::string_view k = t[0];
    long long n = 0;
    if (k == "end_header") {
      header.body_offset = in.position();
      header.body_line = in.line();
      return header;
    }
    if (k == "comment" || k == "obj_info") continue;
    if (k == "format") {
      if (t.size() != 3 || t[2] != "1.0" ||
          (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian")) {
        in.fail("bad PLY format line");
      }
      header.ascii = t[1] == "ascii";
      header.big_endian = t[1] == "binary_big_endian";
    } else if (k == "element") {
      // Every element takes at least one byte of the file.
      if (t.size() != 3 || !to_int(t[2], n) || n < 0 || static_cast<std::uint64_t>(n) > in.size()) {
        in.fail("bad PLY element line (or a count that the file's size cannot hold)");
      }
      header.elements.push_back(PlyElement{t[1], n, {}});
    } else if (k == "property") {
      if (header.elements.empty()) in.fail("a PLY property line before any element line");
      const bool list = t.size() == 5 && t[1] == "list" && kTypes.count(t[2]) && kTypes.count(t[3]);
      if (!list && !(t.size() == 3 && kTypes.count(t[1]))) in.fail("bad PLY property line");
      header.elements.back().properties.push_back(list ? PlyProperty{true, t[2], t[3], t[4]}
                                                       : PlyProperty{false, {}, t[1], t[2]});
    } else {
      in.fail("unknown PLY header keyword (" + describe_token(k) +
              "; expected format, element, property, comment, obj_info or end_header)");
    }
  }
  in.fail("the PLY header has no 'end_header' line");
}

// The range of a PLY integer type; false for the floating-point types.
bool ply_integer_range(std::string_view type, long long& lo, long long& hi) {
  struct Range {
    std::string_view a, b;
    long long lo, hi;
  };
  static constexpr Range kRanges[] = {{"char", "int8", -128, 127},
                                      {"uchar", "uint8", 0, 255},
                                      {"short", "int16", -32768, 32767},
                                      {"ushort", "uint16", 0, 65535},
                                      {"int", "int32", -2147483648LL, 2147483647LL},
                                      {"uint", "uint32", 0, 4294967295LL}};
  for (const Range& r : kRanges) {
    if (type == r.a || type == r.b) {
      lo = r.lo;
      hi = r.hi;
      return true;
    }
  }
  return false;
}

std::size_t ply_type_size(std::string_view type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "double" || type == "float64") return 8;
  return 4;  // int, uint, float and their sized names
}

// One number of `type` at `p` in the file's byte order.
double binary_value(const char* p, std::string_view type, bool big_endian) {
  char b[8];
  const std::size_t n = ply_type_size(type);
  std::memcpy(b, p, n);
  if (big_endian) std::reverse(b, b + n);
  if (type == "char" || type == "int8") return static_cast<std::int8_t>(b[0]);
  if (type == "uchar" || type == "uint8") return static_cast<unsigned char>(b[0]);
  if (n == 2) {
    if (type == "short" || type == "int16") {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    std::uint16_t v;
    std::memcpy(&v, b, 2);
    return v;
  }
  if (n == 8) {
    double v;
    std::memcpy(&v, b, 8);
    return v;
  }
  if (type == "float" || type == "float32") {
    float v;
    std::memcpy(&v, b, 4);
    return v;
  }
  if (type == "int" || type == "int32") {
    std::int32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, b, 4);
  return v;
}

// Reads the body's numbers one at a time, ASCII or binary, and says where it is for messages.
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& text, const PlyHeader& h)
      : path_(path),
        text_(text),
        ascii_(h.ascii),
        big_(h.big_endian),
        pos_(h.body_offset),
        tokens_(path, text, h.body_offset, h.body_line + 1) {}

  // The next number of `type`; `what` names it for messages. Integers must lie in their range;
  // with `finite`, a float must be finite.
  double next(std::string_view type, const std::string& what, bool finite = false) {
    long long lo = 0, hi = 0;
    const bool integer = ply_integer_range(type, lo, hi);
    if (!ascii_) {
      const std::size_t n = ply_type_size(type);
      if (pos_ + n > text_.size()) fail("truncated: the file ends in " + what);
      const double v = binary_value(text_.data() + pos_, type, big_);
      pos_ += n;
      if (finite && !std::isfinite(v)) fail(what + " is not finite");
      return v;
    }
    std::string_view token;
    if (!tokens_.token(token)) fail("truncated: the file ends in " + what);
    if (integer) {
      long long v = 0;
      if (!to_int(token, v) || v < lo || v > hi) {
        fail(what + " is not a " + std::string(type) + " (an integer in [" + std::to_string(lo) +
             ", " + std::to_string(hi) + "])");
      }
      return static_cast<double>(v);
    }
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    double x = 0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), x);
    if (r.ec != std::errc() || r.ptr != token.data() + token.size() ||
        (finite && !std::isfinite(x))) {
      fail(what + " is not a " + (finite ? "finite " : "") + std::string(type));
    }
    // A float property holds a float: its decimal is read as the float it stands for.
    if (ply_type_size(type) == 4) x = static_cast<double>(static_cast<float>(x));
    return x;
  }
  [[noreturn]] void fail(const std::string& what) const {
    if (ascii_) tokens_.fail(what);
    throw IoError("cannot read " + quoted(path_) + ": byte " + std::to_string(pos_) + ": " + what);
  }
  std::size_t left() const { return text_.size() - std::min(pos_, text_.size()); }

 private:
  const std::string& path_;
  const std::string& text_;
  bool ascii_, big_;
  std::size_t pos_;
  TextTokens tokens_;
};

// Names as messages give them: the element and property names that PLY and the common writers
// (this project's included) define are quoted; any other is the file's own text, so an element is
// named by its place in the header and a property by its place in its element.
std::string element_label(const PlyHeader& h, const PlyElement& e) {
  if (is_known_word(e.name, {"vertex", "face", "edge", "material"})) return std::string(e.name);
  return "element #" + std::to_string(&e - h.elements.data());
}
std::string property_label(const PlyElement& e, const PlyProperty& p) {
  if (is_known_word(p.name, {"x",
                             "y",
                             "z",
                             "nx",
                             "ny",
                             "nz",
                             "red",
                             "green",
                             "blue",
                             "alpha",
                             "diffuse_red",
                             "diffuse_green",
                             "diffuse_blue",
                             "vertex_indices",
                             "vertex_index",
                             "texcoord",
                             "s",
                             "t",
                             "u",
                             "v",
                             "texture_u",
                             "texture_v",
                             "quality",
                             "intensity",
                             "confidence",
                             "vertex1",
                             "vertex2",
                             "flags",
                             "bubble_id"})) {
    return "property " + std::string(p.name);
  }
  return "property #" + std::to_string(&p - e.properties.data());
}

int index_of(const PlyElement& e, std::string_view name) {
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    if (!e.properties[i].list && e.properties[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

MeshData read_ply(const std::string& path, const std::string& text) {
  const PlyHeader header = check_ply_header(path, text);
  PlyBody body(path, text, header);
  MeshData data;
  long long n_vertices = -1;
  // Smallest bytes an entry takes: a binary number or an ASCII digit and blank.
  for (const PlyElement& e : header.elements) {
    std::size_t least = 0;
    for (const PlyProperty& p : e.properties)
      least += header.ascii ? 2 : ply_type_size(p.list ? p.count_type : p.type);
    if (least > 0 && static_cast<std::uint64_t>(e.count) > body.left() / least + 1) {
      body.fail("the header's " + std::to_string(e.count) + " " + element_label(header, e) +
                " entries cannot fit in the file");
    }
  }
  for (const PlyElement& e : header.elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, r = -1, g = -1, b = -1;
    if (vertex) {
      x = index_of(e, "x"), y = index_of(e, "y"), z = index_of(e, "z");
      if (x < 0 || y < 0 || z < 0) body.fail("the vertex element has no x, y and z");
      nx = index_of(e, "nx"), ny = index_of(e, "ny"), nz = index_of(e, "nz");
      r = index_of(e, "red"), g = index_of(e, "green"), b = index_of(e, "blue");
      n_vertices = e.count;
      data.positions.resize(static_cast<std::size_t>(e.count));
      if (nx >= 0 && ny >= 0 && nz >= 0) data.normals.resize(data.positions.size());
      if (r >= 0 && g >= 0 && b >= 0) data.colours.resize(data.positions.size());
    }
    if (face && n_vertices < 0) body.fail("the face element comes before the vertex element");
    if (face) data.triangles.reserve(static_cast<std::size_t>(e.count));
    std::vector<double> values(e.properties.size());
    for (long long i = 0; i < e.count; ++i) {
      const std::string label = element_label(header, e);
      const std::string entry = label + (label == e.name ? " " : " entry ") + std::to_string(i);
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        const std::string what = entry + " " + property_label(e, p);
        if (!p.list) {
          const int ik = static_cast<int>(k);
          values[k] = body.next(p.type, what, vertex && (ik == x || ik == y || ik == z));
          continue;
        }
        const double count = body.next(p.count_type, what + " count");
        if (count < 0) body.fail(what + ": a negative list length");
        const bool indices = face && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (indices && count != 3) {
          body.fail("face " + std::to_string(i) + " has " +
                    std::to_string(static_cast<long long>(count)) +
                    " vertices; only triangle meshes are supported");
        }
        Tri t{};
        for (long long c = 0; c < static_cast<long long>(count); ++c) {
          const double v = body.next(p.type, what);
          if (!indices) continue;
          if (!(v >= 0 && v < static_cast<double>(n_vertices)) || v != std::floor(v)) {
            const std::string index = v == std::floor(v) && std::abs(v) < 1e18
                                          ? std::to_string(static_cast<long long>(v))
                                          : "that is not an integer";
            body.fail("face " + std::to_string(i) + " has vertex index " + index +
                      ", not one of the " + std::to_string(n_vertices) + " vertices");
          }
          t[static_cast<std::size_t>(c)] = static_cast<int>(v);
        }
        if (indices) data.triangles.push_back(t);
      }
      if (vertex) {
        const std::size_t v = static_cast<std::size_t>(i);
        data.positions[v] = Vec3(values[x], values[y], values[z]);
        if (!data.normals.empty()) data.normals[v] = Vec3(values[nx], values[ny], values[nz]);
        if (!data.colours.empty()) {
          // Integer colours are 0-255, float ones 0-1; both are kept to the 8 bits files hold.
          long long lo = 0, hi = 0;
          const bool bytes = ply_integer_range(e.properties[r].type, lo, hi);
          Vec3 c(values[r], values[g], values[b]);
          if (!c.allFinite()) body.fail(entry + " has a non-finite colour");
          if (bytes) c /= 255.0;
          for (int k = 0; k < 3; ++k) c[k] = std::round(std::clamp(c[k], 0.0, 1.0) * 255.0) / 255.0;
          data.colours[v] = c;
        }
      }
    }
  }
  if (n_vertices < 0) body.fail("no vertex element");
  if (data.triangles.empty())
    throw IoError("cannot read " + quoted(path) + ": the mesh has no faces");
  return data;
}

}  // namespace bubbles::io::detail
