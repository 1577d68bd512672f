#include "io/vtk_xml_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "geometry/exceptions.h"
#include "io/file_bytes.h"
#include "io/message_text.h"
#include "io/vtk_xml_data_arrays.h"
#include "io/vtk_xml_document.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;
using namespace vtk_xml_detail;
using Kind = StructuredBlock::Kind;
using Extent = std::array<std::int64_t, 6>;

constexpr std::uint64_t kMaxPoints = std::numeric_limits<int>::max();
constexpr std::int64_t kMaxComponents = 1 << 16;

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

// An element as messages name it: <Name> for the elements VTK's XML formats define; any other
// name is the file's own text, not quoted (io/message_text.h), and the place names the element.
std::string tag(const std::string& name) {
  if (detail::is_known_word(name, {"VTKFile",
                                   "ImageData",
                                   "RectilinearGrid",
                                   "StructuredGrid",
                                   "PolyData",
                                   "UnstructuredGrid",
                                   "PImageData",
                                   "PRectilinearGrid",
                                   "PStructuredGrid",
                                   "PPolyData",
                                   "PUnstructuredGrid",
                                   "vtkMultiBlockDataSet",
                                   "Collection",
                                   "Block",
                                   "DataSet",
                                   "Piece",
                                   "PointData",
                                   "CellData",
                                   "FieldData",
                                   "Points",
                                   "Coordinates",
                                   "Cells",
                                   "Verts",
                                   "Lines",
                                   "Strips",
                                   "Polys",
                                   "DataArray",
                                   "AppendedData",
                                   "PPointData",
                                   "PCellData",
                                   "PPoints",
                                   "PCoordinates",
                                   "PDataArray",
                                   "Information",
                                   "InformationKey"})) {
    return "<" + name + ">";
  }
  return "the element";
}
// The dataset types of VTK's XML formats (the VTKFile type attribute).
bool is_vtk_type(const std::string& type) {
  return detail::is_known_word(
      type,
      {"ImageData", "RectilinearGrid", "StructuredGrid", "PolyData", "UnstructuredGrid",
       "PImageData", "PRectilinearGrid", "PStructuredGrid", "PPolyData", "PUnstructuredGrid",
       "vtkMultiBlockDataSet", "vtkOverlappingAMR", "vtkNonOverlappingAMR", "vtkPartitionedDataSet",
       "vtkPartitionedDataSetCollection", "HyperTreeGrid", "Collection"});
}

// FIFOs and devices would block or never end; a missing file is reported by the reader.
void require_regular_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  if (ec || s.type() == fs::file_type::not_found || s.type() == fs::file_type::regular ||
      s.type() == fs::file_type::directory) {
    return;
  }
  throw IoError("cannot read " + what + " '" + path +
                "': not a regular file (a FIFO, device or socket)");
}

// One VTK XML dataset file (.vti/.vtr/.vts, or a .vtm listing them) being read.
class FileReader {
 public:
  FileReader(std::string path, const VtkReadOptions& options)
      : path_(std::move(path)),
        options_(options),
        context_("cannot read VTK XML file '" + path_ + "'") {
    require_regular_file(path_, "VTK XML file");
    bytes_ = read_file_bytes(path_, options_.max_bytes);
    doc_ = parse_xml_document(bytes_, context_);
  }

  // The dataset; `block_only`: a .vtm (or anything but the three structured types) is refused.
  StructuredDataset read(bool block_only);

 private:
  [[noreturn]] void fail(const XmlElement& e, const std::string& what) const {
    throw IoError(context_ + ": " + e.place() + ": " + what);
  }
  const XmlElement& element(int i) const { return doc_.elements[static_cast<std::size_t>(i)]; }
  const std::string& required(const XmlElement& e, const char* key) const {
    const std::string* v = e.attribute(key);
    if (v == nullptr) fail(e, tag(e.name) + " has no " + key + " attribute");
    return *v;
  }
  int only_child(int parent, const char* name) const {
    const auto c = doc_.children(parent, name);
    if (c.size() != 1) {
      fail(element(parent), tag(element(parent).name) + " must have exactly one <" + name +
                                "> (it has " + std::to_string(c.size()) + ")");
    }
    return c[0];
  }
  std::vector<double> attribute_numbers(const XmlElement& e, const char* key, std::size_t n,
                                        const std::string& fallback) const;
  Extent extent(const XmlElement& e, const char* key) const;
  void layout_from_root();

