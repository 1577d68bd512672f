#include "io/vtk_xml.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "io/atomic_file.h"
#include "io/message_text.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

bool is_real(VtkType t) {
  return t == VtkType::float32 || t == VtkType::float64;
}

std::size_t type_size(VtkType t) {
  return (t == VtkType::float32 || t == VtkType::int32) ? 4 : 8;
}

// Locale-independent shortest round-trip formatting (snprintf would follow LC_NUMERIC).
std::string format_double(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string xml_unescape(const std::string& s) {
  static const std::pair<const char*, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    bool replaced = false;
    if (s[i] == '&') {
      for (const auto& [entity, c] : kEntities) {
        const std::size_t n = std::strlen(entity);
        if (s.compare(i, n, entity) == 0) {
          out += c;
          i += n;
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += s[i++];
  }
  return out;
}

template <typename T>
void append_raw(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T, typename Get>
void append_values(std::string& out, std::size_t count, Get get) {
  const std::size_t at = out.size();
  out.resize(at + count * sizeof(T));  // one resize, then plain stores: this is the bulk
  char* dst = out.data() + at;
  for (std::size_t i = 0; i < count; ++i, dst += sizeof(T)) {
    const T v = static_cast<T>(get(i));
    std::memcpy(dst, &v, sizeof(T));
  }
}

// One binary block: UInt64 byte count, then `count` values of `type` produced by get(i).
template <typename Get>
void append_block(std::string& out, VtkType type, std::size_t count, Get get) {
  append_raw<std::uint64_t>(out, static_cast<std::uint64_t>(count * type_size(type)));
  switch (type) {
    case VtkType::float32:
      append_values<float>(out, count, get);
      break;
    case VtkType::float64:
      append_values<double>(out, count, get);
      break;
    case VtkType::int32:
      append_values<std::int32_t>(out, count, get);
      break;
    case VtkType::int64:
      append_values<std::int64_t>(out, count, get);
      break;
  }
}

void check_array(const DataArray& a, const char* section, std::size_t expected_tuples,
                 const char* what) {
  const std::string where = std::string("to_vtp: ") + section + " array '" + a.name + "'";
  if (a.name.empty()) {
    throw InvalidInput(std::string("to_vtp: a ") + section + " array has an empty name");
  }
  if (a.components < 1 || a.components > 9) {
    throw InvalidInput(where + " has " + std::to_string(a.components) +
                       " components (expected 1..9)");
  }
  const bool real = is_real(a.type);
  if (real ? !a.integers.empty() : !a.reals.empty()) {
    throw InvalidInput(where + " of type " + vtk_type_name(a.type) + " has values in `" +
                       (real ? "integers" : "reals") + "`");
  }
  const std::size_t values = real ? a.reals.size() : a.integers.size();
  if (values != expected_tuples * static_cast<std::size_t>(a.components)) {
    throw InvalidInput(where + " has " + std::to_string(values) + " values; expected " +
                       std::to_string(expected_tuples) + " " + what + " x " +
                       std::to_string(a.components) + " components");
  }
  if (a.type == VtkType::int32) {
    for (std::size_t i = 0; i < a.integers.size(); ++i) {
      if (a.integers[i] < std::numeric_limits<std::int32_t>::min() ||
          a.integers[i] > std::numeric_limits<std::int32_t>::max()) {
        throw InvalidInput(where + " (Int32): value " + std::to_string(i) + " = " +
                           std::to_string(a.integers[i]) + " is out of range");
      }
    }
  }
}

void check_section(const std::vector<DataArray>& arrays, const char* section,
                   std::size_t expected_tuples, const char* what) {
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    check_array(arrays[i], section, expected_tuples, what);
    for (std::size_t j = 0; j < i; ++j) {
      if (arrays[j].name == arrays[i].name) {
        throw InvalidInput(std::string("to_vtp: two ") + section + " arrays are named '" +
                           arrays[i].name + "'");
      }
    }
  }
}

template <typename Cell>
void check_cells(const std::vector<Cell>& cells, const char* kind, std::size_t min_size,
                 std::size_t n_points) {
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].size() < min_size) {
      throw InvalidInput(std::string("to_vtp: ") + kind + " " + std::to_string(c) + " has " +
                         std::to_string(cells[c].size()) + " points (at least " +
                         std::to_string(min_size) + " needed)");
    }
    for (std::size_t k = 0; k < cells[c].size(); ++k) {
      const int p = cells[c][k];
      if (p < 0 || static_cast<std::size_t>(p) >= n_points) {
        throw InvalidInput(std::string("to_vtp: ") + kind + " " + std::to_string(c) +
                           " refers to point " + std::to_string(p) + " of " +
                           std::to_string(n_points));
      }
    }
  }
}

