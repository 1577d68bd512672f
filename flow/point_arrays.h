#pragma once
// A gridded dataset's own point arrays (pressure, density, energy, a vector's magnitude; see
// docs/flow.md, "Point arrays"), given at the grid points of a field's blocks and interpolated
// anywhere with the field's own point location and trilinear weights: a value at a surface vertex
// comes from the same block, the same cell and the same weights, in the same corner order, as the
// velocity there (flow/grid_field.h), so an array that is affine in space is reproduced exactly (to
// rounding) on uniform, rectilinear and curvilinear grids alike.
//
// Where the field has no valid data (outside every block, or in a cell with a blanked corner and
// no later block holding the point) the value is NaN, never a silent zero. For a multi-block field
// the block is chosen by flow/multiblock_field.h's rule: the first block, in block order, that
// holds the point in a cell with no blanked corner.
//
// The viewer, the series writer and the bindings all sample through PointArrays::sample(); io/
// builds one from what the readers keep (io/point_arrays.h).
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "flow/field.h"
#include "flow/grid_field.h"

namespace bubbles::flow {

/// Where a point is interpolated in a gridded field: its block (0 for a single grid), its cell, the point
/// indices of its cell's 8 corners in that block (VTK corner order, geometry::kUnitCubeCorners)
/// and their trilinear weights (geometry::trilinear_weights of the cell coordinates).
struct GridWeights {
  std::size_t block = 0;
  std::array<int, 3> cell{0, 0, 0};  ///< the cell (i, j, k) in its block
  std::array<std::size_t, 8> points{};
  std::array<double, 8> weights{};
};

/// Locates `p` in one grid as its sample() does (the grid's own locate(); `hint` as there, -1 for
/// none). False when no cell holds `p` or a corner of its cell is blanked (iblank 0), i.e. where
/// sample() would not give Validity::valid. Thread-safe.
bool locate_weights(const GridField& grid, const Vec3& p, GridWeights& out,
                    std::int64_t hint = -1);

/// Named scalar arrays over the grid points of a gridded field (a GridField or a
/// MultiBlockField). Immutable once built; every const member is thread-safe.
class PointArrays {
 public:
  /// Arrays over the blocks of `field`: a GridField is one block, a MultiBlockField its blocks in
  /// order. Throws InvalidInput for a null field or a field without grid points (an analytic or
  /// panel-flow field), naming the field.
  explicit PointArrays(std::shared_ptr<const VectorField> field);

  /// Adds the array `name`: values[b][p] is its value at point p of block b (NaN allowed: no
  /// value there). Throws InvalidInput when the name is empty or present already, or the number
  /// of blocks or of a block's values does not match the field.
  void add(const std::string& name, std::vector<std::vector<double>> values);

  std::size_t size() const { return names_.size(); }
  /// The arrays' names in the order added.
  const std::vector<std::string>& names() const { return names_; }
  /// The index of the array `name`, or size() when there is none.
  std::size_t find(const std::string& name) const;
  /// The names joined by ", ", or "none", for messages.
  std::string names_text() const;
  /// Array `array`'s values at the points of block `block` (no range check).
  const std::vector<double>& values(std::size_t array, std::size_t block) const {
    return values_[array][block];
  }
  const VectorField& field() const { return *field_; }
  std::size_t block_count() const { return blocks_.size(); }

  /// Where `p` is interpolated: the first block (in order) where locate_weights() succeeds; false
  /// where the field has no valid data. `hints`, when not null, holds block_count() cell hints
  /// (initialise to -1) that are read and updated; a run of nearby points (a surface's vertices)
  /// then locates in O(1) on curvilinear blocks too. The answer does not depend on the hints.
  bool locate(const Vec3& p, GridWeights& out, std::int64_t* hints = nullptr) const;

  /// The arrays `arrays` (indices) at `n` points: values[k][i] is array arrays[k] at points[i],
  /// NaN where the field has no valid data; `values` is resized to arrays.size() vectors of n.
  /// Each point is located once for all arrays. Throws InvalidInput for an index out of range.
  void sample(const std::vector<std::size_t>& arrays, const Vec3* points, std::size_t n,
              std::vector<std::vector<double>>& values) const;
  /// One array at `points` (as sample() above).
  std::vector<double> sample(std::size_t array, const std::vector<Vec3>& points) const;
  /// The arrays `arrays` at the vertices of many surfaces (`surfaces`: their positions, none
  /// null): values[k] holds array arrays[k] at every vertex, surface after surface (surface s's
  /// vertices after surface s-1's), the values sample() gives. The surfaces are sampled in
  /// parallel on up to `threads` threads (0: all cores, as flow::ThreadCount), with a result
  /// independent of the thread count. Throws as sample().
  void sample_surfaces(const std::vector<std::size_t>& arrays,
                       const std::vector<const std::vector<Vec3>*>& surfaces,
                       std::vector<std::vector<double>>& values, int threads = 0) const;

 private:
  void check(const std::vector<std::size_t>& arrays) const;
  // The arrays at n points into out[k][0..n), with one running hint per block.
  void sample_into(const std::vector<std::size_t>& arrays, const Vec3* points, std::size_t n,
                   double* const* out) const;

  std::shared_ptr<const VectorField> field_;
  std::vector<const GridField*> blocks_;
  std::vector<Bounds> boxes_;  // each block's bounds, widened by its location slack
  std::vector<std::string> names_;
  std::vector<std::vector<std::vector<double>>> values_;  // [array][block][point]
};

}  // namespace bubbles::flow