  std::uint64_t tuples_attribute(const XmlElement& a, const std::string& label) const;
  // The `count` values of DataArray `a`; `finite`: each must be finite (unless allowed).
  std::vector<double> values(const XmlElement& a, std::uint64_t count, const std::string& label,
                             bool finite) const;
  StructuredBlock read_piece(int piece, const Extent& ext, Kind kind) const;
  void read_point_data(int piece, StructuredBlock& block) const;
  StructuredBlock assemble(const XmlElement& dataset, const Extent& whole, Kind kind,
                           std::vector<std::pair<Extent, StructuredBlock>> pieces) const;
  StructuredDataset read_multiblock(const XmlElement& root) const;

  std::string path_;
  const VtkReadOptions& options_;
  std::string context_;
  std::string bytes_;
  XmlDocument doc_;
  BinaryLayout layout_;
  // ImageData geometry (of the whole extent's index origin).
  Vec3 origin_ = Vec3::Zero(), spacing_ = Vec3::Ones();
};

std::vector<double> FileReader::attribute_numbers(const XmlElement& e, const char* key,
                                                  std::size_t n,
                                                  const std::string& fallback) const {
  const std::string* v = e.attribute(key);
  const std::string text = v != nullptr ? *v : fallback;
  if (v == nullptr && fallback.empty()) fail(e, tag(e.name) + " has no " + key + " attribute");
  std::vector<double> out;
  const char* p = text.data();
  const char* end = p + text.size();
  for (;;) {
    while (p < end && is_blank(*p)) ++p;
    if (p == end) break;
    double d = 0;
    const auto r = std::from_chars(p, end, d);
    if (r.ec != std::errc() || !std::isfinite(d) || (r.ptr != end && !is_blank(*r.ptr))) {
      fail(e, "attribute " + std::string(key) + " of " + tag(e.name) + " must be " +
                  std::to_string(n) + " finite numbers (value " + std::to_string(out.size()) +
                  " is not)");
    }
    out.push_back(d);
    p = r.ptr;
    if (out.size() > n) break;
  }
  if (out.size() != n) {
    fail(e, "attribute " + std::string(key) + " of " + tag(e.name) + " must be " +
                std::to_string(n) + " numbers");
  }
  return out;
}

Extent FileReader::extent(const XmlElement& e, const char* key) const {
  const auto v = attribute_numbers(e, key, 6, "");
  Extent out{};
  std::uint64_t points = 1;
  for (int k = 0; k < 6; ++k) {
    if (v[k] != std::floor(v[k]) || std::fabs(v[k]) > 1e15) {
      fail(e, "attribute " + std::string(key) + " of " + tag(e.name) + " must be 6 integers");
    }
    out[k] = static_cast<std::int64_t>(v[k]);
  }
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = out[2 * a + 1] - out[2 * a] + 1;
    if (n < 1) {
      fail(e, std::string(key) + " of " + tag(e.name) + " has an empty range on axis " +
                  std::string(1, static_cast<char>('x' + a)) + " (" + std::to_string(out[2 * a]) +
                  " to " + std::to_string(out[2 * a + 1]) + ")");
    }
    points *= static_cast<std::uint64_t>(std::min<std::int64_t>(n, kMaxPoints + 1));
    if (points > kMaxPoints) {
      fail(e, std::string(key) + " of " + tag(e.name) + " exceeds " + std::to_string(kMaxPoints) +
                  " points");
    }
  }
  return out;
}

