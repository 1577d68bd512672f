// Walls of the grid fields: classification of the boundary faces (WallOptions), the face a point
// left the grid through (exit_face, per grid), and the wall mesh. The members declared in
// flow/grid_field.h are defined here so that the sampling code there stays as it was; all of
// this runs at construction or for points that failed location only.
#include "flow/grid_walls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <unordered_map>

#include "flow/multiblock_field.h"
#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

int axis_of(GridSide side) {
  return static_cast<int>(side) / 2;
}
bool is_max(GridSide side) {
  return static_cast<int>(side) % 2 == 1;
}
// The two other axes of `axis`, in increasing order.
std::array<int, 2> other_axes(int axis) {
  return {axis == 0 ? 1 : 0, axis == 2 ? 1 : 2};
}

// The grid point (i, j, k) of corner (du, dv) of `face`, and of the point `depth` layers inside.
std::array<int, 3> face_point(const GridDims& dims, const BoundaryFace& face, int du, int dv,
                              int depth = 0) {
  const int a = axis_of(face.side);
  const auto o = other_axes(a);
  std::array<int, 3> ijk{};
  ijk[static_cast<std::size_t>(a)] =
      is_max(face.side) ? dims[static_cast<std::size_t>(a)] - 1 - depth : depth;
  ijk[static_cast<std::size_t>(o[0])] = face.cell[0] + du;
  ijk[static_cast<std::size_t>(o[1])] = face.cell[1] + dv;
  return ijk;
}

std::size_t point_index(const GridDims& d, const std::array<int, 3>& ijk) {
  return static_cast<std::size_t>(ijk[0]) +
         static_cast<std::size_t>(d[0]) *
             (static_cast<std::size_t>(ijk[1]) +
              static_cast<std::size_t>(d[1]) * static_cast<std::size_t>(ijk[2]));
}

// The 4 corners of a face in quad order (0,0), (1,0), (1,1), (0,1).
constexpr int kQuad[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

// One flag per cell (index i + (nx - 1) (j + (ny - 1) k)): 1 when none of its 8 corners is
// blanked. Empty when `iblank` is.
std::vector<std::uint8_t> live_cells(const GridDims& d, const std::vector<int>& iblank) {
  if (iblank.empty()) return {};
  const int cx = d[0] - 1, cy = d[1] - 1, cz = d[2] - 1;
  std::vector<std::uint8_t> live(static_cast<std::size_t>(cx) * cy * cz, 1);
  for (int k = 0; k < cz; ++k)
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        std::uint8_t& l = live[static_cast<std::size_t>(i) +
                               static_cast<std::size_t>(cx) * (static_cast<std::size_t>(j) +
                                                               static_cast<std::size_t>(cy) * k)];
        for (int c = 0; c < 8 && l; ++c)
          if (iblank[point_index(d, {i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)})] == 0)
            l = 0;
      }
  return live;
}

// Calls visit(cell, axis, to_max) for every face between a live cell `cell` and its neighbour
// along `axis` (toward larger index when to_max) whose cell is not live: the IBLANK hole faces,
// each once, seen from the live side.
template <class Visit>
void for_each_hole_face(const GridDims& d, const std::vector<std::uint8_t>& live, Visit visit) {
  if (live.empty()) return;
  const std::array<int, 3> n{d[0] - 1, d[1] - 1, d[2] - 1};
  auto at = [&](const std::array<int, 3>& c) {
    return live[static_cast<std::size_t>(c[0]) +
                static_cast<std::size_t>(n[0]) *
                    (static_cast<std::size_t>(c[1]) + static_cast<std::size_t>(n[1]) * c[2])];
  };
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const std::array<int, 3> cell{i, j, k};
        if (!at(cell)) continue;
        for (int a = 0; a < 3; ++a)
          for (int to_max = 0; to_max < 2; ++to_max) {
            std::array<int, 3> next = cell;
            next[static_cast<std::size_t>(a)] += to_max ? 1 : -1;
            const int m = next[static_cast<std::size_t>(a)];
            if (m < 0 || m >= n[static_cast<std::size_t>(a)] || at(next)) continue;
            visit(cell, a, to_max != 0);
          }
      }
}

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

