// The sections of a VTK legacy dataset (io/vtk_legacy_parser.h): the DATASET line, the geometry
// of each structured type, FIELD data and the point- and cell-data attributes.
#include <cctype>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "io/message_text.h"
#include "io/vtk_legacy_parser.h"

namespace bubbles::io::vtk_legacy_detail {
namespace {

constexpr std::uint64_t kMaxPoints = std::numeric_limits<int>::max();
constexpr std::uint64_t kMaxComponents = 1u << 16;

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

}  // namespace

void VtkLegacyParser::offer_vectors(const std::string& name, const std::vector<double>& xyz,
                                    bool keyword) {
  // Each one is a point array (its magnitude can colour, flow/point_arrays.h); parse() drops the
  // copy of the one chosen as `vectors`.
  std::vector<Vec3>& kept = block_.vector_arrays[name];
  kept.resize(xyz.size() / 3);
  for (std::size_t n = 0; n < kept.size(); ++n)
    kept[n] = Vec3(xyz[3 * n], xyz[3 * n + 1], xyz[3 * n + 2]);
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

void VtkLegacyParser::skip_metadata() {
  // METADATA (VTK 5.1): INFORMATION and COMPONENT_NAMES lines up to an empty line.
  while (!at_end()) {
    const std::string_view line = raw_line();
    if (split(line).empty()) return;
  }
}

void VtkLegacyParser::dataset_line(const Tokens& t) {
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

void VtkLegacyParser::geometry_line(const Tokens& t, const std::string& key) {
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

void VtkLegacyParser::field(const Tokens& t, bool point_data) {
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

void VtkLegacyParser::attribute_line(const Tokens& t, const std::string& key) {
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

}  // namespace bubbles::io::vtk_legacy_detail