void FileReader::layout_from_root() {
  const XmlElement& root = element(0);
  const std::string* order = root.attribute("byte_order");
  if (order == nullptr || *order == "LittleEndian") {
    layout_.big_endian = false;
  } else if (*order == "BigEndian") {
    layout_.big_endian = true;
  } else {
    fail(root, "unknown byte_order (supported: LittleEndian, BigEndian)");
  }
  const std::string* header = root.attribute("header_type");
  if (header == nullptr || *header == "UInt32") {
    layout_.header_bytes = 4;
  } else if (*header == "UInt64") {
    layout_.header_bytes = 8;
  } else {
    fail(root, "unknown header_type (supported: UInt32, UInt64)");
  }
  const std::string* compressor = root.attribute("compressor");
  if (compressor == nullptr || compressor->empty()) {
    layout_.compressor = Compressor::none;
  } else if (*compressor == "vtkZLibDataCompressor") {
    layout_.compressor = Compressor::zlib;
  } else if (*compressor == "vtkLZ4DataCompressor") {
    layout_.compressor = Compressor::lz4;
  } else {
    fail(root, std::string(*compressor == "vtkLZMADataCompressor"
                               ? "unsupported compressor vtkLZMADataCompressor"
                               : "unknown compressor") +
                   " (supported: vtkZLibDataCompressor, vtkLZ4DataCompressor; write "
                   "the file with one of them or uncompressed)");
  }
  layout_.max_bytes = options_.max_bytes;
}

std::uint64_t FileReader::tuples_attribute(const XmlElement& a, const std::string& label) const {
  const std::string* t = a.attribute("NumberOfTuples");
  if (t == nullptr) return std::numeric_limits<std::uint64_t>::max();
  std::uint64_t n = 0;
  const auto r = std::from_chars(t->data(), t->data() + t->size(), n);
  if (r.ec != std::errc() || r.ptr != t->data() + t->size()) {
    fail(a, label + ": bad NumberOfTuples");
  }
  return n;
}

std::vector<double> FileReader::values(const XmlElement& a, std::uint64_t count,
                                       const std::string& label, bool finite) const {
  const std::string context = context_ + ": " + a.place() + ": " + label;
  const std::string& type_name = required(a, "type");
  const auto type = scalar_type(type_name);
  if (!type) {
    // VTK's own type names are quoted; anything else is described.
    const std::string found = detail::is_known_word(type_name, {"String", "Bit"})
                                  ? " " + type_name + " ("
                                  : " (" + detail::describe_token(type_name) + "; ";
    fail(a, label + " has an unsupported type" + found +
                "supported: Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, "
                "Float64)");
  }
  const std::string* format = a.attribute("format");
  std::vector<double> out;
  if (format == nullptr || *format == "ascii") {
    out = decode_ascii(a.text, *type, count, context);
  } else if (*format == "binary") {
    out = decode_binary(EncodedData{a.text, true, std::nullopt}, layout_, *type, count, context);
  } else if (*format == "appended") {
    if (!doc_.has_appended) fail(a, label + " is appended but the file has no <AppendedData>");
    const bool base64 = doc_.appended_encoding == "base64";
    if (!base64 && doc_.appended_encoding != "raw") {
      throw IoError(context_ + ": line " + std::to_string(doc_.appended_line) +
                    ": <AppendedData> has an unknown encoding (supported: raw, base64)");
    }
    const std::string& offset_text = required(a, "offset");
    std::uint64_t offset = 0;
    const auto r =
        std::from_chars(offset_text.data(), offset_text.data() + offset_text.size(), offset);
    const std::uint64_t size = bytes_.size() - doc_.appended_offset;
    if (r.ec != std::errc() || r.ptr != offset_text.data() + offset_text.size()) {
      fail(a, label + ": bad offset");
    }
    if (offset > size) {
      fail(a, label + ": offset " + std::to_string(offset) + " is beyond the " +
                  std::to_string(size) + " bytes of appended data");
    }
    const std::uint64_t at = doc_.appended_offset + offset;
    out = decode_binary(EncodedData{std::string_view(bytes_).substr(at), base64, at}, layout_,
                        *type, count, context);
  } else {
    fail(a, label + " has an unknown format (supported: ascii, binary, appended)");
  }
  if (finite && !options_.allow_non_finite) {
    for (std::size_t n = 0; n < out.size(); ++n) {
      if (!std::isfinite(out[n])) {
        fail(a, "non-finite value in " + label + " (value " + std::to_string(n) + ")");
      }
    }
  }
  return out;
}

