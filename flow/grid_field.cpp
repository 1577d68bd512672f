#include "flow/grid_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

// Slack in cell coordinates: points this close outside a cell still belong to it, so points on
// the grid's boundary and faces shared by two cells are never lost to rounding.
constexpr double kCellSlack = 1e-10;

std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// The point-index offsets of a cell's 8 corners from its lowest point (i, j, k), in VTK corner
// order, for a grid of ni points along i and nij in a k layer.
std::array<std::size_t, 8> corner_offsets(std::size_t ni, std::size_t nij) {
  std::array<std::size_t, 8> offset{};
  for (std::size_t c = 0; c < 8; ++c) {
    const auto& b = geometry::kUnitCubeCorners[c];
    offset[c] = static_cast<std::size_t>(b[0]) + ni * static_cast<std::size_t>(b[1]) +
                nij * static_cast<std::size_t>(b[2]);
  }
  return offset;
}

Vec3 clamp01(const Vec3& uvw) {
  return uvw.cwiseMax(0.0).cwiseMin(1.0);
}

bool inside_cell(const Vec3& uvw) {
  return (uvw.array() >= -kCellSlack).all() && (uvw.array() <= 1 + kCellSlack).all();
}

}  // namespace

// ---- GridField ---------------------------------------------------------------------------------

GridField::GridField(const char* what, GridDims dims, std::vector<Vec3> vectors,
                     std::vector<int> iblank, const WallOptions& walls)
    : dims_(dims), vectors_(std::move(vectors)), iblank_(std::move(iblank)), wall_options_(walls) {
  for (int a = 0; a < 3; ++a)
    if (dims_[static_cast<std::size_t>(a)] < 2)
      throw InvalidInput(std::string(what) + ": dims " + dims_text() +
                         " must be at least 2 along every axis (a cell needs 8 points)");
  const std::size_t count = static_cast<std::size_t>(dims_[0]) *
                            static_cast<std::size_t>(dims_[1]) * static_cast<std::size_t>(dims_[2]);
  if (count > static_cast<std::size_t>(std::numeric_limits<std::uint32_t>::max()))
    throw InvalidInput(std::string(what) + ": dims " + dims_text() + " are too large");
  if (vectors_.size() != count)
    throw InvalidInput(std::string(what) + ": " + std::to_string(vectors_.size()) +
                       " vectors for dims " + dims_text() + ", expected " + std::to_string(count));
  if (!iblank_.empty() && iblank_.size() != count)
    throw InvalidInput(std::string(what) + ": " + std::to_string(iblank_.size()) +
                       " iblank values for dims " + dims_text() + ", expected " +
                       std::to_string(count) + " (or none)");
  for (std::size_t i = 0; i < count; ++i) {
    if (!iblank_.empty() && iblank_[i] == 0) continue;  // blanked data may be NaN
    if (!finite(vectors_[i]))
      throw InvalidInput(std::string(what) + ": vector " + std::to_string(i) + " is " +
                         vec_text(vectors_[i]) + ", not finite, at a point that is not blanked");
  }
  // No blanked point at all: drop the array so interpolation skips the check.
  if (std::none_of(iblank_.begin(), iblank_.end(), [](int b) { return b == 0; })) iblank_.clear();
  classify_walls(what);  // flow/grid_walls.cpp
}

std::int64_t GridField::cell_count() const {
  return static_cast<std::int64_t>(dims_[0] - 1) * (dims_[1] - 1) * (dims_[2] - 1);
}

std::int64_t GridField::cell_index(const std::array<int, 3>& c) const {
  return c[0] + static_cast<std::int64_t>(dims_[0] - 1) *
                    (c[1] + static_cast<std::int64_t>(dims_[1] - 1) * c[2]);
}

std::array<int, 3> GridField::cell_from_index(std::int64_t index) const {
  const std::int64_t ci = dims_[0] - 1, cj = dims_[1] - 1;
  return {static_cast<int>(index % ci), static_cast<int>((index / ci) % cj),
          static_cast<int>(index / (ci * cj))};
}

