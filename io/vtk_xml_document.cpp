#include "io/vtk_xml_document.h"

#include <expat.h>

#include <algorithm>
#include <limits>
#include <memory>

#include "geometry/exceptions.h"

namespace bubbles::io::vtk_xml_detail {
namespace {

struct ParserFree {
  void operator()(XML_ParserStruct* p) const { XML_ParserFree(p); }
};

// The state expat's callbacks fill.
struct Builder {
  XML_Parser parser = nullptr;
  XmlDocument doc;
  std::vector<int> open;  // indices of the open elements
  std::string error;      // set by a callback that stopped the parser
  std::uint64_t error_line = 0, error_column = 0;

  void stop(const std::string& why) {
    if (error.empty()) {
      error = why;
      error_line = XML_GetCurrentLineNumber(parser);
      error_column = XML_GetCurrentColumnNumber(parser) + 1;
    }
    XML_StopParser(parser, XML_FALSE);
  }
};

void on_start(void* data, const XML_Char* name, const XML_Char** attributes) {
  auto& b = *static_cast<Builder*>(data);
  if (b.open.size() >= static_cast<std::size_t>(kMaxXmlDepth)) {
    b.stop("elements nested more than " + std::to_string(kMaxXmlDepth) + " deep");
    return;
  }
  XmlElement e;
  e.name = name;
  for (const XML_Char** a = attributes; a[0] != nullptr; a += 2) e.attributes.emplace_back(a[0], a[1]);
  e.parent = b.open.empty() ? -1 : b.open.back();
  e.line = XML_GetCurrentLineNumber(b.parser);
  e.column = XML_GetCurrentColumnNumber(b.parser) + 1;
  const int index = static_cast<int>(b.doc.elements.size());
  if (e.parent >= 0) b.doc.elements[static_cast<std::size_t>(e.parent)].children.push_back(index);
  b.doc.elements.push_back(std::move(e));
  b.open.push_back(index);
}

void on_end(void* data, const XML_Char* /*name*/) {
  auto& b = *static_cast<Builder*>(data);
  if (!b.open.empty()) b.open.pop_back();
}

void on_text(void* data, const XML_Char* s, int len) {
  auto& b = *static_cast<Builder*>(data);
  if (b.open.empty()) return;
  XmlElement& e = b.doc.elements[static_cast<std::size_t>(b.open.back())];
  if (e.name == "DataArray") e.text.append(s, static_cast<std::size_t>(len));
}

void on_doctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
  static_cast<Builder*>(data)->stop("a DOCTYPE declaration (VTK XML files have none; refused)");
}

// Where "<AppendedData" starts, and one past the '>' that ends its start tag (npos if none).
std::pair<std::size_t, std::size_t> find_appended_tag(const std::string& bytes) {
  const std::size_t start = bytes.find("<AppendedData");
  if (start == std::string::npos) return {start, start};
  char quote = 0;
  for (std::size_t i = start; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '>') {
      return {start, i + 1};
    }
  }
  return {start, std::string::npos};
}

// Feeds expat `n` bytes from `p` in pieces its int length can take.
bool feed(XML_Parser parser, const char* p, std::size_t n, bool final) {
  constexpr std::size_t kChunk = std::size_t{1} << 30;
  do {
    const std::size_t k = std::min(n, kChunk);
    n -= k;
    if (XML_Parse(parser, p, static_cast<int>(k), final && n == 0) != XML_STATUS_OK) return false;
    p += k;
  } while (n > 0);
  return true;
}

}  // namespace

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::string XmlElement::place() const {
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::vector<int> XmlDocument::children(int parent, std::string_view name) const {
  std::vector<int> out;
  for (const int c : elements[static_cast<std::size_t>(parent)].children) {
    if (elements[static_cast<std::size_t>(c)].name == name) out.push_back(c);
  }
  return out;
}

XmlDocument parse_xml_document(const std::string& bytes, const std::string& context) {
  std::unique_ptr<XML_ParserStruct, ParserFree> parser(XML_ParserCreate(nullptr));
  if (!parser) throw IoError(context + ": out of memory creating the XML parser");
  Builder b;
  b.parser = parser.get();
  XML_SetUserData(b.parser, &b);
  XML_SetElementHandler(b.parser, on_start, on_end);
  XML_SetCharacterDataHandler(b.parser, on_text);
  XML_SetStartDoctypeDeclHandler(b.parser, on_doctype);

  const auto [tag_start, tag_end] = find_appended_tag(bytes);
  const bool appended = tag_start != std::string::npos;
  const auto xml_error = [&](const std::string& what, std::uint64_t line, std::uint64_t column) {
    throw IoError(context + ": line " + std::to_string(line) + ", column " +
                  std::to_string(column) + ": " + what);
  };
  const auto expat_error = [&] {
    if (!b.error.empty()) xml_error(b.error, b.error_line, b.error_column);
    xml_error(std::string("malformed XML: ") + XML_ErrorString(XML_GetErrorCode(b.parser)),
              XML_GetCurrentLineNumber(b.parser), XML_GetCurrentColumnNumber(b.parser) + 1);
  };

  if (!appended) {
    if (!feed(b.parser, bytes.data(), bytes.size(), true)) expat_error();
  } else {
    if (tag_end == std::string::npos) {
      throw IoError(context + ": the <AppendedData> start tag at byte offset " +
                    std::to_string(tag_start) + " is not closed by '>'");
    }
    // The XML up to and including <AppendedData ...>; then the end tags a well-formed file has
    // after its data, so that expat finishes (whatever it deferred) and reports any element
    // left open before it. An error in those end tags means the element is misplaced.
    if (!feed(b.parser, bytes.data(), tag_end, false)) expat_error();
    const std::string root = b.doc.elements.empty() ? std::string("VTKFile") : b.doc.elements[0].name;
    const std::string close = "</AppendedData></" + root + ">";
    const bool closed = feed(b.parser, close.data(), close.size(), true);
    const XML_Index failed_at = closed ? -1 : XML_GetCurrentByteIndex(b.parser);
    const bool last_child = !b.doc.elements.empty() && b.doc.elements.back().name == "AppendedData" &&
                            b.doc.elements.back().parent == 0;
    if (!closed && b.error.empty() && failed_at >= static_cast<XML_Index>(tag_end)) {
      throw IoError(context + ": byte offset " + std::to_string(tag_start) +
                    ": <AppendedData> must be a child of the root element, after every other "
                    "element");
    }
    if (!closed) expat_error();
    if (!last_child) {
      throw IoError(context + ": byte offset " + std::to_string(tag_start) +
                    ": <AppendedData> must be a child of the root element, after every other "
                    "element");
    }
    std::size_t marker = tag_end;
    while (marker < bytes.size() && (bytes[marker] == ' ' || bytes[marker] == '\t' ||
                                     bytes[marker] == '\r' || bytes[marker] == '\n')) {
      ++marker;
    }
    if (marker >= bytes.size() || bytes[marker] != '_') {
      throw IoError(context + ": byte offset " + std::to_string(marker) +
                    ": the appended data does not start with the '_' marker");
    }
    const XmlElement& a = b.doc.elements.back();
    b.doc.has_appended = true;
    b.doc.appended_line = a.line;
    const std::string* encoding = a.attribute("encoding");
    b.doc.appended_encoding = encoding != nullptr ? *encoding : std::string();
    b.doc.appended_offset = marker + 1;
  }
  if (b.doc.elements.empty()) throw IoError(context + ": no XML element");
  return std::move(b.doc);
}

}  // namespace bubbles::io::vtk_xml_detail
