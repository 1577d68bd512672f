#pragma once
// Gridded steady fields: vectors given at the points of a structured grid, trilinearly
// interpolated inside each hexahedral cell (docs/flow.md).
//
// Three grids: uniform (origin + index * spacing), rectilinear (one coordinate array per axis)
// and curvilinear (one position per point). Point order is i fastest, then j, then k, as in VTK
// and PLOT3D: point (i, j, k) has index i + ni * (j + nj * k); cell (i, j, k), the cell whose
// lowest corner is point (i, j, k), has index i + (ni - 1) * (j + (nj - 1) * k).
//
// Interpolation is isoparametric: a point is first expressed in cell coordinates (u, v, w) in
// [0, 1]^3 of its cell, and the vectors are blended with the same trilinear weights, in the same
// corner order, that map (u, v, w) to the point (geometry::trilinear_weights and
// geometry::trilinear, VTK corner order). So any field that is affine in space is reproduced
// exactly (to rounding) on every grid, even on warped curvilinear cells.
//
// Validity: a point outside the grid is Validity::outside_domain, or Validity::inside_obstacle
// when it left the grid through a wall (see WallOptions); a point in a cell with any corner
// blanked (iblank == 0) is Validity::blanked. Points on the grid's boundary, or outside by less
// than about 1e-10 of a cell, count as inside.
//
// flow/ knows nothing of files: io/grid_fields.h builds these from what the readers return.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flow/field.h"
#include "geometry/hex_cell.h"

namespace bubbles::flow {

/// Points along i, j and k.
using GridDims = std::array<int, 3>;

/// Where a point was found: its cell (i, j, k) and its cell coordinates in [0, 1]^3.
struct CellLocation {
  std::array<int, 3> cell{0, 0, 0};
  Vec3 uvw = Vec3::Zero();
};

/// The six boundaries of a structured grid, named by the index that is extreme there.
enum class GridSide : std::uint8_t { i_min, i_max, j_min, j_max, k_min, k_max };
/// "i-", "i+", "j-", "j+", "k-", "k+".
const char* to_string(GridSide side);

/// A cell face on the grid's boundary: on `side`, the outer face of the boundary cell whose other
/// two cell indices are `cell`, in axis order ((j, k) on the i sides, (i, k) on the j sides,
/// (i, j) on the k sides).
struct BoundaryFace {
  GridSide side = GridSide::i_min;
  std::array<int, 2> cell{0, 0};
};

/// Which boundary faces of a grid are walls (solid, no-slip), so that a point that left the grid
/// through one is Validity::inside_obstacle instead of outside_domain (an open boundary, through
/// which a bubble leaves the domain). A face is a wall when either rule below makes it one.
/// Gridded CFD data has its solid surfaces as grid boundaries with zero velocity (the blunt
/// fin's fin and plate), so the speed rule finds them without an obstacle mesh; the list is for
/// data whose walls are not at rest (a moving wall) or have no-slip only approximately.
struct WallOptions {
  /// A face is a wall when the speed at each of its 4 points is below this fraction of the
  /// field's largest speed (max_speed()). Faces with a blanked point never are. 0 turns the rule
  /// off. Default 1e-3: a no-slip wall stores exact zeros (the blunt fin's fin and plate), while
  /// an open boundary has speeds of the order of the free stream; a far-field corner point that
  /// is slow by chance does not make a face, which needs 4 slow points. A field whose speeds are
  /// all zero has no walls by this rule.
  double wall_speed_fraction = 1e-3;
  /// Whole boundaries that are walls whatever the speed, indexed by GridSide (i-, i+, j-, j+,
  /// k-, k+).
  std::array<bool, 6> wall_sides{};
  /// The faces between a live cell (no blanked corner) and a cell with a blanked corner are walls
  /// too: an IBLANK hole in one grid holds a solid body (docs/flow.md, "Walls"). A point inside
  /// the hole is Validity::blanked either way; this makes the hole's faces part of the wall mesh
  /// and so of the wall obstacle (flow/grid_walls.h). In a multi-block field a hole that another
  /// block covers is not a wall (extract_wall_mesh). Default true.
  bool blanked_walls = true;
};

/// What the three grids share: dims, per-point vectors, optional iblank and the interpolation.
class GridField : public VectorField {
 public:
  const GridDims& dims() const { return dims_; }
  std::size_t point_count() const { return vectors_.size(); }
  /// (ni - 1) * (nj - 1) * (nk - 1).
  std::int64_t cell_count() const;
  /// The index of cell (i, j, k) as stored in hints.
  std::int64_t cell_index(const std::array<int, 3>& cell) const;
  const std::vector<Vec3>& vectors() const { return vectors_; }
  /// Per-point iblank (0 = blanked), or empty when no point is blanked.
  const std::vector<int>& iblank() const { return iblank_; }