void check_poly_data(const PolyData& d, const VtpOptions& options) {
  if (!is_real(options.points)) {
    throw InvalidInput(std::string("to_vtp: points type ") + vtk_type_name(options.points) +
                       " is not Float32 or Float64");
  }
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    if (!d.points[p].allFinite()) {
      throw InvalidInput("to_vtp: point " + std::to_string(p) + " is not finite");
    }
  }
  check_cells(d.lines, "line", 2, d.points.size());
  check_cells(d.triangles, "triangle", 3, d.points.size());
  check_cells(d.strips, "strip", 3, d.points.size());
  check_section(d.point_data, "point-data", d.points.size(), "points");
  check_section(d.cell_data, "cell-data", d.n_cells(), "cells");
  const auto find = [&](const std::string& name) -> const DataArray* {
    for (const auto& a : d.point_data) {
      if (a.name == name) return &a;
    }
    return nullptr;
  };
  if (!d.active_scalars.empty() && find(d.active_scalars) == nullptr) {
    throw InvalidInput("to_vtp: active scalars '" + d.active_scalars + "' is no point array");
  }
  if (!d.active_normals.empty()) {
    const DataArray* n = find(d.active_normals);
    if (n == nullptr) {
      throw InvalidInput("to_vtp: active normals '" + d.active_normals + "' is no point array");
    }
    if (n->components != 3) {
      throw InvalidInput("to_vtp: active normals '" + d.active_normals + "' has " +
                         std::to_string(n->components) + " components (expected 3)");
    }
  }
}

// Base64 (RFC 4648, with padding) of `n` bytes appended to `out`.
void append_base64(std::string& out, const unsigned char* in, std::size_t n) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t at = out.size();
  out.resize(at + 4 * ((n + 2) / 3));
  char* dst = out.data() + at;
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3, dst += 4) {
    const std::uint32_t v =
        (std::uint32_t{in[i]} << 16) | (std::uint32_t{in[i + 1]} << 8) | in[i + 2];
    dst[0] = kAlphabet[(v >> 18) & 63];
    dst[1] = kAlphabet[(v >> 12) & 63];
    dst[2] = kAlphabet[(v >> 6) & 63];
    dst[3] = kAlphabet[v & 63];
  }
  if (i < n) {
    const bool two = i + 1 < n;
    const std::uint32_t v =
        (std::uint32_t{in[i]} << 16) | (two ? std::uint32_t{in[i + 1]} << 8 : 0);
    dst[0] = kAlphabet[(v >> 18) & 63];
    dst[1] = kAlphabet[(v >> 12) & 63];
    dst[2] = two ? kAlphabet[(v >> 6) & 63] : '=';
    dst[3] = '=';
  }
}

// Writes each DataArray inline as VTK's `format="binary"`: one base64 stream of the UInt64 byte
// count followed by the values (uncompressed). Inline rather than appended raw because current
// libexpat1 (Debian 12's 2.5.0-1+deb12u5) makes VTK's readers fail on the raw bytes of an
// appended section, and appended base64 fails the same way (docs/architecture.md, "VTK XML").
class VtpEncoder {
 public:
  VtpEncoder(std::string& xml, std::string& block) : xml_(xml), block_(block) {}

