// The bubble and trace PolyData of io/vtk_xml.h: many bubble surfaces in one piece with their
// per-point values and normals, and corner paths, ribbons and tubes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "flow/recording.h"
#include "flow/simulation.h"
#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "io/vtk_xml.h"

namespace bubbles::io {
namespace {

void require_same_length(const char* fn, const std::string& what, std::size_t n, std::size_t time,
                         std::size_t speed, std::size_t rel) {
  if (time != n || speed != n || rel != n) {
    throw InvalidInput(std::string(fn) + ": " + what + " has " + std::to_string(n) +
                       " positions but " + std::to_string(time) + " times, " +
                       std::to_string(speed) + " speeds and " + std::to_string(rel) +
                       " relative volumes");
  }
}

}  // namespace

// ---- bubbles ----

namespace {
enum BubbleArray : std::size_t {
  kId,
  kParent,
  kErosions,
  kVolume,
  kRelativeVolume,
  kSpeed,
  kSurfaceVolume,
  kNormals,
  kArrays
};

template <class B>
BubbleValues values_of(const B& b, double surface_volume) {
  BubbleValues v;
  v.id = b.id;
  v.parent = b.parent;
  v.erosions = b.erosions;
  v.volume = b.volume;
  v.relative_volume = b.relative_volume();
  v.speed = b.speed;
  v.surface_volume = surface_volume;
  return v;
}
}  // namespace

BubbleValues bubble_values(const flow::Bubble& bubble, double surface_volume) {
  return values_of(bubble, surface_volume);
}

BubbleValues bubble_values(const flow::RecordedBubble& bubble, double surface_volume) {
  return values_of(bubble, surface_volume);
}

BubblePolyDataBuilder::BubblePolyDataBuilder() {
  data_.point_data.resize(kArrays);
  data_.point_data[kId] = integer_array("bubble_id", {});
  data_.point_data[kParent] = integer_array("parent_id", {});
  data_.point_data[kErosions] = integer_array("erosions", {}, 1, VtkType::int32);
  data_.point_data[kVolume] = real_array("volume", {});
  data_.point_data[kRelativeVolume] = real_array("relative_volume", {});
  data_.point_data[kSpeed] = real_array("speed", {});
  data_.point_data[kSurfaceVolume] = real_array("surface_volume", {});
  data_.point_data[kNormals] = real_array("Normals", {}, 3, VtkType::float32);
  data_.active_normals = "Normals";
}

void BubblePolyDataBuilder::set_point_arrays(const std::vector<std::string>& names,
                                             const std::string& active) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string what = "BubblePolyDataBuilder::set_point_arrays: array '" + names[k] + "'";
    if (names[k].empty()) throw InvalidInput("BubblePolyDataBuilder::set_point_arrays: empty name");
    for (std::size_t j = 0; j < kArrays; ++j)
      if (data_.point_data[j].name == names[k])
        throw InvalidInput(what + " has the name of a bubble array");
    for (std::size_t j = 0; j < k; ++j)
      if (names[j] == names[k]) throw InvalidInput(what + " is given twice");
  }
  if (!active.empty() && std::find(names.begin(), names.end(), active) == names.end())
    throw InvalidInput("BubblePolyDataBuilder::set_point_arrays: active scalars '" + active +
                       "' is not one of the arrays");
  clear();
  data_.point_data.resize(kArrays);
  for (const std::string& n : names) data_.point_data.push_back(real_array(n, {}));
  data_.active_scalars = active;
}

void BubblePolyDataBuilder::clear() {
  data_.points.clear();
  data_.triangles.clear();
  for (auto& a : data_.point_data) {
    a.reals.clear();
    a.integers.clear();
  }
  bubbles_ = 0;
}

void BubblePolyDataBuilder::reserve(std::size_t bubbles, std::size_t vertices,
                                    std::size_t triangles) {
  const std::size_t nv = bubbles * vertices;
  data_.points.reserve(nv);
  data_.triangles.reserve(bubbles * triangles);
  for (std::size_t k : {kId, kParent, kErosions}) data_.point_data[k].integers.reserve(nv);
  for (std::size_t k : {kVolume, kRelativeVolume, kSpeed, kSurfaceVolume})
    data_.point_data[k].reals.reserve(nv);
  data_.point_data[kNormals].reals.reserve(3 * nv);
  for (std::size_t k = kArrays; k < data_.point_data.size(); ++k)
    data_.point_data[k].reals.reserve(nv);
}