std::string GridField::dims_text() const {
  return std::to_string(dims_[0]) + "x" + std::to_string(dims_[1]) + "x" + std::to_string(dims_[2]);
}

Validity GridField::interpolate(const CellLocation& loc, Vec3& v) const {
  const std::size_t ni = static_cast<std::size_t>(dims_[0]);
  const std::size_t nij = ni * static_cast<std::size_t>(dims_[1]);
  const std::size_t base = static_cast<std::size_t>(loc.cell[0]) +
                           ni * static_cast<std::size_t>(loc.cell[1]) +
                           nij * static_cast<std::size_t>(loc.cell[2]);
  const std::array<std::size_t, 8> offset = corner_offsets(ni, nij);
  if (!iblank_.empty()) {
    for (std::size_t c : offset) {
      if (iblank_[base + c] == 0) {
        v.setZero();
        return Validity::blanked;
      }
    }
  }
  // The weights and corner order of geometry::trilinear, which maps loc.uvw to the point.
  const auto w = geometry::trilinear_weights(loc.uvw.x(), loc.uvw.y(), loc.uvw.z());
  Vec3 sum = Vec3::Zero();
  for (std::size_t c = 0; c < 8; ++c) sum += w[c] * vectors_[base + offset[c]];
  v = sum;
  return Validity::valid;
}

// ---- UniformGridField --------------------------------------------------------------------------

UniformGridField::UniformGridField(GridDims dims, const Vec3& origin, const Vec3& spacing,
                                   std::vector<Vec3> vectors, std::vector<int> iblank,
                                   const WallOptions& walls)
    : GridField("uniform grid field", dims, std::move(vectors), std::move(iblank), walls),
      origin_(origin),
      spacing_(spacing) {
  if (!finite(origin_))
    throw InvalidInput("uniform grid field: origin " + vec_text(origin_) + " is not finite");
  if (!finite(spacing_) || (spacing_.array() == 0).any())
    throw InvalidInput("uniform grid field: spacing " + vec_text(spacing_) +
                       " must be finite and non-zero");
  const Vec3 far = origin_ + Vec3((dims_[0] - 1) * spacing_.x(), (dims_[1] - 1) * spacing_.y(),
                                  (dims_[2] - 1) * spacing_.z());
  bounds_.lo = origin_.cwiseMin(far);
  bounds_.hi = origin_.cwiseMax(far);
}

bool UniformGridField::locate(const Vec3& p, CellLocation& loc) const {
  for (int a = 0; a < 3; ++a) {
    const double t = (p[a] - origin_[a]) / spacing_[a];
    const int last = dims_[static_cast<std::size_t>(a)] - 1;
    if (!(t >= -kCellSlack && t <= last + kCellSlack)) return false;  // also rejects NaN
    const int c = std::clamp(static_cast<int>(std::floor(t)), 0, last - 1);
    loc.cell[static_cast<std::size_t>(a)] = c;
    loc.uvw[a] = std::clamp(t - c, 0.0, 1.0);
  }
  return true;
}