  template <typename Get>
  void array(const std::string& indent, const std::string& name, VtkType type, int components,
             std::size_t tuples, Get get) {
    xml_ += indent + "<DataArray type=\"" + vtk_type_name(type) + "\"";
    if (!name.empty()) xml_ += " Name=\"" + xml_escape(name) + "\"";
    xml_ += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"binary\">\n";
    xml_ += indent + "  ";
    block_.clear();
    append_block(block_, type, tuples * static_cast<std::size_t>(components), get);
    append_base64(xml_, reinterpret_cast<const unsigned char*>(block_.data()), block_.size());
    xml_ += "\n" + indent + "</DataArray>\n";
  }

  void data_array(const std::string& indent, const DataArray& a) {
    if (is_real(a.type)) {
      array(indent, a.name, a.type, a.components, a.tuples(),
            [&](std::size_t i) { return a.reals[i]; });
    } else {
      array(indent, a.name, a.type, a.components, a.tuples(),
            [&](std::size_t i) { return a.integers[i]; });
    }
  }

  // A cell section (Verts, Lines, Strips, Polys): connectivity and end offsets.
  template <typename Cell>
  void cells(const char* tag, const std::vector<Cell>& cells) {
    const std::string indent = "        ";
    xml_ += std::string("      <") + tag + ">\n";
    std::size_t total = 0;
    for (const auto& c : cells) total += c.size();
    // Connectivity in order: cell c's points, then c+1's.
    std::size_t cell = 0, k = 0;
    array(indent, "connectivity", VtkType::int64, 1, total, [&](std::size_t) {
      while (k == cells[cell].size()) {
        ++cell;
        k = 0;
      }
      return static_cast<std::int64_t>(cells[cell][k++]);
    });
    std::int64_t end = 0;
    array(indent, "offsets", VtkType::int64, 1, cells.size(), [&](std::size_t i) {
      end += static_cast<std::int64_t>(cells[i].size());
      return end;
    });
    xml_ += std::string("      </") + tag + ">\n";
  }

 private:
  std::string& xml_;
  std::string& block_;
};

