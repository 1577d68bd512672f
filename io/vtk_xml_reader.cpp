// Reader of VTK XML field files (io/vtk_xml_reader.h): the file and its VTKFile attributes, the
// values of a DataArray (ascii, binary or appended), ImageData, RectilinearGrid and StructuredGrid
// datasets, and the .vtm multiblock listing them. The pieces of a dataset are read and assembled
// in io/vtk_xml_reader_pieces.cpp.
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
#include "io/vtk_xml_reader_file.h"

namespace bubbles::io {
namespace vtk_xml_detail {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMaxPoints = std::numeric_limits<int>::max();

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

// The dataset types of VTK's XML formats (the VTKFile type attribute).
bool is_vtk_type(const std::string& type) {
  return io::detail::is_known_word(
      type,
      {"ImageData", "RectilinearGrid", "StructuredGrid", "PolyData", "UnstructuredGrid",
       "PImageData", "PRectilinearGrid", "PStructuredGrid", "PPolyData", "PUnstructuredGrid",
       "vtkMultiBlockDataSet", "vtkOverlappingAMR", "vtkNonOverlappingAMR", "vtkPartitionedDataSet",
       "vtkPartitionedDataSetCollection", "HyperTreeGrid", "Collection"});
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

}  // namespace

std::string tag(const std::string& name) {
  if (io::detail::is_known_word(name, {"VTKFile",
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
    const std::string found = io::detail::is_known_word(type_name, {"String", "Bit"})
                                  ? " " + type_name + " ("
                                  : " (" + io::detail::describe_token(type_name) + "; ";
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
        is_vtk_type(type) ? " " + type + " (" : " (" + io::detail::describe_token(type) + "; ";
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

}  // namespace vtk_xml_detail

using namespace vtk_xml_detail;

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