void UniformGridField::sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
                              std::int64_t* /*hints*/) const {
  // The hot path of advection (docs/performance.md): locate() and interpolate() fused into one
  // loop, with their arithmetic unchanged to the bit, but without per-axis loops, floor() calls
  // (truncation is floor here: t >= -kCellSlack, and c is clamped to 0 from below anyway) and
  // the CellLocation round trip. O(1) location: hints are neither read nor written.
  const double ox = origin_.x(), oy = origin_.y(), oz = origin_.z();
  const double sx = spacing_.x(), sy = spacing_.y(), sz = spacing_.z();
  const int lx = dims_[0] - 1, ly = dims_[1] - 1, lz = dims_[2] - 1;
  const double hx = lx + kCellSlack, hy = ly + kCellSlack, hz = lz + kCellSlack;
  const std::size_t ni = static_cast<std::size_t>(dims_[0]);
  const std::size_t nij = ni * static_cast<std::size_t>(dims_[1]);
  const std::array<std::size_t, 8> offset = corner_offsets(ni, nij);
  const Vec3* vec = vectors_.data();
  const int* blank = iblank_.empty() ? nullptr : iblank_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    const double tx = (p.x() - ox) / sx, ty = (p.y() - oy) / sy, tz = (p.z() - oz) / sz;
    // One branch for the six tests (bitwise &, not &&); also rejects NaN.
    const bool inside = (tx >= -kCellSlack) & (tx <= hx) & (ty >= -kCellSlack) & (ty <= hy) &
                        (tz >= -kCellSlack) & (tz <= hz);
    if (!inside) {
      velocity[i].setZero();
      validity[i] = has_walls() ? outside_validity(p, -1) : Validity::outside_domain;
      continue;
    }
    const int cx = std::min(static_cast<int>(tx), lx - 1);
    const int cy = std::min(static_cast<int>(ty), ly - 1);
    const int cz = std::min(static_cast<int>(tz), lz - 1);
    const std::size_t base = static_cast<std::size_t>(cx) + ni * static_cast<std::size_t>(cy) +
                             nij * static_cast<std::size_t>(cz);
    if (blank) {
      bool blanked = false;
      for (std::size_t c : offset) blanked |= blank[base + c] == 0;
      if (blanked) {
        velocity[i].setZero();
        validity[i] = Validity::blanked;
        continue;
      }
    }
    // std::clamp(t - c, 0, 1) as min/max without branches (the same values: t is not NaN here).
    const double u = std::max(0.0, std::min(tx - cx, 1.0)),
                 v = std::max(0.0, std::min(ty - cy, 1.0)),
                 w = std::max(0.0, std::min(tz - cz, 1.0));
    // The weights and the blend of interpolate(), term by term in the same order.
    const std::array<double, 8> wt = geometry::trilinear_weights(u, v, w);
    double rx = 0, ry = 0, rz = 0;
    for (std::size_t c = 0; c < 8; ++c) {
      const Vec3& q = vec[base + offset[c]];
      rx += wt[c] * q.x();
      ry += wt[c] * q.y();
      rz += wt[c] * q.z();
    }
    velocity[i] = Vec3(rx, ry, rz);
    validity[i] = Validity::valid;
  }
}

std::string UniformGridField::describe() const {
  return "uniform grid field " + dims_text() + ", origin " + vec_text(origin_) + ", spacing " +
         vec_text(spacing_) + (iblank_.empty() ? "" : ", with blanked points") + walls_text();
}

// ---- RectilinearGridField ----------------------------------------------------------------------

namespace {

GridDims dims_of(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& z) {
  return {static_cast<int>(x.size()), static_cast<int>(y.size()), static_cast<int>(z.size())};
}

}  // namespace

RectilinearGridField::RectilinearGridField(std::vector<double> x, std::vector<double> y,
                                           std::vector<double> z, std::vector<Vec3> vectors,
                                           std::vector<int> iblank, const WallOptions& walls)
    : GridField("rectilinear grid field", dims_of(x, y, z), std::move(vectors), std::move(iblank),
                walls),
      coords_{std::move(x), std::move(y), std::move(z)} {
  static const char* kAxis[3] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& c = coords_[a];
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!std::isfinite(c[i]))
        throw InvalidInput(std::string("rectilinear grid field: ") + kAxis[a] + " coordinate " +
                           std::to_string(i) + " is not finite");
      if (i > 0 && !(c[i] > c[i - 1]))
        throw InvalidInput(std::string("rectilinear grid field: ") + kAxis[a] +
                           " coordinates must be strictly increasing, but value " +
                           std::to_string(i) + " (" + std::to_string(c[i]) +
                           ") does not exceed value " + std::to_string(i - 1) + " (" +
                           std::to_string(c[i - 1]) + ")");
    }
    bounds_.lo[static_cast<int>(a)] = c.front();
    bounds_.hi[static_cast<int>(a)] = c.back();
  }
}