void require_same_length(const char* fn, const std::string& what, std::size_t n, std::size_t time,
                         std::size_t speed, std::size_t rel) {
  if (time != n || speed != n || rel != n) {
    throw InvalidInput(std::string(fn) + ": " + what + " has " + std::to_string(n) +
                       " positions but " + std::to_string(time) + " times, " +
                       std::to_string(speed) + " speeds and " + std::to_string(rel) +
                       " relative volumes");
  }
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot read '" + path + "': no such file");
  if (fs::is_directory(path, ec)) throw IoError("cannot read '" + path + "': it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("cannot read '" + path + "': read error");
  return content;
}

// An attribute of a .pvd as messages name it: the attributes VTK's collection format defines are
// quoted; any other name is the file's own text and is not (io/message_text.h).
std::string attribute_text(const std::string& key) {
  if (detail::is_known_word(key, {"type", "version", "byte_order", "header_type", "compressor",
                                  "timestep", "group", "part", "file", "name"})) {
    return "attribute '" + key + "'";
  }
  return "an attribute";
}

// Attributes of an XML start tag body (between the element name and '>').
std::map<std::string, std::string> parse_attributes(const std::string& body,
                                                    const std::string& path, std::size_t at) {
  std::map<std::string, std::string> attrs;
  std::size_t i = 0;
  const auto space = [&](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (true) {
    while (i < body.size() && space(body[i])) ++i;
    if (i >= body.size() || body[i] == '/' || body[i] == '?') break;
    const std::size_t eq = body.find('=', i);
    if (eq == std::string::npos) {
      throw IoError("cannot read '" + path + "': malformed attribute at byte " +
                    std::to_string(at + i));
    }
    std::string key = body.substr(i, eq - i);
    while (!key.empty() && space(key.back())) key.pop_back();
    std::size_t q = eq + 1;
    while (q < body.size() && space(body[q])) ++q;
    if (q >= body.size() || (body[q] != '"' && body[q] != '\'')) {
      throw IoError("cannot read '" + path + "': unquoted value of " + attribute_text(key) +
                    " at byte " + std::to_string(at + q));
    }
    const std::size_t close = body.find(body[q], q + 1);
    if (close == std::string::npos) {
      throw IoError("cannot read '" + path + "': unterminated value of " + attribute_text(key) +
                    " at byte " + std::to_string(at + q));
    }
    attrs[key] = xml_unescape(body.substr(q + 1, close - q - 1));
    i = close + 1;
  }
  return attrs;
}

}  // namespace

const char* vtk_type_name(VtkType type) {
  switch (type) {
    case VtkType::float32:
      return "Float32";
    case VtkType::float64:
      return "Float64";
    case VtkType::int32:
      return "Int32";
    case VtkType::int64:
      return "Int64";
  }
  return "?";
}

std::size_t DataArray::tuples() const {
  const std::size_t n = is_real(type) ? reals.size() : integers.size();
  return components > 0 ? n / static_cast<std::size_t>(components) : 0;
}

DataArray real_array(std::string name, std::vector<double> values, int components, VtkType type) {
  if (!is_real(type)) {
    throw InvalidInput("real_array '" + name + "': type " + vtk_type_name(type) + " is not real");
  }
  DataArray a;
  a.name = std::move(name);
  a.type = type;
  a.components = components;
  a.reals = std::move(values);
  return a;
}

DataArray integer_array(std::string name, std::vector<std::int64_t> values, int components,
                        VtkType type) {
  if (is_real(type)) {
    throw InvalidInput("integer_array '" + name + "': type " + vtk_type_name(type) +
                       " is not an integer type");
  }
  DataArray a;
  a.name = std::move(name);
  a.type = type;
  a.components = components;
  a.integers = std::move(values);
  return a;
}

DataArray vector_array(std::string name, const std::vector<Vec3>& values, VtkType type) {
  std::vector<double> flat;
  flat.reserve(3 * values.size());
  for (const Vec3& v : values) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  return real_array(std::move(name), std::move(flat), 3, type);
}

void PolyData::clear() {
  points.clear();
  lines.clear();
  triangles.clear();
  strips.clear();
  point_data.clear();
  cell_data.clear();
  active_scalars.clear();
  active_normals.clear();
}

std::string to_vtp(const PolyData& d, const VtpOptions& options) {
  check_poly_data(d, options);
  std::string xml, block;
  // The size of the file: base64 of a UInt64 count plus the values per array, and the markup.
  std::size_t bytes = 9 * 8 + type_size(options.points) * 3 * d.points.size();
  for (const auto* section : {&d.point_data, &d.cell_data}) {
    for (const auto& a : *section) {
      bytes += 8 + type_size(a.type) * (is_real(a.type) ? a.reals.size() : a.integers.size());
    }
  }
  for (const auto* cells : {&d.lines, &d.strips}) {
    for (const auto& c : *cells) bytes += 8 * (c.size() + 1);
  }
  bytes += 8 * 4 * d.triangles.size();
  xml.reserve(bytes / 3 * 4 + 64 * (d.point_data.size() + d.cell_data.size() + 16));
  VtpEncoder enc(xml, block);

  xml += "<?xml version=\"1.0\"?>\n";
  xml += std::string("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"") +
         (host_is_little_endian() ? "LittleEndian" : "BigEndian") + "\" header_type=\"UInt64\">\n";
  xml += "  <PolyData>\n";
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(d.points.size()) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(d.lines.size()) +
         "\" NumberOfStrips=\"" + std::to_string(d.strips.size()) + "\" NumberOfPolys=\"" +
         std::to_string(d.triangles.size()) + "\">\n";
  xml += "      <PointData";
  if (!d.active_scalars.empty()) xml += " Scalars=\"" + xml_escape(d.active_scalars) + "\"";
  if (!d.active_normals.empty()) xml += " Normals=\"" + xml_escape(d.active_normals) + "\"";
  xml += ">\n";
  for (const auto& a : d.point_data) enc.data_array("        ", a);
  xml += "      </PointData>\n      <CellData>\n";
  for (const auto& a : d.cell_data) enc.data_array("        ", a);
  xml += "      </CellData>\n      <Points>\n";
  enc.array("        ", "Points", options.points, 3, d.points.size(),
            [&](std::size_t i) { return d.points[i / 3][static_cast<Eigen::Index>(i % 3)]; });
  xml += "      </Points>\n";
  enc.cells("Verts", std::vector<std::vector<int>>{});
  enc.cells("Lines", d.lines);
  enc.cells("Strips", d.strips);
  enc.cells("Polys", d.triangles);
  xml += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return xml;
}

void write_vtp(const std::string& path, const PolyData& data, const VtpOptions& options) {
  write_file_atomically(path, to_vtp(data, options));
}

// ---- bubbles ----

namespace {
enum BubbleArray : std::size_t {
  kId,
  kVolume,
  kRelativeVolume,
  kSpeed,
  kSurfaceVolume,
  kNormals,
  kArrays
};
}

BubblePolyDataBuilder::BubblePolyDataBuilder() {
  data_.point_data.resize(kArrays);
  data_.point_data[kId] = integer_array("bubble_id", {});
  data_.point_data[kVolume] = real_array("volume", {});
  data_.point_data[kRelativeVolume] = real_array("relative_volume", {});
  data_.point_data[kSpeed] = real_array("speed", {});
  data_.point_data[kSurfaceVolume] = real_array("surface_volume", {});
  data_.point_data[kNormals] = real_array("Normals", {}, 3, VtkType::float32);
  data_.active_normals = "Normals";
}

void BubblePolyDataBuilder::clear() {
  data_.points.clear();
  data_.triangles.clear();
  for (auto& a : data_.point_data) {
    a.reals.clear();
    a.integers.clear();
  }
  bubbles_ = 0;
}

void BubblePolyDataBuilder::reserve(std::size_t bubbles, std::size_t vertices,
                                    std::size_t triangles) {
  const std::size_t nv = bubbles * vertices;
  data_.points.reserve(nv);
  data_.triangles.reserve(bubbles * triangles);
  data_.point_data[kId].integers.reserve(nv);
  for (std::size_t k : {kVolume, kRelativeVolume, kSpeed, kSurfaceVolume})
    data_.point_data[k].reals.reserve(nv);
  data_.point_data[kNormals].reals.reserve(3 * nv);
}

void BubblePolyDataBuilder::add(const geometry::SurfaceTopology& topology,
                                const std::vector<Vec3>& positions, const BubbleValues& values) {
  const geometry::TopologyLevel* level = nullptr;
  for (const auto& l : topology.levels) {
    if (static_cast<std::size_t>(l.n_vertices) == positions.size()) level = &l;
  }
  if (level == nullptr) {
    throw InvalidInput("BubblePolyDataBuilder::add: bubble " + std::to_string(values.id) + ": " +
                       std::to_string(positions.size()) +
                       " positions match no level of the depth-" + std::to_string(topology.depth) +
                       " topology");
  }
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (!positions[v].allFinite()) {
      throw InvalidInput("BubblePolyDataBuilder::add: bubble " + std::to_string(values.id) +
                         ": position " + std::to_string(v) + " is not finite");
    }
  }
  const std::size_t first = data_.points.size();
  const int offset = static_cast<int>(first);
  data_.points.insert(data_.points.end(), positions.begin(), positions.end());
  for (const Tri& t : level->triangles) {
    data_.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  const std::size_t n = positions.size();
  data_.point_data[kId].integers.insert(data_.point_data[kId].integers.end(), n, values.id);
  auto& vol = data_.point_data[kVolume].reals;
  vol.insert(vol.end(), n, values.volume);
  auto& rel = data_.point_data[kRelativeVolume].reals;
  rel.insert(rel.end(), n, values.relative_volume);
  auto& speed = data_.point_data[kSpeed].reals;
  speed.insert(speed.end(), n, values.speed);
  auto& surface_volume = data_.point_data[kSurfaceVolume].reals;
  surface_volume.insert(surface_volume.end(), n, values.surface_volume);
  // Area-weighted normals: the sum of the (unnormalised) triangle normals at each vertex.
  auto& normals = data_.point_data[kNormals].reals;
  normals.resize(normals.size() + 3 * n, 0.0);
  double* nrm = normals.data() + 3 * first;
  for (const Tri& t : level->triangles) {
    const Vec3 c = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) nrm[3 * t[k] + j] += c[j];
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    double* p = nrm + 3 * v;
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double s = len > 0 ? 1.0 / len : 0.0;
    for (int j = 0; j < 3; ++j) p[j] *= s;
  }
  ++bubbles_;
}

// ---- traces ----

PolyData traces_poly_data(const std::vector<flow::TracePolyline>& lines) {
  PolyData d;
  std::vector<double> time, speed, rel;
  std::vector<std::int64_t> corner, cell_corner;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const auto& line = lines[l];
    require_same_length("traces_poly_data", "polyline " + std::to_string(l), line.positions.size(),
                        line.time.size(), line.speed.size(), line.relative_volume.size());
    std::vector<int> cell(line.positions.size());
    for (std::size_t k = 0; k < cell.size(); ++k) cell[k] = static_cast<int>(d.points.size() + k);
    d.points.insert(d.points.end(), line.positions.begin(), line.positions.end());
    time.insert(time.end(), line.time.begin(), line.time.end());
    speed.insert(speed.end(), line.speed.begin(), line.speed.end());
    rel.insert(rel.end(), line.relative_volume.begin(), line.relative_volume.end());
    corner.insert(corner.end(), line.positions.size(), line.corner);
    cell_corner.push_back(line.corner);
    d.lines.push_back(std::move(cell));
  }
  d.point_data.push_back(real_array("time", std::move(time)));
  d.point_data.push_back(real_array("speed", std::move(speed)));
  d.point_data.push_back(real_array("relative_volume", std::move(rel)));
  d.point_data.push_back(integer_array("corner", std::move(corner), 1, VtkType::int32));
  d.cell_data.push_back(integer_array("corner", std::move(cell_corner), 1, VtkType::int32));
  return d;
}