  /// The position of grid point (i, j, k); no range check.
  virtual Vec3 grid_point(const std::array<int, 3>& ijk) const = 0;

  // ---- Walls (see WallOptions) ----
  const WallOptions& wall_options() const { return wall_options_; }
  /// The largest speed at a point not blanked (0 when every point is blanked).
  double max_speed() const { return max_speed_; }
  /// Cells along the two other axes of `side`: the extent of BoundaryFace::cell there.
  std::array<int, 2> boundary_cells(GridSide side) const;
  /// Whether `face` is a wall; false for a face index out of range.
  bool is_wall(const BoundaryFace& face) const;
  /// Wall faces on `side`, of boundary_cells(side) product faces.
  std::size_t wall_face_count(GridSide side) const;
  bool has_walls() const { return has_walls_; }
  /// Faces between a live cell and a cell with a blanked corner (0 without iblank, or with
  /// WallOptions::blanked_walls off): the IBLANK hole walls, each face counted once.
  std::size_t hole_face_count() const { return hole_faces_; }
  /// For a point that no cell holds: the boundary face through which it left the grid (each grid
  /// says how it finds it); false when there is none (a NaN point). `hint` as in sample().
  virtual bool exit_face(const Vec3& p, std::int64_t hint, BoundaryFace& face) const = 0;
  /// The validity of a point that no cell holds: inside_obstacle when its exit_face() is a wall,
  /// else outside_domain. Only called for points that failed location, so it costs nothing on
  /// the hot path.
  Validity outside_validity(const Vec3& p, std::int64_t hint) const;

 protected:
  /// Validates: every dim >= 2, vectors.size() == point count, iblank empty or of the same
  /// size, vectors finite at every point not blanked, a finite wall_speed_fraction. Classifies
  /// the boundary faces by `walls`. `what` names the grid in messages.
  GridField(const char* what, GridDims dims, std::vector<Vec3> vectors, std::vector<int> iblank,
            const WallOptions& walls = {});
  /// ", walls on j- (1209 of 1209 faces), k- (...)", then ", IBLANK hole walls (N faces)", or
  /// "" without walls; for describe().
  std::string walls_text() const;
  /// Blends the 8 corner vectors of `loc`'s cell; Validity::blanked (v = 0) when any corner is
  /// blanked.
  Validity interpolate(const CellLocation& loc, Vec3& v) const;
  std::array<int, 3> cell_from_index(std::int64_t index) const;
  std::string dims_text() const;
  /// The shared sampling loop of the grids: `locate(p, loc, hint)` of the concrete grid, then
  /// interpolation; hints are written back when `hints` is not null.
  template <class Locate>
  void sample_located(const Locate& locate, const Vec3* points, std::size_t n, Vec3* velocity,
                      Validity* validity, std::int64_t* hints) const {
    CellLocation loc;
    for (std::size_t i = 0; i < n; ++i) {
      if (locate(points[i], loc, hints ? hints[i] : -1)) {
        validity[i] = interpolate(loc, velocity[i]);
        if (hints) hints[i] = cell_index(loc.cell);
      } else {
        velocity[i].setZero();
        validity[i] = has_walls_ ? outside_validity(points[i], hints ? hints[i] : -1)
                                 : Validity::outside_domain;
      }
    }
  }