bool RectilinearGridField::locate(const Vec3& p, CellLocation& loc, std::int64_t hint) const {
  const bool use_hint = hint >= 0 && hint < cell_count();
  const std::array<int, 3> hinted = use_hint ? cell_from_index(hint) : std::array<int, 3>{};
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& c = coords_[a];
    const double x = p[static_cast<int>(a)];
    const int last = static_cast<int>(c.size()) - 1;
    const double lo_slack = kCellSlack * (c[1] - c[0]);
    const double hi_slack = kCellSlack * (c.back() - c[c.size() - 2]);
    if (!(x >= c.front() - lo_slack && x <= c.back() + hi_slack)) return false;
    int i;
    const auto h = static_cast<std::size_t>(hinted[a]);
    if (use_hint && x >= c[h] && x <= c[h + 1]) {
      i = hinted[a];  // a point that moved a little is usually still in its cell
    } else {
      i = static_cast<int>(std::upper_bound(c.begin(), c.end(), x) - c.begin()) - 1;
      i = std::clamp(i, 0, last - 1);
    }
    const auto s = static_cast<std::size_t>(i);
    loc.cell[a] = i;
    loc.uvw[static_cast<int>(a)] = std::clamp((x - c[s]) / (c[s + 1] - c[s]), 0.0, 1.0);
  }
  return true;
}

void RectilinearGridField::sample(const Vec3* points, std::size_t n, Vec3* velocity,
                                  Validity* validity, std::int64_t* hints) const {
  sample_located(
      [this](const Vec3& p, CellLocation& loc, std::int64_t hint) { return locate(p, loc, hint); },
      points, n, velocity, validity, hints);
}

std::string RectilinearGridField::describe() const {
  return "rectilinear grid field " + dims_text() + ", bounds " + vec_text(bounds_.lo) + " to " +
         vec_text(bounds_.hi) + (iblank_.empty() ? "" : ", with blanked points") + walls_text();
}

// ---- CurvilinearGridField ----------------------------------------------------------------------