// Number of components of DataArray `a` (1 when the attribute is absent).
std::int64_t components(const XmlElement& a, const std::string& context, const std::string& label) {
  const std::string* c = a.attribute("NumberOfComponents");
  if (c == nullptr) return 1;
  std::int64_t n = 0;
  const auto r = std::from_chars(c->data(), c->data() + c->size(), n);
  if (r.ec != std::errc() || r.ptr != c->data() + c->size() || n < 1 || n > kMaxComponents) {
    throw IoError(context + ": " + a.place() + ": " + label + ": NumberOfComponents must be an " +
                  "integer in [1, " + std::to_string(kMaxComponents) + "]");
  }
  return n;
}

void FileReader::read_point_data(int piece_index, StructuredBlock& block) const {
  const XmlElement& piece = element(piece_index);
  const auto sections = doc_.children(piece_index, "PointData");
  if (sections.size() > 1) fail(piece, "<Piece> has more than one <PointData>");
  if (sections.empty()) {
    if (!options_.vectors.empty())
      fail(piece, "no point-data array named '" + options_.vectors + "'");
    return;
  }
  const XmlElement& pd = element(sections[0]);
  const std::uint64_t n = block.point_count();
  struct Candidate {
    const XmlElement* array;
    std::string name, label;
  };
  std::vector<Candidate> three;
  const XmlElement* named = nullptr;
  int array_index = 0;
  for (const int i : doc_.children(sections[0], "DataArray")) {
    const XmlElement& a = element(i);
    const std::string* name_attr = a.attribute("Name");
    const std::string name = name_attr != nullptr ? *name_attr : std::string();
    // Named by its place among the point-data arrays (a name is the file's own text), and by
    // its name only when that is the one the scene asked for.
    const std::string label =
        "point-data DataArray " + std::to_string(array_index++) +
        (!options_.vectors.empty() && name == options_.vectors ? " '" + name + "'" : "");
    const std::string* type = a.attribute("type");
    if (type != nullptr && *type == "String") continue;  // names, not numbers
    const std::int64_t comps = components(a, context_, label);
    const std::uint64_t tuples = tuples_attribute(a, label);
    if (tuples != std::numeric_limits<std::uint64_t>::max() && tuples != n) {
      fail(a, label + " has " + std::to_string(tuples) + " tuples but the piece has " +
                  std::to_string(n) + " points");
    }
    if (!options_.vectors.empty() && name == options_.vectors) {
      if (comps != 3) {
        fail(a, label + " has " + std::to_string(comps) + " components; vectors need 3");
      }
      named = &a;
    }
    if (comps == 1) block.scalars[name] = values(a, n, label, true);
    if (comps == 3) three.push_back({&a, name, label});
  }
  const Candidate* chosen = nullptr;
  if (!options_.vectors.empty()) {
    if (named == nullptr) fail(pd, "no point-data array named '" + options_.vectors + "'");
    for (const auto& c : three) {
      if (c.array == named) chosen = &c;
    }
  } else if (!three.empty()) {
    chosen = &three[0];
    if (const std::string* active = pd.attribute("Vectors")) {
      for (const auto& c : three) {
        if (c.name == *active) {
          chosen = &c;
          break;
        }
      }
    }
  }
  if (chosen == nullptr) return;
  const auto xyz = values(*chosen->array, 3 * n, chosen->label, true);
  block.vectors.resize(n);
  for (std::size_t p = 0; p < n; ++p)
    block.vectors[p] = Vec3(xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]);
  block.vectors_name = chosen->name;
}