const char* to_string(GridSide side) {
  static const char* kNames[6] = {"i-", "i+", "j-", "j+", "k-", "k+"};
  const auto s = static_cast<std::size_t>(side);
  return s < 6 ? kNames[s] : "?";
}

// ---- GridField: classification -----------------------------------------------------------------

std::array<int, 2> GridField::boundary_cells(GridSide side) const {
  const auto o = other_axes(axis_of(side));
  return {dims_[static_cast<std::size_t>(o[0])] - 1, dims_[static_cast<std::size_t>(o[1])] - 1};
}

bool GridField::is_wall(const BoundaryFace& face) const {
  const auto s = static_cast<std::size_t>(face.side);
  if (s >= 6 || walls_[s].empty()) return false;
  const auto n = boundary_cells(face.side);
  if (face.cell[0] < 0 || face.cell[0] >= n[0] || face.cell[1] < 0 || face.cell[1] >= n[1])
    return false;
  return walls_[s][static_cast<std::size_t>(face.cell[0]) +
                   static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(face.cell[1])] != 0;
}

std::size_t GridField::wall_face_count(GridSide side) const {
  const auto s = static_cast<std::size_t>(side);
  return s < 6 ? wall_counts_[s] : 0;
}

void GridField::classify_walls(const char* what) {
  const double fraction = wall_options_.wall_speed_fraction;
  if (!std::isfinite(fraction))
    throw InvalidInput(std::string(what) + ": wall_speed_fraction " + std::to_string(fraction) +
                       " is not finite");
  double max2 = 0;
  for (std::size_t i = 0; i < vectors_.size(); ++i)
    if (iblank_.empty() || iblank_[i] != 0) max2 = std::max(max2, vectors_[i].squaredNorm());
  max_speed_ = std::sqrt(max2);
  // Strictly below: a field at rest everywhere has no walls by speed.
  const bool by_speed = fraction > 0 && max_speed_ > 0;
  const double limit2 = by_speed ? (fraction * max_speed_) * (fraction * max_speed_) : 0;
  has_walls_ = false;
  for (std::size_t s = 0; s < 6; ++s) {
    const auto side = static_cast<GridSide>(s);
    const auto n = boundary_cells(side);
    walls_[s].assign(static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]), 0);
    wall_counts_[s] = 0;
    for (int v = 0; v < n[1]; ++v)
      for (int u = 0; u < n[0]; ++u) {
        bool wall = wall_options_.wall_sides[s];
        if (!wall && by_speed) {
          wall = true;
          for (const auto& q : kQuad) {
            const std::size_t p = point_index(dims_, face_point(dims_, {side, {u, v}}, q[0], q[1]));
            if ((!iblank_.empty() && iblank_[p] == 0) || !(vectors_[p].squaredNorm() < limit2)) {
              wall = false;
              break;
            }
          }
        }
        if (!wall) continue;
        walls_[s][static_cast<std::size_t>(u) +
                  static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(v)] = 1;
        ++wall_counts_[s];
      }
    if (wall_counts_[s] == 0)
      walls_[s].clear();  // is_wall() answers false without looking
    else
      has_walls_ = true;
  }
  hole_faces_ = 0;
  if (wall_options_.blanked_walls)
    for_each_hole_face(dims_, live_cells(dims_, iblank_),
                       [&](const std::array<int, 3>&, int, bool) { ++hole_faces_; });
}

