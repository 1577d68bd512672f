#pragma once
// Internal to io/vtk_xml_reader*.cpp: the XML part of a VTK XML file as a flat list of elements,
// parsed with expat. Appended data (`<AppendedData encoding="raw|base64">` then `_` then bytes)
// is not XML: expat is given the text up to that element's start tag only, and the position of
// the first byte after the `_` marker is returned for reading by offset.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bubbles::io::vtk_xml_detail {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  int parent = -1;            ///< index in XmlDocument::elements, -1 for the root
  std::vector<int> children;  ///< indices, in document order
  std::string text;           ///< character data directly inside (kept for DataArray only)
  std::uint64_t line = 0, column = 0;  ///< of the start tag, from 1

  /// The value of attribute `key`, or nullptr.
  const std::string* attribute(std::string_view key) const;
  /// "line L, column C".
  std::string place() const;
};

struct XmlDocument {
  std::vector<XmlElement> elements;  ///< document order; elements[0] is the root
  bool has_appended = false;
  std::string appended_encoding;  ///< the AppendedData `encoding` attribute ("raw", "base64")
  std::uint64_t appended_line = 0;
  std::uint64_t appended_offset = 0;  ///< file offset of the first byte after the `_` marker

  /// Indices of the children of element `parent` named `name`.
  std::vector<int> children(int parent, std::string_view name) const;
};

/// Elements may nest at most this deep (VTK files nest 6 or 7 levels; a .vtm a few more).
constexpr int kMaxXmlDepth = 64;

/// Parses the XML of `bytes` (a whole file). Throws IoError("<context>: line L, column C: what")
/// for malformed XML, a DOCTYPE (refused: VTK files have none, and it is the door to entity
/// expansion), nesting beyond kMaxXmlDepth, an AppendedData element that is not the last child
/// of the root or lacks the `_` marker, an empty document. Thread-safe (one parser per call).
XmlDocument parse_xml_document(const std::string& bytes, const std::string& context);

}  // namespace bubbles::io::vtk_xml_detail
