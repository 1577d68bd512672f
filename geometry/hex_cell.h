#pragma once
// A hexahedral seed cell: 8 corners in VTK_HEXAHEDRON order.
//
//        7-------6        corner  (u,v,w) in the unit cube
//       /|      /|        0 (0,0,0)  1 (1,0,0)  2 (1,1,0)  3 (0,1,0)
//      4-------5 |        4 (0,0,1)  5 (1,0,1)  6 (1,1,1)  7 (0,1,1)
//      | 3-----|-2
//      |/      |/         faces (outward, counter-clockwise seen from outside), VTK order:
//      0-------1          {0,4,7,3} {1,2,6,5} {0,1,5,4} {3,7,6,2} {0,3,2,1} {4,5,6,7}
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "geometry/types.h"

namespace bubbles::geometry {

struct HexCell {
  std::array<Vec3, 8> corners;
};

/// The unit-cube position (u, v, w) of each corner, in VTK_HEXAHEDRON order (the diagram above).
/// The project's one corner order: every cell, grid cell and corner loop indexes corners by it.
inline constexpr std::array<std::array<int, 3>, 8> kUnitCubeCorners = {
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};

/// The corner of kUnitCubeCorners at (u, v, w), each 0 or 1; -1 for any other argument.
/// Constant-evaluable; thread-safe.
constexpr int unit_cube_corner(int u, int v, int w) {
  for (int i = 0; i < 8; ++i) {
    const auto& c = kUnitCubeCorners[static_cast<std::size_t>(i)];
    if (c[0] == u && c[1] == v && c[2] == w) return i;
  }
  return -1;
}

/// Corner indices of the 12 hex edges, VTK order.
inline constexpr std::array<std::array<int, 2>, 12> kHexEdges = {{{0, 1},
                                                                  {1, 2},
                                                                  {2, 3},
                                                                  {3, 0},
                                                                  {4, 5},
                                                                  {5, 6},
                                                                  {6, 7},
                                                                  {7, 4},
                                                                  {0, 4},
                                                                  {1, 5},
                                                                  {2, 6},
                                                                  {3, 7}}};
/// Corner indices of the 6 faces, VTK order, outward orientation.
inline constexpr std::array<std::array<int, 4>, 6> kHexFaces = {
    {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}};

/// Why a cell cannot carry a bubble.
enum class CellDefect : std::uint8_t {
  none,
  degenerate,  ///< bounding volume below `degenerate_tolerance` * (bbox diagonal)^3
  inverted,    ///< negative orientation: the bounding volume has negative signed volume
  twisted,     ///< the faces of the control mesh intersect each other (exact CGAL test)
};

struct CellCheck {
  CellDefect defect = CellDefect::none;
  double volume = 0;    ///< signed volume of the bounding volume (control polyhedron)
  std::string message;  ///< empty when defect == none
  bool ok() const { return defect == CellDefect::none; }
};

struct CellCheckOptions {
  /// A cell is degenerate when |volume| < degenerate_tolerance * diagonal^3.
  double degenerate_tolerance = 1e-9;
};

/// Classifies the cell. The twisted test is exact (CGAL predicates on the 48 control triangles).
CellCheck check_cell(const HexCell& cell, const CellCheckOptions& options = {});

/// Throws InvalidCell with `check_cell`'s message when the cell has a defect.
void require_valid_cell(const HexCell& cell, const CellCheckOptions& options = {});

/// The axis-aligned unit cube [0,1]^3 (corner i at the (u,v,w) of the diagram above).
HexCell unit_cube();

/// The trilinear weights of the 8 corners at (u, v, w), in corner order (kUnitCubeCorners):
/// weight i is the product, over the three axes, of the coordinate where corner i's row of the
/// table has a 1 and of one minus it where it has a 0. Any finite (u, v, w) (outside [0, 1]^3 the
/// map extrapolates); the weights sum to 1 up to rounding, and at a corner of the unit cube they
/// are exactly 1 there and 0 elsewhere. Inline because gridded fields call it once per sample on
/// their hot path. Pure; thread-safe.
inline std::array<double, 8> trilinear_weights(double u, double v, double w) {
  // The four (u, v) products in the order the corners of a face w = const go round.
  const double a0 = (1 - u) * (1 - v), a1 = u * (1 - v), a2 = u * v, a3 = (1 - u) * v;
  return {a0 * (1 - w), a1 * (1 - w), a2 * (1 - w), a3 * (1 - w), a0 * w, a1 * w, a2 * w, a3 * w};
}

/// The cell's trilinear map, the project's one: the sum of trilinear_weights(u, v, w)[i] *
/// corners[i], in corner order, so that anything blended with the same weights (a grid's vectors)
/// is isoparametric with the positions. Any finite (u, v, w) ([0, 1]^3 is the cell itself); a
/// corner of the unit cube maps exactly to that corner. Pure; thread-safe; never throws.
Vec3 trilinear(const HexCell& cell, double u, double v, double w);
/// As trilinear(cell, uvw.x(), uvw.y(), uvw.z()).
Vec3 trilinear(const HexCell& cell, const Vec3& uvw);

/// Result of invert_trilinear().
struct TrilinearInverse {
  bool converged = false;          ///< Newton converged (|step| below ~1e-13, or 1e-9 when slow)
  Vec3 uvw = Vec3::Constant(0.5);  ///< the solution, or the last iterate when not converged
};

/// The inverse of trilinear(): solves trilinear(cell, uvw) = p for uvw by Newton's method from
/// the cell centre, at most `max_iterations` steps. Iterates are kept within [-3, 4]^3, so for a
/// point outside the cell the result still says on which side it lies (grid cell walks use
/// this). Not converged when the Jacobian is singular (a degenerate cell), `p` is not finite or
/// the iteration stalls. Never throws; pure; thread-safe.
TrilinearInverse invert_trilinear(const HexCell& cell, const Vec3& p, int max_iterations = 30);

/// Kinds of random cell used by tests and the fairing study. The values are part of the seed
/// (same seed and kind, same cell), so new kinds are appended.
enum class CellKind : std::uint8_t {
  convex = 0,   ///< unit cube, corners jittered by up to 0.15, random rotation and scale
  concave = 1,  ///< jittered cube with one or two corners pushed 25-45% toward the centre
  thin = 2,     ///< jittered box flattened to 3-10% thickness along one axis
  twisted = 3,  ///< top face rotated by 25-70 degrees about the cell axis (valid, strongly non-planar)
  needle = 4,   ///< jittered box 20-50 times longer than it is wide along one axis
  sheared = 5,  ///< parallelepiped: top face slid by 30-60 degrees of shear in a random direction
  reflex = 6,   ///< one hex edge pushed past the diagonal: a valley edge whose interior dihedral is
                ///< 190-210 degrees (the cross-section is a dart; past about 215 degrees the
                ///< face centres leave their faces and the cell has no kernel)
  slab = 7,     ///< jittered box flattened to 1-5% thickness along one axis
  concave_two = 8,  ///< jittered cube with exactly two corners pushed 20-60% toward the centre
};
/// Every kind, in enum order.
inline constexpr std::array<CellKind, 9> kCellKinds = {
    CellKind::convex, CellKind::concave, CellKind::thin,  CellKind::twisted,    CellKind::needle,
    CellKind::sheared, CellKind::reflex,  CellKind::slab, CellKind::concave_two};
/// "convex", "concave", "thin", "twisted", "needle", "sheared", "reflex", "slab", "concave-two".
std::string_view to_string(CellKind kind);
/// Parses a name of `to_string`; throws InvalidInput otherwise.
CellKind parse_cell_kind(std::string_view name);

/// A random cell of the given kind, reproducible from `seed` (same seed, same cell, any platform).
HexCell random_cell(CellKind kind, std::uint64_t seed);

/// Named presets for the command line: "cube", "concave", "twisted", "thin", "random"
/// (random uses `seed` and a random kind). Throws InvalidInput on an unknown name.
HexCell preset_cell(std::string_view name, std::uint64_t seed = 1);

/// Parses 24 whitespace- or comma-separated numbers (corner 0 x y z, corner 1 x y z, ...).
/// `source` names the input in error messages. Throws InvalidInput naming the offending number
/// by its position (its text is not quoted: the input may be any file).
HexCell parse_cell(std::string_view text, std::string_view source);

}  // namespace bubbles::geometry
