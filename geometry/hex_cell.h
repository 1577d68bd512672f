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
#include <cstdint>
#include <string>
#include <string_view>

#include "geometry/types.h"

namespace bubbles::geometry {

struct HexCell {
  std::array<Vec3, 8> corners;
};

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

/// Maps (u,v,w) in [0,1]^3 through the cell's trilinear map.
Vec3 trilinear(const HexCell& cell, double u, double v, double w);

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
/// `source` names the input in error messages. Throws InvalidInput naming the offending token.
HexCell parse_cell(std::string_view text, std::string_view source);

}  // namespace bubbles::geometry
