#pragma once
// Internal to io/vtk_xml_reader*.cpp (not installed: cmake/install.cmake): the reader of one VTK
// XML dataset file. The file, its header attributes, its data arrays and the dataset types are
// read in io/vtk_xml_reader.cpp; the pieces (geometry and point data) and their assembly into the
// whole extent in io/vtk_xml_reader_pieces.cpp. Every error is an IoError naming the file and the
// element's place (io/message_text.h says what a message may quote). A reader is used by one
// thread, once.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "io/file_bytes.h"
#include "io/structured_data.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml_data_arrays.h"
#include "io/vtk_xml_document.h"

namespace bubbles::io::vtk_xml_detail {

using Kind = StructuredBlock::Kind;
using Extent = std::array<std::int64_t, 6>;

/// An element as messages name it: <Name> for the elements VTK's XML formats define, "the
/// element" for any other name (the file's own text, not quoted). Never throws but bad_alloc.
std::string tag(const std::string& name);

/// FIFOs and devices would block or never end: throws IoError naming `what` and `path` for
/// anything but a regular file, a directory or a missing file (those the reader reports).
void require_regular_file(const std::string& path, const std::string& what);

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

}  // namespace bubbles::io::vtk_xml_detail