PolyData traces_poly_data(const flow::TraceMesh& mesh) {
  require_same_length("traces_poly_data", "the trace mesh", mesh.positions.size(), mesh.time.size(),
                      mesh.speed.size(), mesh.relative_volume.size());
  PolyData d;
  d.points = mesh.positions;
  d.triangles = mesh.triangles;
  d.point_data.push_back(real_array("time", mesh.time));
  d.point_data.push_back(real_array("speed", mesh.speed));
  d.point_data.push_back(real_array("relative_volume", mesh.relative_volume));
  return d;
}

// ---- .pvd ----

namespace {
constexpr std::string_view kPvdClosing = "  </Collection>\n</VTKFile>\n";

std::string pvd_opening() {
  std::string xml = "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"";
  xml += host_is_little_endian() ? "LittleEndian" : "BigEndian";
  xml += "\">\n  <Collection>\n";
  return xml;
}

std::string pvd_entry(const PvdEntry& e) {
  return "    <DataSet timestep=\"" + format_double(e.time) + "\" group=\"\" part=\"" +
         std::to_string(e.part) + "\" file=\"" + xml_escape(e.file) + "\"/>\n";
}
}  // namespace

std::string to_pvd(const std::vector<PvdEntry>& entries) {
  std::string xml = pvd_opening();
  for (const auto& e : entries) xml += pvd_entry(e);
  xml += kPvdClosing;
  return xml;
}