std::string GridField::walls_text() const {
  std::string out;
  for (std::size_t s = 0; s < 6; ++s) {
    if (wall_counts_[s] == 0) continue;
    const auto n = boundary_cells(static_cast<GridSide>(s));
    out += std::string(out.empty() ? ", walls on " : ", ") + to_string(static_cast<GridSide>(s)) +
           " (" + std::to_string(wall_counts_[s]) + " of " +
           std::to_string(static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1])) +
           " faces)";
  }
  if (hole_faces_ > 0) out += ", IBLANK hole walls (" + std::to_string(hole_faces_) + " faces)";
  return out;
}

Validity GridField::outside_validity(const Vec3& p, std::int64_t hint) const {
  BoundaryFace face;
  if (has_walls_ && exit_face(p, hint, face) && is_wall(face)) return Validity::inside_obstacle;
  return Validity::outside_domain;
}

// ---- Uniform and rectilinear: the side the point is farthest beyond --------------------------

Vec3 UniformGridField::grid_point(const std::array<int, 3>& ijk) const {
  return origin_ + Vec3(ijk[0] * spacing_.x(), ijk[1] * spacing_.y(), ijk[2] * spacing_.z());
}

bool UniformGridField::exit_face(const Vec3& p, std::int64_t, BoundaryFace& face) const {
  if (!finite(p)) return false;
  Vec3 t;  // index coordinates
  for (int a = 0; a < 3; ++a) t[a] = (p[a] - origin_[a]) / spacing_[a];
  int axis = -1;
  double farthest = 0;
  for (int a = 0; a < 3; ++a) {
    const int last = dims_[static_cast<std::size_t>(a)] - 1;
    const double beyond = (t[a] < 0      ? -t[a]
                           : t[a] > last ? t[a] - last
                                         : 0) *
                          std::abs(spacing_[a]);
    if (beyond > farthest) {
      farthest = beyond;
      axis = a;
    }
  }
  if (axis < 0) return false;
  face.side = static_cast<GridSide>(2 * axis + (t[axis] > 0 ? 1 : 0));
  const auto o = other_axes(axis);
  for (std::size_t m = 0; m < 2; ++m) {
    const int b = o[m];
    face.cell[m] =
        std::clamp(static_cast<int>(std::floor(t[b])), 0, dims_[static_cast<std::size_t>(b)] - 2);
  }
  return true;
}

Vec3 RectilinearGridField::grid_point(const std::array<int, 3>& ijk) const {
  return Vec3(coords_[0][static_cast<std::size_t>(ijk[0])],
              coords_[1][static_cast<std::size_t>(ijk[1])],
              coords_[2][static_cast<std::size_t>(ijk[2])]);
}

bool RectilinearGridField::exit_face(const Vec3& p, std::int64_t, BoundaryFace& face) const {
  if (!finite(p)) return false;
  int axis = -1;
  double farthest = 0;
  for (int a = 0; a < 3; ++a) {
    const auto& c = coords_[static_cast<std::size_t>(a)];
    const double beyond = p[a] < c.front()  ? c.front() - p[a]
                          : p[a] > c.back() ? p[a] - c.back()
                                            : 0;
    if (beyond > farthest) {
      farthest = beyond;
      axis = a;
    }
  }
  if (axis < 0) return false;
  face.side = static_cast<GridSide>(
      2 * axis + (p[axis] > coords_[static_cast<std::size_t>(axis)].back() ? 1 : 0));
  const auto o = other_axes(axis);
  for (std::size_t m = 0; m < 2; ++m) {
    const auto& c = coords_[static_cast<std::size_t>(o[m])];
    const int i = static_cast<int>(std::upper_bound(c.begin(), c.end(), p[o[m]]) - c.begin()) - 1;
    face.cell[m] = std::clamp(i, 0, static_cast<int>(c.size()) - 2);
  }
  return true;
}

// ---- Curvilinear: the walk's exit, or the nearest boundary face --------------------------------

Vec3 CurvilinearGridField::grid_point(const std::array<int, 3>& ijk) const {
  return points_[point_index(dims_, ijk)];
}