void BubblePolyDataBuilder::add(const geometry::SurfaceTopology& topology,
                                const std::vector<Vec3>& positions, const BubbleValues& values,
                                const std::vector<const double*>& point_values) {
  const geometry::TopologyLevel* level = nullptr;
  for (const auto& l : topology.levels) {
    if (static_cast<std::size_t>(l.n_vertices) == positions.size()) level = &l;
  }
  if (level == nullptr) {
    throw InvalidInput("BubblePolyDataBuilder::add: bubble " + std::to_string(values.id) + ": " +
                       std::to_string(positions.size()) +
                       " positions match no level of the depth-" + std::to_string(topology.depth) +
                       " topology");
  }
  add(level->triangles, positions, values, point_values);
}

void BubblePolyDataBuilder::add(const std::vector<Tri>& triangles,
                                const std::vector<Vec3>& positions, const BubbleValues& values,
                                const std::vector<const double*>& point_values) {
  const std::size_t extra = data_.point_data.size() - kArrays;
  if (point_values.size() != extra ||
      std::find(point_values.begin(), point_values.end(), nullptr) != point_values.end()) {
    throw InvalidInput("BubblePolyDataBuilder::add: bubble " + std::to_string(values.id) + ": " +
                       std::to_string(point_values.size()) + " point-array values given for " +
                       std::to_string(extra) + " point arrays (or a null one)");
  }
  for (const Tri& t : triangles) {
    for (int k : t) {
      if (k < 0 || static_cast<std::size_t>(k) >= positions.size()) {
        throw InvalidInput("BubblePolyDataBuilder::add: bubble " + std::to_string(values.id) +
                           ": a triangle names vertex " + std::to_string(k) + " of " +
                           std::to_string(positions.size()));
      }
    }
  }
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (!positions[v].allFinite()) {
      throw InvalidInput("BubblePolyDataBuilder::add: bubble " + std::to_string(values.id) +
                         ": position " + std::to_string(v) + " is not finite");
    }
  }
  const std::size_t first = data_.points.size();
  const int offset = static_cast<int>(first);
  data_.points.insert(data_.points.end(), positions.begin(), positions.end());
  for (const Tri& t : triangles) {
    data_.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  const std::size_t n = positions.size();
  const auto fill = [&](std::size_t k, std::int64_t value) {
    data_.point_data[k].integers.insert(data_.point_data[k].integers.end(), n, value);
  };
  fill(kId, values.id);
  fill(kParent, values.parent);
  fill(kErosions, values.erosions);
  auto& vol = data_.point_data[kVolume].reals;
  vol.insert(vol.end(), n, values.volume);
  auto& rel = data_.point_data[kRelativeVolume].reals;
  rel.insert(rel.end(), n, values.relative_volume);
  auto& speed = data_.point_data[kSpeed].reals;
  speed.insert(speed.end(), n, values.speed);
  auto& surface_volume = data_.point_data[kSurfaceVolume].reals;
  surface_volume.insert(surface_volume.end(), n, values.surface_volume);
  for (std::size_t k = 0; k < extra; ++k) {
    auto& a = data_.point_data[kArrays + k].reals;
    a.insert(a.end(), point_values[k], point_values[k] + n);
  }
  // Area-weighted normals: the sum of the (unnormalised) triangle normals at each vertex.
  auto& normals = data_.point_data[kNormals].reals;
  normals.resize(normals.size() + 3 * n, 0.0);
  double* nrm = normals.data() + 3 * first;
  for (const Tri& t : triangles) {
    const Vec3 c = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) nrm[3 * t[k] + j] += c[j];
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    double* p = nrm + 3 * v;
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double s = len > 0 ? 1.0 / len : 0.0;
    for (int j = 0; j < 3; ++j) p[j] *= s;
  }
  ++bubbles_;
}

// ---- traces ----

PolyData traces_poly_data(const std::vector<flow::TracePolyline>& lines) {
  PolyData d;
  std::vector<double> time, speed, rel;
  std::vector<std::int64_t> corner, cell_corner;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const auto& line = lines[l];
    require_same_length("traces_poly_data", "polyline " + std::to_string(l), line.positions.size(),
                        line.time.size(), line.speed.size(), line.relative_volume.size());
    std::vector<int> cell(line.positions.size());
    for (std::size_t k = 0; k < cell.size(); ++k) cell[k] = static_cast<int>(d.points.size() + k);
    d.points.insert(d.points.end(), line.positions.begin(), line.positions.end());
    time.insert(time.end(), line.time.begin(), line.time.end());
    speed.insert(speed.end(), line.speed.begin(), line.speed.end());
    rel.insert(rel.end(), line.relative_volume.begin(), line.relative_volume.end());
    corner.insert(corner.end(), line.positions.size(), line.corner);
    cell_corner.push_back(line.corner);
    d.lines.push_back(std::move(cell));
  }
  d.point_data.push_back(real_array("time", std::move(time)));
  d.point_data.push_back(real_array("speed", std::move(speed)));
  d.point_data.push_back(real_array("relative_volume", std::move(rel)));
  d.point_data.push_back(integer_array("corner", std::move(corner), 1, VtkType::int32));
  d.cell_data.push_back(integer_array("corner", std::move(cell_corner), 1, VtkType::int32));
  return d;
}

