#include "io/vtk_legacy.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "io/file_bytes.h"
#include "io/message_text.h"

namespace bubbles::io {
namespace {

using Kind = StructuredBlock::Kind;

constexpr std::uint64_t kMaxPoints = std::numeric_limits<int>::max();
constexpr std::uint64_t kMaxComponents = 1u << 16;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// The keywords of the legacy format (VTK's file-formats document), which messages may quote (as
// VTK writes them); any other token is the file's own text and is only described
// (io/message_text.h).
bool is_keyword(std::string_view t) {
  return detail::is_known_word(t,
                               {"DATASET",
                                "POINT_DATA",
                                "CELL_DATA",
                                "DIMENSIONS",
                                "ORIGIN",
                                "SPACING",
                                "ASPECT_RATIO",
                                "X_COORDINATES",
                                "Y_COORDINATES",
                                "Z_COORDINATES",
                                "POINTS",
                                "SCALARS",
                                "VECTORS",
                                "NORMALS",
                                "TENSORS",
                                "TENSORS6",
                                "TEXTURE_COORDINATES",
                                "GLOBAL_IDS",
                                "PEDIGREE_IDS",
                                "COLOR_SCALARS",
                                "LOOKUP_TABLE",
                                "FIELD",
                                "METADATA",
                                "INFORMATION",
                                "COMPONENT_NAMES",
                                "NULL_ARRAY",
                                "CELLS",
                                "CELL_TYPES",
                                "OFFSETS",
                                "CONNECTIVITY",
                                "VERTICES",
                                "LINES",
                                "POLYGONS",
                                "TRIANGLE_STRIPS",
                                "ASCII",
                                "BINARY"},
                               true);
}
// A token where a keyword was expected: the keyword, or what kind of token it is.
std::string keyword_or_kind(std::string_view t) {
  return is_keyword(t) ? upper(t) : detail::describe_token(t);
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f';
}

// VTK legacy writers encode spaces and other special characters in names as %XX.
std::string decode_name(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

// A value type of the legacy format and its size in BINARY files (0: bit, packed).
struct ValueType {
  std::string name;
  int size = 4;
  bool is_float = false;
  bool is_signed = true;
};

std::optional<ValueType> value_type(std::string_view token) {
  const std::string t = lower(token);
  if (t == "bit") return ValueType{t, 0, false, false};
  if (t == "unsigned_char") return ValueType{t, 1, false, false};
  if (t == "char" || t == "signed_char") return ValueType{t, 1, false, true};
  if (t == "unsigned_short") return ValueType{t, 2, false, false};
  if (t == "short") return ValueType{t, 2, false, true};
  if (t == "unsigned_int") return ValueType{t, 4, false, false};
  if (t == "int" || t == "vtkidtype") return ValueType{t, 4, false, true};  // VTK writes ids as int
  if (t == "unsigned_long" || t == "vtktypeuint64") return ValueType{t, 8, false, false};
  if (t == "long" || t == "vtktypeint64") return ValueType{t, 8, false, true};
  if (t == "float") return ValueType{t, 4, true, true};
  if (t == "double") return ValueType{t, 8, true, true};
  return std::nullopt;
}

class Parser {
 public:
  Parser(const std::string& path, const VtkReadOptions& options)
      : path_(path), options_(options), bytes_(read_file_bytes(path, options.max_bytes)) {}

  StructuredDataset parse();

 private:
  using Tokens = std::vector<std::string_view>;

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

double Parser::binary_value(const char* p, const ValueType& type) const {
  std::uint64_t u = 0;
  for (int b = 0; b < type.size; ++b) u = (u << 8) | static_cast<unsigned char>(p[b]);
  if (type.is_float) {
    if (type.size == 4) {
      const auto u32 = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &u32, 4);
      return f;
    }
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }
  if (!type.is_signed) return static_cast<double>(u);
  switch (type.size) {
    case 1:
      return static_cast<std::int8_t>(static_cast<std::uint8_t>(u));
    case 2:
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(u));
    case 4:
      return static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
    default:
      return static_cast<double>(static_cast<std::int64_t>(u));
  }
}

std::vector<double> Parser::values(std::uint64_t count, const ValueType& type,
                                   const std::string& label, bool keep, bool finite) {
  finite = finite && !options_.allow_non_finite;
  std::vector<double> out;
  if (binary_) {
    const std::uint64_t bytes = type.size == 0 ? (count + 7) / 8 : count * type.size;
    const std::uint64_t left = bytes_.size() - pos_;
    if (bytes > left) {
      fail_at("byte offset " + std::to_string(pos_),
              "truncated: " + label + " needs " + std::to_string(count) + " " + type.name +
                  " values (" + std::to_string(bytes) + " bytes) but the file has only " +
                  std::to_string(left) + " bytes left");
    }
    lines_valid_ = false;
    const char* p = bytes_.data() + pos_;
    if (keep) out.resize(count);
    for (std::uint64_t n = 0; n < count && (keep || finite); ++n) {
      double v;
      if (type.size == 0) {
        v = (static_cast<unsigned char>(p[n / 8]) >> (7 - n % 8)) & 1u;
      } else {
        v = binary_value(p + n * type.size, type);
      }
      if (finite && !std::isfinite(v)) {
        fail_at("byte offset " + std::to_string(pos_ + n * type.size),
                "non-finite value in " + label + " (value " + std::to_string(n) + ")");
      }
      if (keep) out[n] = v;
    }
    pos_ += bytes;
    return out;
  }
  // ASCII: every value takes at least two characters, which bounds the allocation.
  if (count > (bytes_.size() - pos_) / 2 + 1) {
    skip_space();
    fail_at(here(), "truncated: " + label + " needs " + std::to_string(count) +
                        " values but the rest of the file is only " +
                        std::to_string(bytes_.size() - pos_) + " bytes");
  }
  if (keep) out.resize(count);
  for (std::uint64_t n = 0; n < count; ++n) {
    skip_space();
    if (at_end()) {
      fail_at(here(), "truncated: " + label + " needs " + std::to_string(count) +
                          " values, the file ends after " + std::to_string(n));
    }
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    const std::string_view token(bytes_.data() + start, pos_ - start);
    double v = 0;
    if (!parse_double(token, v)) {
      fail_at("line " + std::to_string(line_),
              "bad number in " + label + " (value " + std::to_string(n) + " of " +
                  std::to_string(count) + "): expected a number, found " +
                  detail::describe_token(token));
    }
    if (!type.is_float && v != std::floor(v)) {
      fail_at("line " + std::to_string(line_), "non-integer value in " + label + " of type " +
                                                   type.name + " (value " + std::to_string(n) +
                                                   ")");
    }
    if (type.is_float && type.size == 4) v = static_cast<float>(v);  // as BINARY would give
    if (finite && !std::isfinite(v)) {
      fail_at("line " + std::to_string(line_),
              "non-finite value in " + label + " (value " + std::to_string(n) + ")");
    }
    if (keep) out[n] = v;
  }
  return out;
}

void Parser::offer_vectors(const std::string& name, const std::vector<double>& xyz, bool keyword) {
  if (!options_.vectors.empty()) {
    if (name != options_.vectors || have_vectors_) return;
  } else if (have_vectors_ && (vectors_from_keyword_ || !keyword)) {
    return;
  }
  block_.vectors.resize(xyz.size() / 3);
  for (std::size_t n = 0; n < block_.vectors.size(); ++n) {
    block_.vectors[n] = Vec3(xyz[3 * n], xyz[3 * n + 1], xyz[3 * n + 2]);
  }
  block_.vectors_name = name;
  have_vectors_ = true;
  vectors_from_keyword_ = keyword;
}

void Parser::skip_metadata() {
  // METADATA (VTK 5.1): INFORMATION and COMPONENT_NAMES lines up to an empty line.
  while (!at_end()) {
    const std::string_view line = raw_line();
    if (split(line).empty()) return;
  }
}

void Parser::dataset_line(const Tokens& t) {
  if (have_dataset_) fail("second DATASET line");
  if (t.size() < 2) fail("DATASET without a type");
  const std::string type = lower(t[1]);
  if (type == "structured_points") {
    block_.kind = Kind::uniform;
  } else if (type == "rectilinear_grid") {
    block_.kind = Kind::rectilinear;
  } else if (type == "structured_grid") {
    block_.kind = Kind::curvilinear;
  } else if (type == "polydata" || type == "unstructured_grid" || type == "field") {
    fail("unsupported DATASET type '" + upper(type) +
         "' (supported: STRUCTURED_POINTS, RECTILINEAR_GRID, STRUCTURED_GRID)");
  } else {
    fail("unknown DATASET type (" + detail::describe_token(t[1]) +
         "; supported: STRUCTURED_POINTS, RECTILINEAR_GRID, STRUCTURED_GRID)");
  }
  have_dataset_ = true;
}

void Parser::geometry_line(const Tokens& t, const std::string& key) {
  const bool uniform = block_.kind == Kind::uniform;
  const std::string kw = upper(key);  // a keyword (dispatched on), as VTK writes it
  if (key == "dimensions") {
    if (have_dims_) fail("second DIMENSIONS line");
    std::uint64_t n = 1;
    for (int a = 0; a < 3; ++a) {
      block_.dims[a] = static_cast<int>(header_int(t, 1 + a, "dimension", 1, kMaxPoints, kw));
    }
    for (int a = 0; a < 3; ++a) {
      n *= static_cast<std::uint64_t>(block_.dims[a]);
      if (n > kMaxPoints) {
        fail("DIMENSIONS " + std::to_string(block_.dims[0]) + " " + std::to_string(block_.dims[1]) +
             " " + std::to_string(block_.dims[2]) + " exceed " + std::to_string(kMaxPoints) +
             " points");
      }
    }
    point_count_ = n;
    have_dims_ = true;
  } else if (uniform && (key == "origin" || key == "spacing" || key == "aspect_ratio")) {
    Vec3 v(header_double(t, 1, "x", kw), header_double(t, 2, "y", kw),
           header_double(t, 3, "z", kw));
    if (key == "origin") {
      block_.origin = v;
    } else {
      // Refused rather than read as a flipped axis: VTK's own readers and filters assume positive
      // spacing, so a file with a negative one is far more likely wrong than meant
      // (docs/reliability.md).
      if (v.x() == 0 || v.y() == 0 || v.z() == 0) fail("zero spacing in " + kw);
      if (v.x() < 0 || v.y() < 0 || v.z() < 0) {
        fail("negative spacing in " + kw + " (a spacing must be positive)");
      }
      block_.spacing = v;
    }
  } else if (block_.kind == Kind::rectilinear &&
             (key == "x_coordinates" || key == "y_coordinates" || key == "z_coordinates")) {
    require_dims(kw);
    const int a = key[0] - 'x';
    if (have_coords_[a]) fail("second " + kw);
    const auto n = header_int(t, 1, "count", 0, std::numeric_limits<int>::max(), kw);
    if (n != block_.dims[a]) {
      fail(kw + " has " + std::to_string(n) + " values but DIMENSIONS gives " +
           std::to_string(block_.dims[a]));
    }
    const ValueType type = type_token(t, 2, kw);
    auto v = values(static_cast<std::uint64_t>(n), type, kw, true, true);
    // A zero or negative spacing: refused here, where the file and line can be named.
    for (std::size_t i = 1; i < v.size(); ++i) {
      if (!(v[i] > v[i - 1])) {
        fail(kw + " must be strictly increasing, but value " + std::to_string(i) + " (" +
             std::to_string(v[i]) + ") does not exceed value " + std::to_string(i - 1) + " (" +
             std::to_string(v[i - 1]) + ")");
      }
    }
    (a == 0 ? block_.x_coords : a == 1 ? block_.y_coords : block_.z_coords) = std::move(v);
    have_coords_[a] = true;
  } else if (block_.kind == Kind::curvilinear && key == "points") {
    require_dims("POINTS");
    if (have_points_) fail("second POINTS line");
    const auto n = header_int(t, 1, "count", 0, std::numeric_limits<int>::max(), kw);
    if (static_cast<std::uint64_t>(n) != point_count_) {
      fail("POINTS " + std::to_string(n) + " does not match DIMENSIONS " +
           std::to_string(block_.dims[0]) + " " + std::to_string(block_.dims[1]) + " " +
           std::to_string(block_.dims[2]) + " (" + std::to_string(point_count_) + " points)");
    }
    const ValueType type = type_token(t, 2, kw);
    const auto xyz = values(point_count_ * 3, type, "POINTS", true, true);
    block_.points.resize(point_count_);
    for (std::size_t n3 = 0; n3 < point_count_; ++n3) {
      block_.points[n3] = Vec3(xyz[3 * n3], xyz[3 * n3 + 1], xyz[3 * n3 + 2]);
    }
    have_points_ = true;
  } else {
    fail((is_keyword(t[0]) ? "keyword " + kw + " not expected"
                           : "unknown keyword (" + detail::describe_token(t[0]) + ")") +
         " in a " +
         (block_.kind == Kind::uniform       ? std::string("STRUCTURED_POINTS")
          : block_.kind == Kind::rectilinear ? std::string("RECTILINEAR_GRID")
                                             : std::string("STRUCTURED_GRID")) +
         " dataset");
  }
}

void Parser::field(const Tokens& t, bool point_data) {
  const auto arrays = header_int(t, 2, "number of arrays", 0, 1 << 20, "FIELD");
  for (std::int64_t a = 0; a < arrays; ++a) {
    const Tokens at = keyword_line();
    if (at.empty()) {
      fail("truncated: FIELD has " + std::to_string(arrays) + " arrays, the file ends after " +
           std::to_string(a));
    }
    if (lower(at[0]) == "null_array") continue;
    if (lower(at[0]) == "metadata") {
      skip_metadata();
      --a;
      continue;
    }
    const std::string name = decode_name(at[0]);
    const std::string label = "FIELD array " + std::to_string(a) + array_name_text(name);
    const auto comps = header_int(at, 1, "number of components", 1,
                                  static_cast<std::int64_t>(kMaxComponents), label);
    const auto tuples =
        header_int(at, 2, "number of tuples", 0, std::numeric_limits<int>::max(), label);
    const ValueType type = type_token(at, 3, label);
    const bool attribute = point_data && point_section_;
    if (attribute && static_cast<std::uint64_t>(tuples) != point_count_) {
      fail(label + " has " + std::to_string(tuples) + " tuples but POINT_DATA has " +
           std::to_string(point_count_) + " points");
    }
    const bool keep = attribute && (comps == 1 || comps == 3);
    const auto v = values(static_cast<std::uint64_t>(tuples) * static_cast<std::uint64_t>(comps),
                          type, label, keep, keep);
    if (keep && comps == 1) block_.scalars[name] = v;
    if (keep && comps == 3) offer_vectors(name, v, false);
  }
}

void Parser::attribute_line(const Tokens& t, const std::string& key) {
  const bool point = point_section_;
  const std::uint64_t n = section_count();
  const std::string name = t.size() > 1 ? decode_name(t[1]) : std::string();
  const std::string kw = upper(key);
  if (!is_keyword(kw)) {
    fail("unknown keyword (" + detail::describe_token(t[0]) + ") in " +
         (point ? "POINT_DATA" : "CELL_DATA"));
  }
  // Arrays are named by their place in the section (their names are the file's own text).
  const std::string label = kw + " array " + std::to_string(section_arrays_++) + " of " +
                            (point ? "POINT_DATA" : "CELL_DATA") + array_name_text(name);
  if (key == "scalars") {
    const ValueType type = type_token(t, 2, label);
    const std::int64_t comps =
        t.size() > 3 ? header_int(t, 3, "number of components", 1, 4, label) : 1;
    const Tokens lt = keyword_line();
    if (lt.empty() || lower(lt[0]) != "lookup_table") {
      fail("expected LOOKUP_TABLE after " + label);
    }
    const bool keep = point && comps == 1;
    auto v = values(n * static_cast<std::uint64_t>(comps), type, label, keep, keep);
    if (keep) block_.scalars[name] = std::move(v);
  } else if (key == "vectors" || key == "normals") {
    const ValueType type = type_token(t, 2, label);
    const bool keep = point && key == "vectors";
    const auto v = values(n * 3, type, label, keep, keep);
    if (keep) offer_vectors(name, v, true);
  } else if (key == "tensors" || key == "tensors6") {
    values(n * (key == "tensors" ? 9 : 6), type_token(t, 2, label), label, false, false);
  } else if (key == "texture_coordinates") {
    const auto dim = header_int(t, 2, "dimension", 1, 3, label);
    values(n * static_cast<std::uint64_t>(dim), type_token(t, 3, label), label, false, false);
  } else if (key == "global_ids" || key == "pedigree_ids") {
    values(n, type_token(t, 2, label), label, false, false);
  } else if (key == "color_scalars") {
    const auto comps = header_int(t, 2, "number of values", 1, 4, label);
    const ValueType type = binary_ ? *value_type("unsigned_char") : *value_type("float");
    values(n * static_cast<std::uint64_t>(comps), type, label, false, false);
  } else if (key == "lookup_table") {
    const auto size = header_int(t, 2, "size", 0, std::numeric_limits<int>::max(), label);
    const ValueType type = binary_ ? *value_type("unsigned_char") : *value_type("float");
    values(static_cast<std::uint64_t>(size) * 4, type, label, false, false);
  } else if (key == "field") {
    field(t, true);
  } else {
    fail("keyword " + kw + " not expected in " + std::string(point ? "POINT_DATA" : "CELL_DATA"));
  }
}

StructuredDataset Parser::parse() {
  // Line 1: the identification; line 2: the title (may be empty); line 3: ASCII or BINARY.
  const std::string_view first = raw_line();
  if (lower(first).rfind("# vtk datafile version", 0) != 0) {
    fail_at("line 1", "not a VTK legacy file (the first line is not '# vtk DataFile Version x.y')");
  }
  if (at_end()) fail_at("line 2", "truncated: the file ends after the first line");
  raw_line();
  const Tokens format = keyword_line();
  if (format.empty()) fail("truncated: no ASCII or BINARY line");
  const std::string f = lower(format[0]);
  if (f == "binary") {
    binary_ = true;
  } else if (f != "ascii") {
    fail("expected ASCII or BINARY, found " + keyword_or_kind(format[0]));
  }

  for (;;) {
    const Tokens t = keyword_line();
    if (t.empty()) break;
    const std::string key = lower(t[0]);
    if (key == "dataset") {
      dataset_line(t);
    } else if (key == "point_data" || key == "cell_data") {
      const std::string kw = upper(key);
      if (!have_dataset_) fail(kw + " before DATASET");
      require_dims(kw);
      const auto n = header_int(t, 1, "count", 0, std::numeric_limits<int>::max(), kw);
      in_section_ = true;
      section_arrays_ = 0;
      point_section_ = key == "point_data";
      if (point_section_) {
        if (have_point_data_) fail("second POINT_DATA section");
        have_point_data_ = true;
        if (static_cast<std::uint64_t>(n) != point_count_) {
          fail("POINT_DATA " + std::to_string(n) + " does not match DIMENSIONS " +
               std::to_string(block_.dims[0]) + " " + std::to_string(block_.dims[1]) + " " +
               std::to_string(block_.dims[2]) + " (" + std::to_string(point_count_) + " points)");
        }
      } else {
        cell_count_ = static_cast<std::uint64_t>(n);
      }
    } else if (double v = 0; parse_double(t[0], v)) {
      fail(
          "unexpected number where a keyword was expected (more values than the header "
          "declares?)");
    } else if (key == "metadata") {
      skip_metadata();
    } else if (key == "field" && !in_section_) {
      field(t, false);  // dataset-level field data (TIME, ...), skipped
    } else if (!have_dataset_) {
      fail(is_keyword(t[0])
               ? upper(t[0]) + " before DATASET"
               : "unexpected token before DATASET (" + detail::describe_token(t[0]) + ")");
    } else if (in_section_) {
      attribute_line(t, key);
    } else {
      geometry_line(t, key);
    }
  }

  keyword_place_ = "end of file";
  if (!have_dataset_) fail("no DATASET");
  if (!have_dims_) fail("no DIMENSIONS");
  if (block_.kind == Kind::rectilinear) {
    for (int a = 0; a < 3; ++a) {
      if (!have_coords_[a])
        fail("no " + std::string(1, static_cast<char>('X' + a)) + "_COORDINATES");
    }
  }
  if (block_.kind == Kind::curvilinear && !have_points_) fail("no POINTS");
  if (!options_.vectors.empty() && !have_vectors_) {
    fail("no point-data vectors named '" + options_.vectors + "'");
  }
  StructuredDataset dataset;
  dataset.blocks.push_back(std::move(block_));
  return dataset;
}

}  // namespace

StructuredDataset read_vtk_legacy(const std::string& path, const VtkReadOptions& options) {
  Parser parser(path, options);
  return parser.parse();
}

}  // namespace bubbles::io