void CurvilinearGridField::index_boundary_faces() {
  boundary_faces_.clear();
  face_normal_.clear();
  std::vector<Vec3>&lo = face_lo_, &hi = face_hi_;
  lo.clear();
  hi.clear();
  double area_sum = 0;
  for (std::size_t s = 0; s < 6; ++s) {
    const auto side = static_cast<GridSide>(s);
    const auto n = boundary_cells(side);
    for (int v = 0; v < n[1]; ++v)
      for (int u = 0; u < n[0]; ++u) {
        const BoundaryFace f{side, {u, v}};
        Vec3 q[4];
        for (int c = 0; c < 4; ++c)
          q[c] = grid_point(face_point(dims_, f, kQuad[c][0], kQuad[c][1]));
        // Collapsed faces (a boundary degenerated to a line or a point) bound nothing.
        const double area = 0.5 * (q[2] - q[0]).cross(q[3] - q[1]).norm();
        if (!(area > tolerance_ * tolerance_)) continue;
        area_sum += area;
        // Out of the grid: away from the next layer of points.
        Vec3 inner = Vec3::Zero();
        for (int c = 0; c < 4; ++c)
          inner += 0.25 * grid_point(face_point(dims_, f, kQuad[c][0], kQuad[c][1], 1));
        Vec3 normal = (q[2] - q[0]).cross(q[3] - q[1]).normalized();
        if (normal.dot(0.25 * (q[0] + q[1] + q[2] + q[3]) - inner) < 0) normal = -normal;
        boundary_faces_.push_back(f);
        face_normal_.push_back(normal);
        lo.push_back(q[0].cwiseMin(q[1]).cwiseMin(q[2]).cwiseMin(q[3]));
        hi.push_back(q[0].cwiseMax(q[1]).cwiseMax(q[2]).cwiseMax(q[3]));
      }
  }
  // Buckets about twice a mean face's size (so a face meets a few), at most 64 per axis.
  const Vec3 extent = bounds_.hi - bounds_.lo;
  const double max_extent = std::max(extent.maxCoeff(), 1e-300);
  const double mean_face =
      boundary_faces_.empty() ? max_extent : std::sqrt(area_sum / double(boundary_faces_.size()));
  face_bucket_size_ = std::clamp(2 * mean_face, max_extent / 64, max_extent);
  for (int a = 0; a < 3; ++a)
    face_buckets_[static_cast<std::size_t>(a)] =
        std::clamp(static_cast<int>(std::ceil(extent[a] / face_bucket_size_)), 1, 64);
  const auto bucket_of = [&](double x, int a) {
    return std::clamp(static_cast<int>(std::floor((x - bounds_.lo[a]) / face_bucket_size_)), 0,
                      face_buckets_[static_cast<std::size_t>(a)] - 1);
  };
  const std::size_t nb = static_cast<std::size_t>(face_buckets_[0]) *
                         static_cast<std::size_t>(face_buckets_[1]) *
                         static_cast<std::size_t>(face_buckets_[2]);
  face_bucket_start_.assign(nb + 1, 0);
  std::vector<std::uint32_t> fill;
  for (int pass = 0; pass < 2; ++pass) {  // count, then fill
    if (pass == 1) {
      for (std::size_t b = 0; b < nb; ++b) face_bucket_start_[b + 1] += face_bucket_start_[b];
      face_bucket_faces_.resize(face_bucket_start_[nb]);
      fill.assign(face_bucket_start_.begin(), face_bucket_start_.end() - 1);
    }
    for (std::size_t f = 0; f < boundary_faces_.size(); ++f)
      for (int z = bucket_of(lo[f].z(), 2); z <= bucket_of(hi[f].z(), 2); ++z)
        for (int y = bucket_of(lo[f].y(), 1); y <= bucket_of(hi[f].y(), 1); ++y)
          for (int x = bucket_of(lo[f].x(), 0); x <= bucket_of(hi[f].x(), 0); ++x) {
            const std::size_t b =
                static_cast<std::size_t>(x) +
                static_cast<std::size_t>(face_buckets_[0]) *
                    (static_cast<std::size_t>(y) +
                     static_cast<std::size_t>(face_buckets_[1]) * static_cast<std::size_t>(z));
            if (pass == 0)
              ++face_bucket_start_[b + 1];
            else
              face_bucket_faces_[fill[b]++] = static_cast<std::uint32_t>(f);
          }
  }
}

