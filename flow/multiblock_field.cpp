#include "flow/multiblock_field.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

constexpr std::int64_t kCellBits = 32;
constexpr std::int64_t kCellMask = (std::int64_t{1} << kCellBits) - 1;

// Distance from p to the box (0 inside); NaN for a NaN point.
double box_distance(const Bounds& b, const Vec3& p) {
  return (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0).norm();
}

}  // namespace

MultiBlockField::MultiBlockField(std::vector<std::unique_ptr<GridField>> blocks)
    : blocks_(std::move(blocks)) {
  if (blocks_.empty()) throw InvalidInput("multi-block field: no blocks");
  if (blocks_.size() > static_cast<std::size_t>(std::int64_t{1} << 30))
    throw InvalidInput("multi-block field: " + std::to_string(blocks_.size()) +
                       " blocks are too many");
  bounds_.lo = Vec3::Constant(INFINITY);
  bounds_.hi = Vec3::Constant(-INFINITY);
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (!blocks_[b])
      throw InvalidInput("multi-block field: block " + std::to_string(b) + " is null");
    Bounds box = blocks_[b]->bounds();
    bounds_.lo = bounds_.lo.cwiseMin(box.lo);
    bounds_.hi = bounds_.hi.cwiseMax(box.hi);
    // Wider than the grids' own slack (about 1e-10 of a cell or of the extent), so the box never
    // rejects a point the block would hold.
    const double slack = 1e-8 * std::max((box.hi - box.lo).maxCoeff(), 1e-300);
    box.lo.array() -= slack;
    box.hi.array() += slack;
    boxes_.push_back(box);
  }
}

std::int64_t MultiBlockField::encode_hint(std::size_t block, std::int64_t cell) {
  return (static_cast<std::int64_t>(block) << kCellBits) | ((cell < 0 ? -1 : cell) + 1);
}

std::int64_t MultiBlockField::hint_block(std::int64_t hint) {
  return hint < 0 ? -1 : hint >> kCellBits;
}

std::int64_t MultiBlockField::hint_cell(std::int64_t hint) {
  return hint < 0 ? -1 : (hint & kCellMask) - 1;
}

void MultiBlockField::sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
                             std::int64_t* hints) const {
  const auto count = static_cast<std::int64_t>(blocks_.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    std::int64_t hb = hints ? hint_block(hints[i]) : -1;
    if (hb >= count) hb = -1;  // garbage: ignored
    const std::int64_t hc = hb >= 0 ? hint_cell(hints[i]) : -1;
    bool blanked = false, found = false;
    for (std::int64_t b = 0; b < count && !found; ++b) {
      if (!boxes_[static_cast<std::size_t>(b)].contains(p)) continue;  // also rejects NaN
      std::int64_t h = b == hb ? hc : -1;
      Validity s;
      blocks_[static_cast<std::size_t>(b)]->sample(&p, 1, &velocity[i], &s, &h);
      if (s == Validity::valid) {
        found = true;
        validity[i] = s;
        if (hints) hints[i] = encode_hint(static_cast<std::size_t>(b), h);
      } else if (s == Validity::blanked) {
        blanked = true;
      }
    }
    if (found) continue;
    velocity[i].setZero();
    if (blanked) {
      validity[i] = Validity::blanked;
      continue;
    }
    // Outside every block: the block it left decides whether through a wall.
    std::int64_t from = hb;
    if (from < 0) {
      double nearest = INFINITY;
      for (std::int64_t b = 0; b < count; ++b) {
        const double d = box_distance(boxes_[static_cast<std::size_t>(b)], p);
        if (d < nearest) {
          nearest = d;
          from = b;
        }
      }
    }
    validity[i] = from < 0 ? Validity::outside_domain
                           : blocks_[static_cast<std::size_t>(from)]->outside_validity(
                                 p, from == hb ? hc : -1);
  }
}

std::string MultiBlockField::describe() const {
  std::string s = "multi-block field of " + std::to_string(blocks_.size()) + " blocks";
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    s += "; [" + std::to_string(b) + "] " + blocks_[b]->describe();
  return s;
}

}  // namespace bubbles::flow
