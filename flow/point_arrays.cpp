#include "flow/point_arrays.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "flow/multiblock_field.h"
#include "flow/parallel_advance.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"

namespace bubbles::flow {

bool locate_weights(const GridField& grid, const Vec3& p, GridWeights& out, std::int64_t hint) {
  // The grid's own locate(), as its sample() calls it (docs/flow.md: one cell location).
  CellLocation loc;
  bool found = false;
  if (const auto* u = dynamic_cast<const UniformGridField*>(&grid)) {
    found = u->locate(p, loc);
  } else if (const auto* r = dynamic_cast<const RectilinearGridField*>(&grid)) {
    found = r->locate(p, loc, hint);
  } else if (const auto* c = dynamic_cast<const CurvilinearGridField*>(&grid)) {
    found = c->locate(p, loc, hint);
  } else {
    throw InvalidInput("locate_weights: unknown grid type (" + grid.describe() + ")");
  }
  if (!found) return false;
  out.cell = loc.cell;
  const GridDims& d = grid.dims();
  const std::size_t ni = static_cast<std::size_t>(d[0]);
  const std::size_t nij = ni * static_cast<std::size_t>(d[1]);
  const std::size_t base = static_cast<std::size_t>(loc.cell[0]) +
                           ni * static_cast<std::size_t>(loc.cell[1]) +
                           nij * static_cast<std::size_t>(loc.cell[2]);
  const std::vector<int>& iblank = grid.iblank();
  for (std::size_t c = 0; c < 8; ++c) {
    const auto& b = geometry::kUnitCubeCorners[c];
    out.points[c] = base + static_cast<std::size_t>(b[0]) + ni * static_cast<std::size_t>(b[1]) +
                    nij * static_cast<std::size_t>(b[2]);
    if (!iblank.empty() && iblank[out.points[c]] == 0) return false;  // as interpolate(): blanked
  }
  out.weights = geometry::trilinear_weights(loc.uvw.x(), loc.uvw.y(), loc.uvw.z());
  return true;
}

PointArrays::PointArrays(std::shared_ptr<const VectorField> field) : field_(std::move(field)) {
  if (!field_) throw InvalidInput("PointArrays: no field");
  if (const auto* g = dynamic_cast<const GridField*>(field_.get())) {
    blocks_.push_back(g);
  } else if (const auto* m = dynamic_cast<const MultiBlockField*>(field_.get())) {
    for (std::size_t b = 0; b < m->block_count(); ++b) blocks_.push_back(&m->block(b));
  } else {
    throw InvalidInput("PointArrays: the field has no grid points to carry arrays (" +
                       field_->describe() + ")");
  }
  for (const GridField* g : blocks_) {
    if (!dynamic_cast<const UniformGridField*>(g) && !dynamic_cast<const RectilinearGridField*>(g) &&
        !dynamic_cast<const CurvilinearGridField*>(g))
      throw InvalidInput("PointArrays: unknown grid type (" + g->describe() + ")");
    // As MultiBlockField's boxes: wider than the grids' own slack, so a box never rejects a
    // point its block would hold.
    Bounds box = g->bounds();
    const double slack = 1e-8 * std::max((box.hi - box.lo).maxCoeff(), 1e-300);
    box.lo.array() -= slack;
    box.hi.array() += slack;
    boxes_.push_back(box);
  }
}

void PointArrays::add(const std::string& name, std::vector<std::vector<double>> values) {
  if (name.empty()) throw InvalidInput("PointArrays::add: an array needs a name");
  if (find(name) != size())
    throw InvalidInput("PointArrays::add: array '" + name + "' is present already");
  if (values.size() != blocks_.size())
    throw InvalidInput("PointArrays::add: array '" + name + "' has " +
                       std::to_string(values.size()) + " blocks, the field " +
                       std::to_string(blocks_.size()));
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (values[b].size() != blocks_[b]->point_count())
      throw InvalidInput("PointArrays::add: array '" + name + "' has " +
                         std::to_string(values[b].size()) + " values in block " +
                         std::to_string(b) + ", which has " +
                         std::to_string(blocks_[b]->point_count()) + " points");
  }
  names_.push_back(name);
  values_.push_back(std::move(values));
}

