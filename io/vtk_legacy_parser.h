#pragma once
// Internal to io/vtk_legacy*.cpp (not installed: cmake/install.cmake): the parser of a VTK legacy
// file. Its tokenizer, value reading (ASCII and BINARY) and header are in io/vtk_legacy.cpp, the
// dataset's geometry and attribute sections in io/vtk_legacy_sections.cpp. Every error is an
// IoError naming the file and the place (io/message_text.h says what a message may quote). A
// parser is used by one thread, once.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/file_bytes.h"
#include "io/message_text.h"
#include "io/structured_data.h"
#include "io/vtk_legacy.h"

namespace bubbles::io::vtk_legacy_detail {

/// ASCII lower and upper case of `s`.
std::string lower(std::string_view s);
std::string upper(std::string_view s);

/// True when `t` is a keyword of the legacy format (VTK's file-formats document), in any case.
bool is_keyword(std::string_view t);

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f';
}

// A value type of the legacy format and its size in BINARY files (0: bit, packed).
struct ValueType {
  std::string name;
  int size = 4;
  bool is_float = false;
  bool is_signed = true;
};

/// The value type a legacy type token names (any case), or nullopt for one not read here.
std::optional<ValueType> value_type(std::string_view token);

/// Reads one file: the constructor reads its bytes (IoError when it cannot, or it exceeds
/// options.max_bytes), parse() the whole dataset (IoError on any error).
class VtkLegacyParser {
 public:
  VtkLegacyParser(const std::string& path, const VtkReadOptions& options)
      : path_(path), options_(options), bytes_(read_file_bytes(path, options.max_bytes)) {}

  StructuredDataset parse();

 private:
  using Tokens = std::vector<std::string_view>;
  using Kind = StructuredBlock::Kind;

  // --- places and errors ---
  std::string place(std::size_t pos, std::size_t line) const {
    if (line > 0) return "line " + std::to_string(line);
    return "byte offset " + std::to_string(pos);
  }
  std::string here() const { return place(pos_, lines_valid_ ? line_ : 0); }
  [[noreturn]] void fail_at(const std::string& where, const std::string& what) const {
    throw IoError("cannot read VTK file '" + path_ + "': " + where + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail_at(keyword_place_, what); }

  // --- text ---
  bool at_end() const { return pos_ >= bytes_.size(); }
  void skip_space() {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  // The rest of the current line (without its end of line), consuming the '\n'.
  std::string_view raw_line() {
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
    std::string_view line(bytes_.data() + start, pos_ - start);
    if (pos_ < bytes_.size()) {
      ++pos_;
      ++line_;
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }
  static Tokens split(std::string_view line) {
    Tokens tokens;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_space(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > start) tokens.push_back(line.substr(start, i - start));
    }
    return tokens;
  }
  // The next non-blank line, split into tokens (empty at the end of the file). Binary data
  // starts right after the line's '\n'.
  Tokens keyword_line() {
    skip_space();
    keyword_place_ = here();
    if (at_end()) return {};
    return split(raw_line());
  }

  // --- numbers ---
  // Numbers of a header line `t` that follow `after` (its keyword, or the array it declares).
  std::int64_t header_int(const Tokens& t, std::size_t i, const char* what, std::int64_t lo,
                          std::int64_t hi, const std::string& after) const {
    if (i >= t.size()) fail("missing " + std::string(what) + " after " + after);
    std::int64_t v = 0;
    const char* b = t[i].data();
    const char* e = b + t[i].size();
    if (*b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) {
      fail("bad " + std::string(what) + " after " + after + ": expected an integer, found " +
           detail::describe_token(t[i]));
    }
    if (v < lo || v > hi) {
      fail(std::string(what) + " " + std::to_string(v) + " after " + after + " is out of range [" +
           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return v;
  }
  static bool parse_double(std::string_view token, double& v) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    return r.ec == std::errc() && r.ptr == e;
  }
  double header_double(const Tokens& t, std::size_t i, const char* what,
                       const std::string& after) const {
    if (i >= t.size()) fail("missing " + std::string(what) + " after " + after);
    double v = 0;
    if (!parse_double(t[i], v)) {
      fail("bad number for " + std::string(what) + " after " + after +
           ": expected a number, found " + detail::describe_token(t[i]));
    }
    if (!std::isfinite(v)) fail("non-finite " + std::string(what) + " after " + after);
    return v;
  }
  ValueType type_token(const Tokens& t, std::size_t i, const std::string& after) const {
    if (i >= t.size()) fail("missing data type after " + after);
    const auto type = value_type(t[i]);
    if (!type) {
      // VTK's own names that this reader does not read are quoted; anything else is described.
      const std::string found =
          detail::is_known_word(t[i], {"string", "utf8_string", "variant"}, true)
              ? "'" + lower(t[i]) + "'"
              : "(" + detail::describe_token(t[i]) + ")";
      fail("unsupported data type " + found + " after " + after +
           " (supported: bit, char, unsigned_char, short, unsigned_short, int, unsigned_int, " +
           "long, unsigned_long, vtkIdType, vtktypeint64, vtktypeuint64, float, double)");
    }
    return *type;
  }

  // Reads `count` values of `type` (the data of keyword `label`); `finite` asks for every value
  // to be finite. `keep` false: skipped (still checked for presence and syntax).
  std::vector<double> values(std::uint64_t count, const ValueType& type, const std::string& label,
                             bool keep, bool finite);
  double binary_value(const char* p, const ValueType& type) const;

  // --- sections ---
  void dataset_line(const Tokens& t);
  void geometry_line(const Tokens& t, const std::string& key);
  void attribute_line(const Tokens& t, const std::string& key);
  void field(const Tokens& t, bool point_data);
  void offer_vectors(const std::string& name, const std::vector<double>& xyz, bool keyword);
  // An array's name is quoted only when it is the one the caller asked for (the scene's own
  // word); otherwise the array is named by its place.
  std::string array_name_text(const std::string& name) const {
    return !options_.vectors.empty() && name == options_.vectors ? " '" + name + "'" : "";
  }
  void skip_metadata();
  std::uint64_t section_count() const { return point_section_ ? point_count_ : cell_count_; }
  void require_dims(const std::string& key) const {
    if (!have_dims_) fail(key + " before DIMENSIONS");
  }

  const std::string& path_;
  const VtkReadOptions& options_;
  std::string bytes_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  bool lines_valid_ = true;  // false once binary data has been passed: places become offsets
  std::string keyword_place_ = "line 1";
  bool binary_ = false;

  bool have_dataset_ = false;
  bool have_dims_ = false;
  bool in_section_ = false;
  bool point_section_ = false;
  bool have_point_data_ = false;
  int section_arrays_ = 0;  // attribute arrays read so far in the current section
  std::uint64_t point_count_ = 0, cell_count_ = 0;
  bool have_coords_[3] = {false, false, false};
  bool have_points_ = false;
  bool vectors_from_keyword_ = false;
  bool have_vectors_ = false;
  StructuredBlock block_;
};

}  // namespace bubbles::io::vtk_legacy_detail