CurvilinearGridField::CurvilinearGridField(GridDims dims, std::vector<Vec3> points,
                                           std::vector<Vec3> vectors, std::vector<int> iblank,
                                           const WallOptions& walls)
    : GridField("curvilinear grid field", dims, std::move(vectors), std::move(iblank), walls),
      points_(std::move(points)) {
  if (points_.size() != vectors_.size())
    throw InvalidInput("curvilinear grid field: " + std::to_string(points_.size()) +
                       " points for dims " + dims_text() + ", expected " +
                       std::to_string(vectors_.size()));
  bounds_.lo = Vec3::Constant(INFINITY);
  bounds_.hi = Vec3::Constant(-INFINITY);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!finite(points_[i]))
      throw InvalidInput("curvilinear grid field: point " + std::to_string(i) + " is " +
                         vec_text(points_[i]) + ", not finite");
    bounds_.lo = bounds_.lo.cwiseMin(points_[i]);
    bounds_.hi = bounds_.hi.cwiseMax(points_[i]);
  }
  const Vec3 extent = bounds_.hi - bounds_.lo;
  tolerance_ = 1e-10 * std::max(extent.maxCoeff(), 1e-300);

  // Per-cell bounding boxes.
  const std::int64_t cells = cell_count();
  cell_lo_.resize(static_cast<std::size_t>(cells));
  cell_hi_.resize(static_cast<std::size_t>(cells));
  for (int k = 0; k + 1 < dims_[2]; ++k)
    for (int j = 0; j + 1 < dims_[1]; ++j)
      for (int i = 0; i + 1 < dims_[0]; ++i) {
        const geometry::HexCell c = corners({i, j, k});
        Vec3 lo = c.corners[0], hi = c.corners[0];
        for (const Vec3& q : c.corners) {
          lo = lo.cwiseMin(q);
          hi = hi.cwiseMax(q);
        }
        const auto idx = static_cast<std::size_t>(cell_index({i, j, k}));
        cell_lo_[idx] = lo - Vec3::Constant(tolerance_);
        cell_hi_[idx] = hi + Vec3::Constant(tolerance_);
      }

  // The bucket grid: about one bucket per cell, cubic buckets sized to the domain, so a bucket
  // holds a handful of cells whatever the grid's aspect. A flat axis gets one bucket.
  const double max_extent = std::max(extent.maxCoeff(), 1e-300);
  const Vec3 ext = extent.cwiseMax(1e-6 * max_extent);
  const double h = std::cbrt(ext.prod() / static_cast<double>(cells));
  for (int a = 0; a < 3; ++a) {
    buckets_[static_cast<std::size_t>(a)] =
        std::clamp(static_cast<int>(std::ceil(ext[a] / h)), 1, 512);
    bucket_size_[a] = ext[a] / buckets_[static_cast<std::size_t>(a)];
  }
  const std::size_t nb = static_cast<std::size_t>(buckets_[0]) *
                         static_cast<std::size_t>(buckets_[1]) *
                         static_cast<std::size_t>(buckets_[2]);
  auto bucket_range = [&](const Vec3& lo, const Vec3& hi, std::array<int, 3>& b0,
                          std::array<int, 3>& b1) {
    for (int a = 0; a < 3; ++a) {
      const auto s = static_cast<std::size_t>(a);
      b0[s] = std::clamp(static_cast<int>(std::floor((lo[a] - bounds_.lo[a]) / bucket_size_[a])), 0,
                         buckets_[s] - 1);
      b1[s] = std::clamp(static_cast<int>(std::floor((hi[a] - bounds_.lo[a]) / bucket_size_[a])), 0,
                         buckets_[s] - 1);
    }
  };
  auto bucket_id = [&](int x, int y, int z) {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(buckets_[0]) *
               (static_cast<std::size_t>(y) +
                static_cast<std::size_t>(buckets_[1]) * static_cast<std::size_t>(z));
  };
  // Two passes (count, then fill) give compact CSR lists.
  bucket_start_.assign(nb + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t b = 0; b < nb; ++b) bucket_start_[b + 1] += bucket_start_[b];
      bucket_cells_.resize(bucket_start_[nb]);
      fill.assign(bucket_start_.begin(), bucket_start_.end() - 1);
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(cells); ++c) {
      std::array<int, 3> b0, b1;
      bucket_range(cell_lo_[c], cell_hi_[c], b0, b1);
      for (int z = b0[2]; z <= b1[2]; ++z)
        for (int y = b0[1]; y <= b1[1]; ++y)
          for (int x = b0[0]; x <= b1[0]; ++x) {
            const std::size_t b = bucket_id(x, y, z);
            if (pass == 0)
              ++bucket_start_[b + 1];
            else
              bucket_cells_[fill[b]++] = static_cast<std::uint32_t>(c);
          }
    }
  }
  index_boundary_faces();  // flow/grid_walls.cpp
}

geometry::HexCell CurvilinearGridField::corners(const std::array<int, 3>& cell) const {
  const std::size_t ni = static_cast<std::size_t>(dims_[0]);
  const std::size_t nij = ni * static_cast<std::size_t>(dims_[1]);
  const std::size_t base = static_cast<std::size_t>(cell[0]) +
                           ni * static_cast<std::size_t>(cell[1]) +
                           nij * static_cast<std::size_t>(cell[2]);
  const std::array<std::size_t, 8> offset = corner_offsets(ni, nij);
  geometry::HexCell c;
  for (std::size_t i = 0; i < 8; ++i) c.corners[i] = points_[base + offset[i]];
  return c;
}

bool CurvilinearGridField::try_cell(const Vec3& p, const std::array<int, 3>& cell,
                                    CellLocation& loc) const {
  const geometry::TrilinearInverse r = geometry::invert_trilinear(corners(cell), p);
  if (!r.converged || !inside_cell(r.uvw)) return false;
  loc.cell = cell;
  loc.uvw = clamp01(r.uvw);
  return true;
}