StructuredBlock FileReader::read_piece(int index, const Extent& ext, Kind kind) const {
  const XmlElement& piece = element(index);
  StructuredBlock block;
  block.kind = kind;
  for (int a = 0; a < 3; ++a) block.dims[a] = static_cast<int>(ext[2 * a + 1] - ext[2 * a] + 1);
  if (kind == Kind::uniform) {
    block.spacing = spacing_;
    block.origin = origin_ + Vec3(static_cast<double>(ext[0]) * spacing_.x(),
                                  static_cast<double>(ext[2]) * spacing_.y(),
                                  static_cast<double>(ext[4]) * spacing_.z());
  } else if (kind == Kind::rectilinear) {
    const auto arrays = doc_.children(only_child(index, "Coordinates"), "DataArray");
    if (arrays.size() != 3) {
      fail(piece, "<Coordinates> must hold 3 DataArrays (x, y, z), it has " +
                      std::to_string(arrays.size()));
    }
    for (int a = 0; a < 3; ++a) {
      const XmlElement& e = element(arrays[static_cast<std::size_t>(a)]);
      const std::string label = std::string(1, static_cast<char>('x' + a)) + " coordinates";
      if (components(e, context_, label) != 1) fail(e, label + " must have 1 component");
      auto v = values(e, static_cast<std::uint64_t>(block.dims[a]), label, true);
      (a == 0 ? block.x_coords : a == 1 ? block.y_coords : block.z_coords) = std::move(v);
    }
  } else {
    const auto arrays = doc_.children(only_child(index, "Points"), "DataArray");
    if (arrays.size() != 1) {
      fail(piece, "<Points> must hold one DataArray, it has " + std::to_string(arrays.size()));
    }
    const XmlElement& e = element(arrays[0]);
    if (components(e, context_, "Points") != 3) fail(e, "Points must have 3 components");
    const auto xyz = values(e, 3 * block.point_count(), "Points", true);
    block.points.resize(block.point_count());
    for (std::size_t p = 0; p < block.points.size(); ++p) {
      block.points[p] = Vec3(xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]);
    }
  }
  read_point_data(index, block);
  return block;
}

void check_increasing(const std::vector<double>& c, int axis, const std::string& where) {
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (!(c[i] > c[i - 1])) {
      throw IoError(where + ": " + std::string(1, static_cast<char>('x' + axis)) +
                    " coordinates must be strictly increasing, but value " + std::to_string(i) +
                    " (" + std::to_string(c[i]) + ") does not exceed value " +
                    std::to_string(i - 1) + " (" + std::to_string(c[i - 1]) + ")");
    }
  }
}

