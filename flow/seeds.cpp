#include "flow/seeds.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

std::string text(const Vec3& p) {
  std::ostringstream s;
  s.precision(9);
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

}  // namespace

HexCell seed_box(const BoxSeed& box) {
  if (!box.centre.allFinite())
    throw InvalidInput("seed_box: centre " + text(box.centre) + " is not finite");
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(box.size[a]) || !(box.size[a] > 0))
      throw InvalidInput("seed_box: size " + text(box.size) + " must be finite and > 0 along " +
                         "xyz"[a]);
  const Eigen::Matrix3d& R = box.orientation;
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (!R.allFinite() || !(orthogonality < 1e-9) || !(R.determinant() > 0))
    throw InvalidInput(
        "seed_box: orientation is not a rotation (|R^T R - I| = " + std::to_string(orthogonality) +
        ", det = " + std::to_string(R.determinant()) + ")");
  HexCell cell;
  for (int c = 0; c < 8; ++c) {
    const auto& b = geometry::kUnitCubeCorners[static_cast<std::size_t>(c)];
    const Vec3 uvw(b[0], b[1], b[2]);
    cell.corners[c] = box.centre + R * ((uvw.array() - 0.5) * box.size.array()).matrix();
  }
  return cell;
}

HexCell seed_grid_cell(const CurvilinearGridField& grid, int i, int j, int k) {
  const GridDims& d = grid.dims();
  if (i < 0 || j < 0 || k < 0 || i >= d[0] - 1 || j >= d[1] - 1 || k >= d[2] - 1) {
    std::ostringstream s;
    s << "seed_grid_cell: cell (" << i << ", " << j << ", " << k << ") is outside the grid of "
      << d[0] << " x " << d[1] << " x " << d[2] << " points (cells 0.." << d[0] - 2 << ", 0.."
      << d[1] - 2 << ", 0.." << d[2] - 2 << ")";
    throw InvalidInput(s.str());
  }
  HexCell cell = grid.corners({i, j, k});  // VTK order, (u, v, w) along (i, j, k)
  // The Jacobian at the centre from the averaged edge vectors along u, v and w.
  Vec3 du = Vec3::Zero(), dv = Vec3::Zero(), dw = Vec3::Zero();
  for (int c = 0; c < 8; ++c) {
    const auto& b = geometry::kUnitCubeCorners[static_cast<std::size_t>(c)];
    const double su = b[0] ? 1 : -1, sv = b[1] ? 1 : -1, sw = b[2] ? 1 : -1;
    du += su * cell.corners[c];
    dv += sv * cell.corners[c];
    dw += sw * cell.corners[c];
  }
  if (du.dot(dv.cross(dw)) < 0) {
    // Left-handed grid: mirror u so the seed is positively oriented, as bubbles require.
    std::swap(cell.corners[0], cell.corners[1]);
    std::swap(cell.corners[3], cell.corners[2]);
    std::swap(cell.corners[4], cell.corners[5]);
    std::swap(cell.corners[7], cell.corners[6]);
  }
  return cell;
}

std::vector<HexCell> seed_rake(const Vec3& start, const Vec3& end,
                               const std::vector<double>& sizes) {
  if (sizes.empty()) throw InvalidInput("seed_rake: no sizes given");
  if (!start.allFinite() || !end.allFinite())
    throw InvalidInput("seed_rake: end points " + text(start) + " and " + text(end) +
                       " must be finite");
  std::vector<HexCell> out;
  out.reserve(sizes.size());
  const std::size_t n = sizes.size();
  for (std::size_t m = 0; m < n; ++m) {
    if (!std::isfinite(sizes[m]) || !(sizes[m] > 0))
      throw InvalidInput("seed_rake: size " + std::to_string(m) + " (" + std::to_string(sizes[m]) +
                         ") must be finite and > 0");
    const double t = n == 1 ? 0.5 : double(m) / double(n - 1);
    BoxSeed box;
    box.centre = start + t * (end - start);
    box.size = Vec3::Constant(sizes[m]);
    out.push_back(seed_box(box));
  }
  return out;
}

std::vector<HexCell> seed_grid(const BoxSeed& box, const std::array<int, 3>& counts, double fill) {
  long long total = 1;
  for (std::size_t a = 0; a < 3; ++a) {
    if (counts[a] < 1)
      throw InvalidInput("seed_grid: count " + std::to_string(a) + " (" +
                         std::to_string(counts[a]) + ") must be >= 1");
    total *= counts[a];
    if (total > kMaxSeedCells)
      throw InvalidInput("seed_grid: more than " + std::to_string(kMaxSeedCells) + " bubbles");
  }
  if (!std::isfinite(fill) || !(fill > 0) || fill > 1)
    throw InvalidInput("seed_grid: fill (" + std::to_string(fill) + ") must be in (0, 1]");
  seed_box(box);  // the box's own checks (centre, size, orientation), with its messages
  const Vec3 tile(box.size.x() / counts[0], box.size.y() / counts[1], box.size.z() / counts[2]);
  std::vector<HexCell> out;
  out.reserve(static_cast<std::size_t>(total));
  for (int k = 0; k < counts[2]; ++k)
    for (int j = 0; j < counts[1]; ++j)
      for (int i = 0; i < counts[0]; ++i) {
        const Vec3 local((i + 0.5) / counts[0] - 0.5, (j + 0.5) / counts[1] - 0.5,
                         (k + 0.5) / counts[2] - 0.5);
        BoxSeed b;
        b.centre = box.centre + box.orientation * local.cwiseProduct(box.size);
        b.size = fill * tile;
        b.orientation = box.orientation;
        out.push_back(seed_box(b));
      }
  return out;
}

void check_seed(const HexCell& cell, const VectorField& field, const geometry::Obstacle* obstacle,
                const std::string& name) {
  const std::string who = "seed '" + name + "'";
  const geometry::CellCheck check = geometry::check_cell(cell);
  if (!check.ok()) throw InvalidInput(who + ": " + check.message);
  Vec3 velocity[8];
  Validity validity[8];
  field.sample(cell.corners.data(), 8, velocity, validity);
  for (int c = 0; c < 8; ++c) {
    if (validity[c] != Validity::valid)
      throw InvalidInput(who + ": corner " + std::to_string(c) + " at " + text(cell.corners[c]) +
                         " is " + to_string(validity[c]) + " in " + field.describe());
    if (obstacle && obstacle->inside(cell.corners[c]))
      throw InvalidInput(who + ": corner " + std::to_string(c) + " at " + text(cell.corners[c]) +
                         " is inside obstacle '" + obstacle->name() + "'");
  }
}

}  // namespace bubbles::flow
