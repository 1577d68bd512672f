// VTK XML PolyData: the data arrays, their checks and encoding, and the .vtp writer (io/vtk_xml.h).
// The bubble and trace PolyData builders are in io/vtk_xml_bubbles.cpp, the .pvd collection in
// io/pvd.cpp.
#include "io/vtk_xml.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

#include "geometry/exceptions.h"
#include "io/atomic_file.h"
#include "io/vtk_xml_text.h"

namespace bubbles::io {

namespace detail {

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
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

}  // namespace detail

namespace {

using detail::host_is_little_endian;
using detail::xml_escape;

bool is_real(VtkType t) {
  return t == VtkType::float32 || t == VtkType::float64;
}

std::size_t type_size(VtkType t) {
  return (t == VtkType::float32 || t == VtkType::int32) ? 4 : 8;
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

}  // namespace bubbles::io