bool CurvilinearGridField::walk(const Vec3& p, std::array<int, 3> cell, CellLocation& loc,
                                std::optional<BoundaryFace>* exit) const {
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    const geometry::TrilinearInverse r = geometry::invert_trilinear(corners(cell), p);
    if (r.converged && inside_cell(r.uvw)) {
      loc.cell = cell;
      loc.uvw = clamp01(r.uvw);
      return true;
    }
    // Step toward the side(s) the solution lies on; several cells at once when it lies far, so
    // a stale hint across the grid costs a few steps, not one per cell.
    bool moved = false;
    for (std::size_t a = 0; a < 3; ++a) {
      const double u = r.uvw[static_cast<int>(a)];
      int s = 0;
      if (u < -kCellSlack) s = std::max(-3, static_cast<int>(std::floor(u)));
      if (u > 1 + kCellSlack) s = std::min(3, static_cast<int>(std::floor(u)));
      const int next = std::clamp(cell[a] + s, 0, dims_[a] - 2);
      if (next != cell[a]) moved = true;
      cell[a] = next;
    }
    // Blocked by the grid's boundary (the point is outside, or beyond a concave boundary), or
    // Newton gave no direction: let the bucket search decide.
    if (!moved) {
      if (exit) {
        // The side the solution lies farthest beyond, among those the boundary blocks.
        double farthest = 0;
        for (int a = 0; a < 3; ++a) {
          const double u = r.uvw[a];
          const auto s = static_cast<std::size_t>(a);
          const double beyond = cell[s] == 0 && u < -kCellSlack                 ? -u
                                : cell[s] == dims_[s] - 2 && u > 1 + kCellSlack ? u - 1
                                                                                : 0;
          if (beyond <= farthest) continue;
          farthest = beyond;
          const std::size_t b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;
          *exit = BoundaryFace{static_cast<GridSide>(2 * a + (u > 1 ? 1 : 0)), {cell[b], cell[c]}};
        }
      }
      return false;
    }
  }
  return false;
}

bool CurvilinearGridField::search_buckets(const Vec3& p, CellLocation& loc) const {
  if (!(p.array() >= bounds_.lo.array() - tolerance_).all() ||
      !(p.array() <= bounds_.hi.array() + tolerance_).all())
    return false;  // also rejects NaN
  std::size_t b = 0, stride = 1;
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    const int x = std::clamp(static_cast<int>(std::floor((p[a] - bounds_.lo[a]) / bucket_size_[a])),
                             0, buckets_[s] - 1);
    b += stride * static_cast<std::size_t>(x);
    stride *= static_cast<std::size_t>(buckets_[s]);
  }
  for (std::uint32_t i = bucket_start_[b]; i < bucket_start_[b + 1]; ++i) {
    const std::uint32_t c = bucket_cells_[i];
    if (!(p.array() >= cell_lo_[c].array()).all() || !(p.array() <= cell_hi_[c].array()).all())
      continue;
    if (try_cell(p, cell_from_index(c), loc)) return true;
  }
  return false;
}

bool CurvilinearGridField::locate(const Vec3& p, CellLocation& loc, std::int64_t hint) const {
  if (hint >= 0 && hint < cell_count() && walk(p, cell_from_index(hint), loc)) return true;
  return search_buckets(p, loc);
}

void CurvilinearGridField::sample(const Vec3* points, std::size_t n, Vec3* velocity,
                                  Validity* validity, std::int64_t* hints) const {
  sample_located(
      [this](const Vec3& p, CellLocation& loc, std::int64_t hint) { return locate(p, loc, hint); },
      points, n, velocity, validity, hints);
}

std::string CurvilinearGridField::describe() const {
  return "curvilinear grid field " + dims_text() + ", bounds " + vec_text(bounds_.lo) + " to " +
         vec_text(bounds_.hi) + (iblank_.empty() ? "" : ", with blanked points") + walls_text();
}

}  // namespace bubbles::flow