PolyData traces_poly_data(const flow::TraceMesh& mesh) {
  require_same_length("traces_poly_data", "the trace mesh", mesh.positions.size(), mesh.time.size(),
                      mesh.speed.size(), mesh.relative_volume.size());
  PolyData d;
  d.points = mesh.positions;
  d.triangles = mesh.triangles;
  d.point_data.push_back(real_array("time", mesh.time));
  d.point_data.push_back(real_array("speed", mesh.speed));
  d.point_data.push_back(real_array("relative_volume", mesh.relative_volume));
  return d;
}

namespace {
enum TraceArray : std::size_t {
  kTraceBubble,
  kTraceKind,
  kTime,
  kTraceSpeed,
  kTraceRelative,
  kCorner
};

const DataArray* piece_array(const PolyData& piece, const char* name, VtkType type) {
  for (const DataArray& a : piece.point_data)
    if (a.name == name && a.type == type && a.components == 1) return &a;
  return nullptr;
}
}  // namespace

TracesPolyDataBuilder::TracesPolyDataBuilder() {
  data_.point_data = {integer_array("bubble_id", {}),
                      integer_array("trace", {}, 1, VtkType::int32),
                      real_array("time", {}),
                      real_array("speed", {}),
                      real_array("relative_volume", {}),
                      integer_array("corner", {}, 1, VtkType::int32)};
  data_.active_scalars = "speed";
}

void TracesPolyDataBuilder::add(std::int64_t bubble, TraceKind kind, const PolyData& piece) {
  const std::size_t n = piece.points.size();
  const std::string what = "TracesPolyDataBuilder::add: bubble " + std::to_string(bubble) + ": ";
  const DataArray* values[3] = {piece_array(piece, "time", VtkType::float64),
                                piece_array(piece, "speed", VtkType::float64),
                                piece_array(piece, "relative_volume", VtkType::float64)};
  for (const DataArray* a : values) {
    if (a == nullptr || a->reals.size() != n)
      throw InvalidInput(what + "the piece needs Float64 time, speed and relative_volume with " +
                         std::to_string(n) + " values");
  }
  const DataArray* corner = piece_array(piece, "corner", VtkType::int32);
  if (corner != nullptr && corner->integers.size() != n)
    throw InvalidInput(what + "the piece's corner array has " +
                       std::to_string(corner->integers.size()) + " values for " +
                       std::to_string(n) + " points");
  const auto inside = [&](int k) { return k >= 0 && static_cast<std::size_t>(k) < n; };
  for (const auto& line : piece.lines)
    for (int k : line)
      if (!inside(k)) throw InvalidInput(what + "a line names point " + std::to_string(k));
  for (const Tri& t : piece.triangles)
    for (int k : t)
      if (!inside(k)) throw InvalidInput(what + "a triangle names point " + std::to_string(k));
  if (!piece.strips.empty()) throw InvalidInput(what + "trace pieces have no strips");

  const int first = static_cast<int>(data_.points.size());
  data_.points.insert(data_.points.end(), piece.points.begin(), piece.points.end());
  for (const auto& line : piece.lines) {
    data_.lines.emplace_back(line);
    for (int& k : data_.lines.back()) k += first;
  }
  for (const Tri& t : piece.triangles)
    data_.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
  auto& pd = data_.point_data;
  pd[kTraceBubble].integers.insert(pd[kTraceBubble].integers.end(), n, bubble);
  pd[kTraceKind].integers.insert(pd[kTraceKind].integers.end(), n, static_cast<int>(kind));
  for (std::size_t k = 0; k < 3; ++k) {
    auto& to = pd[kTime + k].reals;
    to.insert(to.end(), values[k]->reals.begin(), values[k]->reals.end());
  }
  auto& corners = pd[kCorner].integers;
  if (corner != nullptr)
    corners.insert(corners.end(), corner->integers.begin(), corner->integers.end());
  else
    corners.insert(corners.end(), n, -1);
}

}  // namespace bubbles::io
