#pragma once
// A field over several grid blocks (multi-block PLOT3D; docs/flow.md): each point is
// sampled in a block that holds it.
//
// Rule: a point is valid when any block holds it valid, and then the first such block in block
// order gives its velocity, so overlapping blocks (overset grids) give one answer whatever the
// hints, and a point blanked in one block (an overset hole, IBLANK = 0) takes its value from the
// next block that covers it. A point no block holds valid is `blanked` when some block holds it
// blanked; otherwise it is outside every block and its validity is that of the block it left:
// the block of its hint (the walk from the hinted cell finds the face it crossed) or, with no
// hint, the block whose bounding box is nearest (the first when several contain the point), so
// that a wall of that block makes it `inside_obstacle` (GridField::outside_validity). An
// interface between two blocks is not a wall (its speeds are those of the flow).
//
// Hints: hint = (block << 32) | (cell + 1), with the cell as the block's own hint (-1: none,
// e.g. a uniform block); -1 for no hint. Before the hinted block, the blocks ahead of it in
// order are tried when their bounding box holds the point (so that the first-block rule holds
// with hints too); boxes reject points far from a block at the cost of 6 comparisons.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flow/grid_field.h"

namespace bubbles::flow {

class MultiBlockField final : public VectorField {
 public:
  /// Throws InvalidInput when `blocks` is empty or holds a null pointer.
  explicit MultiBlockField(std::vector<std::unique_ptr<GridField>> blocks);

  void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
              std::int64_t* hints = nullptr) const override;
  /// The union of the blocks' bounds.
  Bounds bounds() const override { return bounds_; }
  std::string describe() const override;

  std::size_t block_count() const { return blocks_.size(); }
  const GridField& block(std::size_t b) const { return *blocks_[b]; }

  /// The hint of block `block` with the block's own hint `cell` (-1: none).
  static std::int64_t encode_hint(std::size_t block, std::int64_t cell);
  /// The block of a hint, or -1 for -1 (or any negative value).
  static std::int64_t hint_block(std::int64_t hint);
  /// The block's own hint in `hint` (-1: none).
  static std::int64_t hint_cell(std::int64_t hint);

 private:
  std::vector<std::unique_ptr<GridField>> blocks_;
  std::vector<Bounds> boxes_;  // each block's bounds, widened a little (location's own slack)
  Bounds bounds_;
};

}  // namespace bubbles::flow