bool CurvilinearGridField::nearest_boundary_face(const Vec3& p, BoundaryFace& face) const {
  if (!finite(p) || boundary_faces_.empty()) return false;
  // Shells of buckets around p's bucket (clamped to the bucket grid), nearest first, until no
  // unvisited bucket can hold a nearer face. A face is listed in every bucket its box meets, so
  // a face not yet seen lies outside the visited cube of buckets.
  const double h = face_bucket_size_;
  const Vec3& lo = bounds_.lo;
  int c[3];
  for (int a = 0; a < 3; ++a)
    c[a] = std::clamp(static_cast<int>(std::floor((p[a] - lo[a]) / h)), 0,
                      face_buckets_[static_cast<std::size_t>(a)] - 1);
  const double tie = 1e-9 * std::max((bounds_.hi - bounds_.lo).maxCoeff(), 1e-300);
  double best = INFINITY, best_alignment = -INFINITY;
  std::size_t best_face = 0;
  auto visit = [&](int x, int y, int z) {
    const std::size_t b =
        static_cast<std::size_t>(x) +
        static_cast<std::size_t>(face_buckets_[0]) *
            (static_cast<std::size_t>(y) +
             static_cast<std::size_t>(face_buckets_[1]) * static_cast<std::size_t>(z));
    for (std::uint32_t i = face_bucket_start_[b]; i < face_bucket_start_[b + 1]; ++i) {
      const std::uint32_t f = face_bucket_faces_[i];
      // The face's box is no nearer: skip the exact distance (most faces of a bucket).
      if ((face_lo_[f] - p).cwiseMax(p - face_hi_[f]).cwiseMax(0.0).squaredNorm() >
          (best + tie) * (best + tie))
        continue;
      Vec3 q[4];
      for (int k = 0; k < 4; ++k)
        q[k] = points_[point_index(
            dims_, face_point(dims_, boundary_faces_[f], kQuad[k][0], kQuad[k][1]))];
      const Vec3 c1 = closest_on_triangle(p, q[0], q[1], q[2]);
      const Vec3 c2 = closest_on_triangle(p, q[0], q[2], q[3]);
      const Vec3 closest = (p - c1).squaredNorm() <= (p - c2).squaredNorm() ? c1 : c2;
      const double dist = (p - closest).norm();
      // Ties: a point beyond an edge or corner shared by faces of two sides is as near to both;
      // it went out through the face whose outward normal points most toward it.
      const double alignment = dist > 0 ? face_normal_[f].dot(p - closest) / dist : 1;
      if (dist < best - tie || (dist <= best + tie && alignment > best_alignment)) {
        best = std::min(best, dist);
        best_alignment = alignment;
        best_face = f;
      }
    }
  };
  const int rings = std::max({face_buckets_[0], face_buckets_[1], face_buckets_[2]});
  for (int r = 0; r < rings; ++r) {
    int b0[3], b1[3];
    for (int a = 0; a < 3; ++a) {
      b0[a] = std::max(c[a] - r, 0);
      b1[a] = std::min(c[a] + r, face_buckets_[static_cast<std::size_t>(a)] - 1);
    }
    for (int z = b0[2]; z <= b1[2]; ++z)
      for (int y = b0[1]; y <= b1[1]; ++y) {
        const bool shell = std::abs(z - c[2]) == r || std::abs(y - c[1]) == r;
        if (shell) {
          for (int x = b0[0]; x <= b1[0]; ++x) visit(x, y, z);
        } else {
          if (c[0] - r >= 0) visit(c[0] - r, y, z);
          if (r > 0 && c[0] + r < face_buckets_[0]) visit(c[0] + r, y, z);
        }
      }
    // The distance from p to the nearest bucket not yet visited (outside the cube).
    double gap = INFINITY;
    for (int a = 0; a < 3; ++a) {
      if (c[a] - r > 0) gap = std::min(gap, p[a] - (lo[a] + (c[a] - r) * h));
      if (c[a] + r < face_buckets_[static_cast<std::size_t>(a)] - 1)
        gap = std::min(gap, lo[a] + (c[a] + r + 1) * h - p[a]);
    }
    if (best + tie < gap) break;  // also when every bucket has been visited (gap infinite)
  }
  face = boundary_faces_[best_face];
  return true;
}