std::size_t PointArrays::find(const std::string& name) const {
  return static_cast<std::size_t>(std::find(names_.begin(), names_.end(), name) - names_.begin());
}

std::string PointArrays::names_text() const {
  if (names_.empty()) return "none";
  std::string out;
  for (const std::string& n : names_) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool PointArrays::locate(const Vec3& p, GridWeights& out, std::int64_t* hints) const {
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (blocks_.size() > 1 && !boxes_[b].contains(p)) continue;  // also rejects NaN
    const std::int64_t hint = hints ? hints[b] : -1;
    if (locate_weights(*blocks_[b], p, out, hint)) {
      out.block = b;
      if (hints) hints[b] = blocks_[b]->cell_index(out.cell);
      return true;
    }
  }
  return false;
}

void PointArrays::check(const std::vector<std::size_t>& arrays) const {
  for (const std::size_t a : arrays) {
    if (a >= size())
      throw InvalidInput("PointArrays::sample: array index " + std::to_string(a) + " of " +
                         std::to_string(size()));
  }
}

void PointArrays::sample_into(const std::vector<std::size_t>& arrays, const Vec3* points,
                              std::size_t n, double* const* out) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::int64_t> hints(blocks_.size(), -1);
  GridWeights w;
  for (std::size_t i = 0; i < n; ++i) {
    if (!locate(points[i], w, hints.data())) {
      for (std::size_t k = 0; k < arrays.size(); ++k) out[k][i] = nan;
      continue;
    }
    for (std::size_t k = 0; k < arrays.size(); ++k) {
      // The weights and order of GridField::interpolate (flow/grid_field.cpp).
      const std::vector<double>& src = values_[arrays[k]][w.block];
      double sum = 0;
      for (std::size_t c = 0; c < 8; ++c) sum += w.weights[c] * src[w.points[c]];
      out[k][i] = sum;
    }
  }
}

void PointArrays::sample(const std::vector<std::size_t>& arrays, const Vec3* points,
                         std::size_t n, std::vector<std::vector<double>>& values) const {
  check(arrays);
  values.resize(arrays.size());
  std::vector<double*> out;
  for (auto& v : values) {
    v.resize(n);
    out.push_back(v.data());
  }
  sample_into(arrays, points, n, out.data());
}

void PointArrays::sample_surfaces(const std::vector<std::size_t>& arrays,
                                  const std::vector<const std::vector<Vec3>*>& surfaces,
                                  std::vector<std::vector<double>>& values, int threads) const {
  check(arrays);
  std::vector<std::size_t> offset(surfaces.size() + 1, 0);
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    if (surfaces[s] == nullptr)
      throw InvalidInput("PointArrays::sample_surfaces: surface " + std::to_string(s) +
                         " is null");
    offset[s + 1] = offset[s] + surfaces[s]->size();
  }
  values.resize(arrays.size());
  for (auto& v : values) v.resize(offset.back());
  auto run = [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<double*> out(arrays.size());
    for (std::size_t s = r.begin(); s < r.end(); ++s) {
      for (std::size_t k = 0; k < arrays.size(); ++k) out[k] = values[k].data() + offset[s];
      sample_into(arrays, surfaces[s]->data(), surfaces[s]->size(), out.data());
    }
  };
  const int n = ThreadCount{threads}.resolve();
  if (n <= 1 || surfaces.size() < 2) {
    run(tbb::blocked_range<std::size_t>(0, surfaces.size()));
    return;
  }
  tbb::task_arena arena(n);
  arena.execute(
      [&] { tbb::parallel_for(tbb::blocked_range<std::size_t>(0, surfaces.size()), run); });
}

std::vector<double> PointArrays::sample(std::size_t array, const std::vector<Vec3>& points) const {
  std::vector<std::vector<double>> v;
  sample({array}, points.data(), points.size(), v);
  return std::move(v[0]);
}

}  // namespace bubbles::flow