std::vector<PvdEntry> read_pvd(const std::string& path) {
  const std::string text = read_whole_file(path);
  const std::size_t root = text.find("<VTKFile");
  if (root == std::string::npos) {
    throw IoError("cannot read '" + path + "': not a VTK XML file (no <VTKFile> element)");
  }
  const std::size_t root_end = text.find('>', root);
  if (root_end == std::string::npos) {
    throw IoError("cannot read '" + path + "': unterminated <VTKFile> at byte " +
                  std::to_string(root));
  }
  const auto root_attrs =
      parse_attributes(text.substr(root + 8, root_end - root - 8), path, root + 8);
  const auto type = root_attrs.find("type");
  if (type == root_attrs.end() || type->second != "Collection") {
    // A type VTK defines is named; anything else is described.
    const std::string found =
        type == root_attrs.end() ? "has no type"
        : detail::is_known_word(
              type->second,
              {"ImageData", "RectilinearGrid", "StructuredGrid", "PolyData", "UnstructuredGrid",
               "PImageData", "PRectilinearGrid", "PStructuredGrid", "PPolyData",
               "PUnstructuredGrid", "vtkMultiBlockDataSet", "vtkPartitionedDataSet",
               "vtkPartitionedDataSetCollection", "vtkOverlappingAMR", "vtkNonOverlappingAMR",
               "HyperTreeGrid"})
            ? "is of type '" + type->second + "'"
            : "is of another type (" + detail::describe_token(type->second) + ")";
    throw IoError("cannot read '" + path + "': the VTKFile at byte " + std::to_string(root) + " " +
                  found + ", not 'Collection'");
  }
  std::vector<PvdEntry> entries;
  for (std::size_t at = text.find("<DataSet", root_end); at != std::string::npos;
       at = text.find("<DataSet", at + 1)) {
    const std::size_t end = text.find('>', at);
    if (end == std::string::npos) {
      throw IoError("cannot read '" + path + "': unterminated <DataSet> at byte " +
                    std::to_string(at));
    }
    const auto attrs = parse_attributes(text.substr(at + 8, end - at - 8), path, at + 8);
    PvdEntry e;
    const auto file = attrs.find("file");
    if (file == attrs.end() || file->second.empty()) {
      throw IoError("cannot read '" + path + "': the DataSet at byte " + std::to_string(at) +
                    " has no file");
    }
    e.file = file->second;
    if (const auto t = attrs.find("timestep"); t != attrs.end()) {
      const std::string& s = t->second;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), e.time);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(e.time)) {
        throw IoError("cannot read '" + path + "': the DataSet at byte " + std::to_string(at) +
                      " has a bad timestep (expected a finite number, found " +
                      detail::describe_token(s) + ")");
      }
    }
    if (const auto p = attrs.find("part"); p != attrs.end() && !p->second.empty()) {
      const std::string& s = p->second;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), e.part);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
        throw IoError("cannot read '" + path + "': the DataSet at byte " + std::to_string(at) +
                      " has a bad part (expected an integer, found " + detail::describe_token(s) +
                      ")");
      }
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