bool CurvilinearGridField::exit_face(const Vec3& p, std::int64_t hint, BoundaryFace& face) const {
  if (!finite(p)) return false;
  if (hint >= 0 && hint < cell_count()) {
    std::optional<BoundaryFace> exit;
    CellLocation loc;
    if (!walk(p, cell_from_index(hint), loc, &exit) && exit) {
      face = *exit;
      return true;
    }
  }
  return nearest_boundary_face(p, face);
}

// ---- Wall mesh ---------------------------------------------------------------------------------

namespace {

// Appends the wall faces of one block: its boundary wall faces, then its IBLANK hole faces
// except those whose blanked neighbour cell's centre `covered` says another block holds.
template <class Covered>
void append_walls(const GridField& field, int block, const Covered& covered, WallMesh& mesh) {
  const GridDims& dims = field.dims();
  std::unordered_map<std::size_t, int> vertex_of;  // grid point index -> mesh vertex
  auto vertex = [&](const std::array<int, 3>& ijk) {
    const auto [it, added] =
        vertex_of.try_emplace(point_index(dims, ijk), static_cast<int>(mesh.positions.size()));
    if (added) mesh.positions.push_back(field.grid_point(ijk));
    return it->second;
  };
  // The quad of grid points `ijk` (in quad order) as two triangles whose normals point toward
  // `inner` (the fluid side).
  auto add_quad = [&](std::array<std::array<int, 3>, 4> ijk, const Vec3& inner,
                      const BoundaryFace& f, const std::array<int, 3>& hole_cell) {
    Vec3 q[4];
    for (std::size_t c = 0; c < 4; ++c) q[c] = field.grid_point(ijk[c]);
    const Vec3 centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
    if ((q[2] - q[0]).cross(q[3] - q[1]).dot(inner - centre) < 0) {
      std::swap(ijk[1], ijk[3]);
      std::swap(q[1], q[3]);
    }
    const std::size_t tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& t : tri) {
      if (!((q[t[1]] - q[t[0]]).cross(q[t[2]] - q[t[0]]).squaredNorm() > 0)) continue;
      mesh.triangles.push_back({vertex(ijk[t[0]]), vertex(ijk[t[1]]), vertex(ijk[t[2]])});
      mesh.faces.push_back(f);
      mesh.hole_cells.push_back(hole_cell);
      mesh.blocks.push_back(block);
    }
  };
  for (std::size_t s = 0; s < 6 && field.has_walls(); ++s) {
    const auto side = static_cast<GridSide>(s);
    if (field.wall_face_count(side) == 0) continue;
    const auto n = field.boundary_cells(side);
    for (int v = 0; v < n[1]; ++v)
      for (int u = 0; u < n[0]; ++u) {
        const BoundaryFace f{side, {u, v}};
        if (!field.is_wall(f)) continue;
        std::array<std::array<int, 3>, 4> ijk;
        Vec3 inner = Vec3::Zero();  // toward the next layer of points
        for (std::size_t c = 0; c < 4; ++c) {
          ijk[c] = face_point(dims, f, kQuad[c][0], kQuad[c][1]);
          inner += 0.25 * field.grid_point(face_point(dims, f, kQuad[c][0], kQuad[c][1], 1));
        }
        add_quad(ijk, inner, f, {-1, -1, -1});
      }
  }
  if (field.hole_face_count() == 0) return;
  auto cell_centre = [&](const std::array<int, 3>& cell) -> Vec3 {
    Vec3 sum = Vec3::Zero();
    for (int c = 0; c < 8; ++c)
      sum +=
          field.grid_point({cell[0] + (c & 1), cell[1] + ((c >> 1) & 1), cell[2] + ((c >> 2) & 1)});
    return 0.125 * sum;
  };
  for_each_hole_face(dims, live_cells(dims, field.iblank()),
                     [&](const std::array<int, 3>& cell, int a, bool to_max) {
                       std::array<int, 3> next = cell;
                       next[static_cast<std::size_t>(a)] += to_max ? 1 : -1;
                       if (covered(cell_centre(next))) return;
                       const auto o = other_axes(a);
                       std::array<std::array<int, 3>, 4> ijk;
                       for (std::size_t c = 0; c < 4; ++c) {
                         ijk[c] = cell;
                         ijk[c][static_cast<std::size_t>(a)] += to_max ? 1 : 0;
                         ijk[c][static_cast<std::size_t>(o[0])] += kQuad[c][0];
                         ijk[c][static_cast<std::size_t>(o[1])] += kQuad[c][1];
                       }
                       add_quad(ijk, cell_centre(cell),
                                {static_cast<GridSide>(2 * a + (to_max ? 1 : 0)), {-1, -1}}, cell);
                     });
}

}  // namespace

