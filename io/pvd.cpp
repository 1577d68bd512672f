// ParaView .pvd collections (io/vtk_xml.h): the collection text, its reader, and the series that
// grows one in place as a run writes its steps.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/exceptions.h"
#include "io/atomic_file.h"
#include "io/message_text.h"
#include "io/vtk_xml.h"
#include "io/vtk_xml_text.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;
using detail::host_is_little_endian;
using detail::xml_escape;

// Locale-independent shortest round-trip formatting (snprintf would follow LC_NUMERIC).
std::string format_double(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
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