PvdSeries::PvdSeries(std::string path)
    : path_(std::move(path)), file_(path_, to_pvd({})), entries_end_(pvd_opening().size()) {}

void PvdSeries::add(double time, const std::string& file, int part) {
  if (!std::isfinite(time)) {
    throw InvalidInput("PvdSeries::add '" + path_ + "': time " + format_double(time) + " of '" +
                       file + "' is not finite");
  }
  if (file.empty()) throw InvalidInput("PvdSeries::add '" + path_ + "': empty file name");
  const fs::path target =
      fs::path(file).is_absolute() ? fs::path(file) : fs::path(path_).parent_path() / file;
  std::error_code ec;
  if (!fs::is_regular_file(target, ec)) {
    throw IoError("PvdSeries::add '" + path_ + "': '" + target.string() +
                  "' is not a written file (add an entry only after its file is complete)");
  }
  const PvdEntry entry{time, file, part};
  const std::string line = pvd_entry(entry);
  try {
    file_.rewrite_from(entries_end_, line + std::string(kPvdClosing));
  } catch (...) {
    // Put the closing tags back where they were, best effort (the entry is not listed).
    try {
      file_.rewrite_from(entries_end_, kPvdClosing);
    } catch (...) {
    }
    throw;
  }
  entries_.push_back(entry);
  entries_end_ += line.size();
}

}  // namespace bubbles::io