StructuredBlock FileReader::assemble(const XmlElement& dataset, const Extent& whole, Kind kind,
                                     std::vector<std::pair<Extent, StructuredBlock>> pieces) const {
  if (pieces.size() == 1 && pieces[0].first == whole) return std::move(pieces[0].second);
  // Several pieces (or one smaller than the whole): copied into the whole extent point by point;
  // pieces of a serial writer share their boundary points, the last one read is kept.
  StructuredBlock out;
  out.kind = kind;
  for (int a = 0; a < 3; ++a) out.dims[a] = static_cast<int>(whole[2 * a + 1] - whole[2 * a] + 1);
  const std::size_t n = out.point_count();
  const StructuredBlock& first = pieces[0].second;
  out.spacing = spacing_;
  out.origin = origin_ + Vec3(static_cast<double>(whole[0]) * spacing_.x(),
                              static_cast<double>(whole[2]) * spacing_.y(),
                              static_cast<double>(whole[4]) * spacing_.z());
  out.vectors_name = first.vectors_name;
  if (!first.vectors.empty()) out.vectors.assign(n, Vec3::Zero());
  for (const auto& [name, v] : first.scalars) out.scalars[name].assign(n, 0.0);
  if (kind == Kind::curvilinear) out.points.assign(n, Vec3::Zero());
  // Pieces that carry per-point data must cover every point; their data is in memory already, so
  // checking the sum first bounds what is allocated here by what the file held.
  const bool per_point =
      !first.vectors.empty() || !first.scalars.empty() || kind == Kind::curvilinear;
  std::uint64_t piece_points = 0;
  for (const auto& piece : pieces) piece_points += piece.second.point_count();
  if (per_point && piece_points < n) {
    fail(dataset, "the " + std::to_string(pieces.size()) + " pieces hold " +
                      std::to_string(piece_points) + " points, fewer than the " +
                      std::to_string(n) + " of the WholeExtent");
  }
  std::vector<char> covered(per_point ? n : 0, 0);
  std::array<std::vector<char>, 3> axis_covered;
  std::array<std::vector<double>*, 3> coords = {&out.x_coords, &out.y_coords, &out.z_coords};
  for (int a = 0; a < 3; ++a) {
    if (kind == Kind::rectilinear) coords[a]->assign(static_cast<std::size_t>(out.dims[a]), 0.0);
    axis_covered[a].assign(static_cast<std::size_t>(out.dims[a]), 0);
  }
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const auto& [ext, b] = pieces[p];
    const std::string which = "piece " + std::to_string(p) + " of " + tag(dataset.name);
    for (int a = 0; a < 3; ++a) {
      if (ext[2 * a] < whole[2 * a] || ext[2 * a + 1] > whole[2 * a + 1]) {
        fail(dataset, which + " has an Extent outside the WholeExtent");
      }
    }
    bool same = b.vectors_name == first.vectors_name &&
                b.vectors.empty() == first.vectors.empty() &&
                b.scalars.size() == first.scalars.size();
    for (const auto& s : first.scalars) same = same && b.scalars.count(s.first) == 1;
    if (!same) {
      fail(dataset, which + " holds other point-data arrays than piece 0 (pieces must agree)");
    }
    const int off[3] = {static_cast<int>(ext[0] - whole[0]), static_cast<int>(ext[2] - whole[2]),
                        static_cast<int>(ext[4] - whole[4])};
    for (int a = 0; a < 3; ++a) {
      for (int i = 0; i < b.dims[a]; ++i) {
        const auto w = static_cast<std::size_t>(off[a] + i);
        axis_covered[a][w] = 1;
        if (kind == Kind::rectilinear) {
          const auto& src = a == 0 ? b.x_coords : a == 1 ? b.y_coords : b.z_coords;
          (*coords[a])[w] = src[static_cast<std::size_t>(i)];
        }
      }
    }
    for (int k = 0; k < b.dims[2] && per_point; ++k) {
      for (int j = 0; j < b.dims[1]; ++j) {
        for (int i = 0; i < b.dims[0]; ++i) {
          const std::size_t from = b.index(i, j, k);
          const std::size_t to = out.index(i + off[0], j + off[1], k + off[2]);
          covered[to] = 1;
          if (!b.vectors.empty()) out.vectors[to] = b.vectors[from];
          if (kind == Kind::curvilinear) out.points[to] = b.points[from];
          for (const auto& [name, v] : b.scalars) out.scalars[name][to] = v[from];
        }
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    const auto gap = std::find(axis_covered[a].begin(), axis_covered[a].end(), 0);
    if (gap != axis_covered[a].end()) {
      fail(dataset, "the pieces leave index " +
                        std::to_string(whole[2 * a] + (gap - axis_covered[a].begin())) +
                        " of axis " + std::string(1, static_cast<char>('x' + a)) +
                        " of the WholeExtent uncovered");
    }
  }
  const auto hole = std::find(covered.begin(), covered.end(), 0);
  if (hole != covered.end()) {
    const auto h = static_cast<std::size_t>(hole - covered.begin());
    const std::size_t ni = static_cast<std::size_t>(out.dims[0]),
                      nj = static_cast<std::size_t>(out.dims[1]);
    fail(dataset, "the pieces leave point (" + std::to_string(h % ni) + ", " +
                      std::to_string(h / ni % nj) + ", " + std::to_string(h / (ni * nj)) +
                      ") of the WholeExtent uncovered");
  }
  return out;
}

StructuredDataset FileReader::read(bool block_only) {
  const XmlElement& root = element(0);
  if (root.name != "VTKFile") fail(root, "not a VTK XML file (the root element is not <VTKFile>)");
  const std::string& type = required(root, "type");
  layout_from_root();
  Kind kind = Kind::uniform;
  if (type == "ImageData") {
    kind = Kind::uniform;
  } else if (type == "RectilinearGrid") {
    kind = Kind::rectilinear;
  } else if (type == "StructuredGrid") {
    kind = Kind::curvilinear;
  } else if (type == "vtkMultiBlockDataSet" && !block_only) {
    return read_multiblock(root);
  } else {
    const bool parallel = type.rfind("P", 0) == 0 && type.size() > 1 &&
                          std::isupper(static_cast<unsigned char>(type[1]));
    // A type VTK defines is named; anything else is described.
    const std::string found =
        is_vtk_type(type) ? " " + type + " (" : " (" + detail::describe_token(type) + "; ";
    fail(root, std::string(parallel ? "parallel (.pvt?) files are not supported; read their "
                                      "pieces through a .vtm. "
                                    : "") +
                   "unsupported type" + found + "supported: ImageData, RectilinearGrid, " +
                   "StructuredGrid" + (block_only ? " in a .vtm block" : ", vtkMultiBlockDataSet") +
                   ")");
  }
  const int index = only_child(0, type.c_str());
  const XmlElement& dataset = element(index);
  const Extent whole = extent(dataset, "WholeExtent");
  if (kind == Kind::uniform) {
    const auto o = attribute_numbers(dataset, "Origin", 3, "0 0 0");
    const auto s = attribute_numbers(dataset, "Spacing", 3, "1 1 1");
    const auto d = attribute_numbers(dataset, "Direction", 9, "1 0 0 0 1 0 0 0 1");
    // As read_vtk_legacy: a flipped or flat axis is far more likely a broken file than meant.
    if (s[0] <= 0 || s[1] <= 0 || s[2] <= 0) {
      fail(dataset, "Spacing must be positive on every axis");
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        if (d[static_cast<std::size_t>(3 * r + c)] != (r == c ? 1.0 : 0.0)) {
          fail(dataset, "a Direction other than the identity (a rotated image) is not supported");
        }
      }
    }
    origin_ = Vec3(o[0], o[1], o[2]);
    spacing_ = Vec3(s[0], s[1], s[2]);
  }
  const auto piece_indices = doc_.children(index, "Piece");
  if (piece_indices.empty()) fail(dataset, tag(type) + " has no <Piece>");
  std::vector<std::pair<Extent, StructuredBlock>> pieces;
  for (const int p : piece_indices) {
    const Extent ext = extent(element(p), "Extent");
    pieces.emplace_back(ext, read_piece(p, ext, kind));
  }
  StructuredBlock block = assemble(dataset, whole, kind, std::move(pieces));
  if (kind == Kind::rectilinear) {
    const std::string where = context_ + ": " + dataset.place();
    check_increasing(block.x_coords, 0, where);
    check_increasing(block.y_coords, 1, where);
    check_increasing(block.z_coords, 2, where);
  }
  StructuredDataset out;
  out.blocks.push_back(std::move(block));
  return out;
}

