// The pieces of a VTK XML dataset (io/vtk_xml_reader_file.h): each piece's geometry and point
// data, and their assembly into the whole extent.
#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "io/vtk_xml_reader_file.h"

namespace bubbles::io::vtk_xml_detail {
namespace {

constexpr std::int64_t kMaxComponents = 1 << 16;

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

}  // namespace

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
  // The chosen array is `vectors`; every other 3-component array is a point array of its own
  // (its magnitude can colour, flow/point_arrays.h).
  for (const auto& c : three) {
    const auto xyz = values(*c.array, 3 * n, c.label, true);
    std::vector<Vec3>& to = &c == chosen ? block.vectors : block.vector_arrays[c.name];
    to.resize(n);
    for (std::size_t p = 0; p < n; ++p) to[p] = Vec3(xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]);
    if (&c == chosen) block.vectors_name = c.name;
  }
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
  for (const auto& [name, v] : first.vector_arrays) out.vector_arrays[name].assign(n, Vec3::Zero());
  if (kind == Kind::curvilinear) out.points.assign(n, Vec3::Zero());
  // Pieces that carry per-point data must cover every point; their data is in memory already, so
  // checking the sum first bounds what is allocated here by what the file held.
  const bool per_point =
      !first.vectors.empty() || !first.scalars.empty() || !first.vector_arrays.empty() ||
      kind == Kind::curvilinear;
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
                b.scalars.size() == first.scalars.size() &&
                b.vector_arrays.size() == first.vector_arrays.size();
    for (const auto& s : first.scalars) same = same && b.scalars.count(s.first) == 1;
    for (const auto& s : first.vector_arrays) same = same && b.vector_arrays.count(s.first) == 1;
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
          for (const auto& [name, v] : b.vector_arrays) out.vector_arrays[name][to] = v[from];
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

}  // namespace bubbles::io::vtk_xml_detail