  GridDims dims_;
  std::vector<Vec3> vectors_;
  std::vector<int> iblank_;

 private:
  void classify_walls(const char* what);

  WallOptions wall_options_;
  double max_speed_ = 0;
  bool has_walls_ = false;
  // Per GridSide, one flag per boundary face, index cell[0] + boundary_cells[0] * cell[1].
  std::array<std::vector<std::uint8_t>, 6> walls_;
  std::array<std::size_t, 6> wall_counts_{};
  std::size_t hole_faces_ = 0;
};

/// A uniform grid: point (i, j, k) at origin + (i sx, j sy, k sz). O(1) point location; hints
/// are neither read nor written.
class UniformGridField final : public GridField {
 public:
  /// Throws InvalidInput when origin or spacing is not finite, a spacing is zero, or the
  /// GridField checks fail. A negative spacing (a flipped axis) is allowed.
  UniformGridField(GridDims dims, const Vec3& origin, const Vec3& spacing,
                   std::vector<Vec3> vectors, std::vector<int> iblank = {},
                   const WallOptions& walls = {});
  void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
              std::int64_t* hints = nullptr) const override;
  Bounds bounds() const override { return bounds_; }
  std::string describe() const override;
  /// False when `p` is outside the grid.
  bool locate(const Vec3& p, CellLocation& loc) const;
  Vec3 grid_point(const std::array<int, 3>& ijk) const override;
  /// The side on which `p` is farthest outside the grid (in space), and the boundary cell there
  /// nearest `p` (`hint` is not used).
  bool exit_face(const Vec3& p, std::int64_t hint, BoundaryFace& face) const override;

 private:
  Vec3 origin_, spacing_;
  Bounds bounds_;
};

/// A rectilinear grid: point (i, j, k) at (x[i], y[j], z[k]), dims taken from the array sizes.
/// Point location by binary search per axis, or O(1) when the hint's cell still holds the point.
class RectilinearGridField final : public GridField {
 public:
  /// Throws InvalidInput when a coordinate array has fewer than 2 values, is not finite or not
  /// strictly increasing, or the GridField checks fail.
  RectilinearGridField(std::vector<double> x, std::vector<double> y, std::vector<double> z,
                       std::vector<Vec3> vectors, std::vector<int> iblank = {},
                       const WallOptions& walls = {});
  void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
              std::int64_t* hints = nullptr) const override;
  Bounds bounds() const override { return bounds_; }
  std::string describe() const override;
  /// False when `p` is outside the grid. `hint` (or null) is a cell index to try first; a
  /// garbage value is ignored.
  bool locate(const Vec3& p, CellLocation& loc, std::int64_t hint = -1) const;
  Vec3 grid_point(const std::array<int, 3>& ijk) const override;
  /// As UniformGridField::exit_face.
  bool exit_face(const Vec3& p, std::int64_t hint, BoundaryFace& face) const override;

 private:
  std::array<std::vector<double>, 3> coords_;
  Bounds bounds_;
};

/// A curvilinear (structured) grid: one position per point. Point location walks from the hint's
/// cell (Newton inversion in the current cell, stepping to the neighbour on the side the solution
/// leaves [0, 1]^3, at most kMaxWalkSteps cells), and falls back to a uniform bucket grid over
/// the cells' bounding boxes (built once here) when there is no hint or the walk fails, e.g. at a
/// concave boundary. A point counts as outside only when no candidate cell of its bucket holds
/// it. Cells must not be inverted; degenerate (zero-volume) cells are skipped.
class CurvilinearGridField final : public GridField {
 public:
  static constexpr int kMaxWalkSteps = 32;