StructuredDataset FileReader::read_multiblock(const XmlElement& root) const {
  const int top = only_child(0, "vtkMultiBlockDataSet");
  // Every <DataSet file=...> below it, in document order (nested <Block>s and <Piece>s flattened;
  // elements are stored in document order, and nesting is bounded by kMaxXmlDepth).
  StructuredDataset out;
  const fs::path folder = fs::path(path_).parent_path();
  for (std::size_t i = static_cast<std::size_t>(top) + 1; i < doc_.elements.size(); ++i) {
    const XmlElement& e = doc_.elements[i];
    int up = e.parent;
    while (up > top) up = element(up).parent;
    if (up != top) break;  // past the multiblock element
    if (e.name != "DataSet") continue;
    const std::string* file = e.attribute("file");
    if (file == nullptr || file->empty()) continue;  // an empty block
    const std::string block_path = (folder / *file).string();
    // Its index as the integer it is (an attribute's text is never quoted).
    const std::string* id = e.attribute("index");
    std::int64_t index = 0;
    bool has_index = false;
    if (id != nullptr && !id->empty()) {
      const auto r = std::from_chars(id->data(), id->data() + id->size(), index);
      has_index = r.ec == std::errc() && r.ptr == id->data() + id->size();
    }
    try {
      FileReader block(block_path, options_);
      auto d = block.read(true);
      out.blocks.push_back(std::move(d.blocks[0]));
    } catch (const IoError& err) {
      throw IoError("cannot read VTK multiblock file '" + path_ + "': " + e.place() + ": DataSet" +
                    (has_index ? " index " + std::to_string(index) : std::string()) + ": " +
                    err.what());
    }
  }
  if (out.blocks.empty()) fail(root, "the multiblock lists no dataset file");
  return out;
}

}  // namespace

StructuredDataset read_vtk_xml(const std::string& path, const VtkReadOptions& options) {
  FileReader reader(path, options);
  return reader.read(false);
}

StructuredDataset read_vtk_dataset(const std::string& path, const VtkReadOptions& options) {
  require_regular_file(path, "VTK file");
  bool xml = false;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char head[256];
    const std::size_t n = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    std::size_t i = n >= 3 && std::memcmp(head, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
    while (i < n && is_blank(head[i])) ++i;
    xml = i < n && head[i] == '<';
  }
  return xml ? read_vtk_xml(path, options) : read_vtk_legacy(path, options);
}

}  // namespace bubbles::io