WallMesh extract_wall_mesh(const GridField& field) {
  WallMesh mesh;
  append_walls(
      field, 0, [](const Vec3&) { return false; }, mesh);
  return mesh;
}

WallMesh extract_wall_mesh(const MultiBlockField& field) {
  WallMesh mesh;
  for (std::size_t b = 0; b < field.block_count(); ++b) {
    // An overset grid's hole is a wall only where no other block has data (flow/grid_field.h,
    // WallOptions::blanked_walls).
    auto covered = [&](const Vec3& p) {
      for (std::size_t other = 0; other < field.block_count(); ++other) {
        if (other == b) continue;
        Vec3 v;
        Validity valid;
        field.block(other).sample(&p, 1, &v, &valid);
        if (valid == Validity::valid) return true;
      }
      return false;
    };
    append_walls(field.block(b), static_cast<int>(b), covered, mesh);
  }
  return mesh;
}

std::shared_ptr<const geometry::Obstacle> wall_obstacle(const VectorField& field) {
  WallMesh mesh;
  if (const auto* grid = dynamic_cast<const GridField*>(&field))
    mesh = extract_wall_mesh(*grid);
  else if (const auto* blocks = dynamic_cast<const MultiBlockField*>(&field))
    mesh = extract_wall_mesh(*blocks);
  if (mesh.triangles.empty()) return nullptr;
  // Weld exact duplicates, so that the closest-point queries see one surface across a seam.
  std::vector<int> order(mesh.positions.size());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    const Vec3 &p = mesh.positions[a], &q = mesh.positions[b];
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> weld(mesh.positions.size());
  std::vector<Vec3> positions;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || mesh.positions[order[k]] != mesh.positions[order[k - 1]])
      positions.push_back(mesh.positions[order[k]]);
    weld[order[k]] = static_cast<int>(positions.size()) - 1;
  }
  for (geometry::Tri& t : mesh.triangles)
    for (int& v : t) v = weld[v];
  geometry::ObstacleOptions options;
  options.surface = geometry::ObstacleSurface::wall;
  return std::make_shared<const geometry::Obstacle>("walls", std::move(positions),
                                                    std::move(mesh.triangles), options);
}

}  // namespace bubbles::flow