  /// `points` has ni * nj * nk positions, i fastest; all must be finite. Throws InvalidInput
  /// naming the first bad index otherwise, or when the GridField checks fail.
  CurvilinearGridField(GridDims dims, std::vector<Vec3> points, std::vector<Vec3> vectors,
                       std::vector<int> iblank = {}, const WallOptions& walls = {});
  /// Hints hold the last cell index of each point (-1: none) and are updated when a cell is
  /// found (kept when the point is outside, so it can come back cheaply).
  void sample(const Vec3* points, std::size_t n, Vec3* velocity, Validity* validity,
              std::int64_t* hints = nullptr) const override;
  Bounds bounds() const override { return bounds_; }
  std::string describe() const override;
  /// False when no cell holds `p`. `hint` as in sample(); out of range values are ignored.
  bool locate(const Vec3& p, CellLocation& loc, std::int64_t hint = -1) const;
  /// The 8 corners of cell (i, j, k) in VTK order: corner c is grid point (i, j, k) +
  /// geometry::kUnitCubeCorners[c], so geometry::trilinear(corners(cell), uvw) is the point at
  /// cell coordinates uvw. No range check; no orientation check (a left-handed grid gives
  /// negatively oriented cells). Thread-safe.
  geometry::HexCell corners(const std::array<int, 3>& cell) const;
  const std::vector<Vec3>& points() const { return points_; }
  Vec3 grid_point(const std::array<int, 3>& ijk) const override;
  /// With a hint: the boundary face at which the walk from the hinted cell is blocked (the side
  /// the Newton solution lies beyond, the farthest when several). Without a hint, or when the
  /// walk ends elsewhere (out of steps, no direction): the boundary face nearest `p` (its two
  /// triangles; faces of zero area, a collapsed boundary, are skipped).
  bool exit_face(const Vec3& p, std::int64_t hint, BoundaryFace& face) const override;
  /// The boundary face nearest `p` (as exit_face without a hint); false only for a NaN point.
  bool nearest_boundary_face(const Vec3& p, BoundaryFace& face) const;

 private:
  /// The cell walk of locate(). When it is blocked by the grid's boundary and `exit` is not
  /// null, *exit receives the face it was blocked at (left empty otherwise).
  bool walk(const Vec3& p, std::array<int, 3> cell, CellLocation& loc,
            std::optional<BoundaryFace>* exit = nullptr) const;
  void index_boundary_faces();  // fills boundary_faces_ ... face_bucket_faces_
  bool search_buckets(const Vec3& p, CellLocation& loc) const;
  bool try_cell(const Vec3& p, const std::array<int, 3>& cell, CellLocation& loc) const;

  std::vector<Vec3> points_;
  Bounds bounds_;
  double tolerance_ = 0;  // spatial slack for bounding-box tests, ~1e-10 of the extent
  // The bucket grid: buckets_ per axis over bounds_, CSR lists of cell indices.
  std::array<int, 3> buckets_{1, 1, 1};
  Vec3 bucket_size_ = Vec3::Ones();
  std::vector<std::uint32_t> bucket_start_;
  std::vector<std::uint32_t> bucket_cells_;
  std::vector<Vec3> cell_lo_, cell_hi_;  // per-cell bounding boxes
  // Boundary faces of non-zero area, their outward unit normals, and a bucket grid of cubes of
  // side face_bucket_size_ from bounds_.lo listing (CSR) the faces whose box meets each bucket,
  // for nearest_boundary_face().
  std::vector<BoundaryFace> boundary_faces_;
  std::vector<Vec3> face_normal_;
  std::vector<Vec3> face_lo_, face_hi_;  // boxes
  std::array<int, 3> face_buckets_{1, 1, 1};
  double face_bucket_size_ = 1;
  std::vector<std::uint32_t> face_bucket_start_, face_bucket_faces_;
};

}  // namespace bubbles::flow
