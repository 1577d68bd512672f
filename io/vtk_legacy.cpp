// Reader of VTK legacy files (io/vtk_legacy.h): the keywords and value types of the format, the
// values of a data section (ASCII or BINARY) and the file's header and keyword dispatch. The
// dataset's sections are read in io/vtk_legacy_sections.cpp.
#include "io/vtk_legacy.h"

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
#include "io/message_text.h"
#include "io/vtk_legacy_parser.h"

namespace bubbles::io {
namespace vtk_legacy_detail {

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

namespace {

// A token where a keyword was expected: the keyword, or what kind of token it is.
std::string keyword_or_kind(std::string_view t) {
  return is_keyword(t) ? upper(t) : detail::describe_token(t);
}

}  // namespace

double VtkLegacyParser::binary_value(const char* p, const ValueType& type) const {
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

std::vector<double> VtkLegacyParser::values(std::uint64_t count, const ValueType& type,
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

StructuredDataset VtkLegacyParser::parse() {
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
  // Every 3-component point array was kept; the chosen one is `vectors`, not a second copy.
  if (have_vectors_) block_.vector_arrays.erase(block_.vectors_name);
  StructuredDataset dataset;
  dataset.blocks.push_back(std::move(block_));
  return dataset;
}

}  // namespace vtk_legacy_detail

StructuredDataset read_vtk_legacy(const std::string& path, const VtkReadOptions& options) {
  vtk_legacy_detail::VtkLegacyParser parser(path, options);
  return parser.parse();
}

}  // namespace bubbles::io
