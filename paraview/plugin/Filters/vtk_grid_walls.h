#pragma once
// The walls of structured Input data (docs/paraview.md, "Walls"): the library's own grid fields
// (flow/grid_field.h) built from the VTK points and vectors, so that the boundary faces at rest
// (WallOptions) become the same geometry::Obstacle of kind wall as in `bubbles run`
// (flow::wall_obstacle, docs/lifecycle.md "Walls of gridded data as obstacles"). Nothing here
// re-implements walls: it only translates vtkImageData, vtkRectilinearGrid and vtkStructuredGrid
// (and multiblocks of them) into flow::UniformGridField, RectilinearGridField,
// CurvilinearGridField and flow::MultiBlockField.
#include <array>
#include <memory>
#include <string>

#include "flow/field.h"
#include "geometry/obstacle.h"

class vtkDataObject;

namespace bubbles::paraview {

struct WallSettings {
  /// WallOptions::wall_speed_fraction: a boundary face whose 4 points' speeds are all below this
  /// fraction of the largest speed is a wall; 0 turns the rule off. Finite and >= 0.
  double speed_fraction = 1e-3;
  /// WallOptions::wall_sides: whole boundaries that are walls, i-, i+, j-, j+, k-, k+.
  std::array<bool, 6> sides{};
  /// WallOptions::blanked_walls: the faces between live cells and cells with a hidden point are
  /// walls (the IBLANK hole's faces, docs/paraview.md "Blanked points").
  bool blanked_walls = true;
};

struct GridWalls {
  /// The grid field (one grid, or a multi-block field of the structured leaves) whose walls these
  /// are, for classifying points in no cell (a point that left through a wall is
  /// inside_obstacle); null when there are no walls.
  std::shared_ptr<const flow::VectorField> grid;
  /// flow::wall_obstacle(*grid), named "walls"; null when there are no walls.
  std::shared_ptr<const geometry::Obstacle> obstacle;
  int blocks = 0;  ///< structured blocks read (leaves of another type, or flat, are skipped)
};

/// The walls of `input` with the point vectors `array` (the filter's Vectors): every leaf that
/// is a vtkImageData (axis-aligned, or any orientation through its points), vtkRectilinearGrid
/// or vtkStructuredGrid with at least 2 points along each axis is one grid; other leaves (and
/// leaves without the array or with non-finite vectors, which the flow field itself reports)
/// have no walls. A point hidden by the point ghost array (HIDDENPOINT), or whose every cell is
/// hidden (HIDDENCELL, as ParaView's PLOT3D reader marks each cell with an IBLANK 0 corner), is
/// the grid's iblank 0 and its vectors may be NaN; with settings.blanked_walls the faces of such
/// holes are walls. A lone hidden cell, all of whose corners have a live cell, blanks no point
/// and makes no wall: the library's iblank is per point, and blanking its 8 points would grow the
/// hole by a layer of cells (the flow field still reports it blanked). Throws InvalidInput for a
/// bad speed fraction, and, naming the block, for data the library's grid refuses (a rectilinear
/// axis not strictly increasing, non-finite points): the message says to turn Wall Obstacles off
/// for such data. Builds the grids' locators and the obstacle's AABB tree: call once per run.
GridWalls grid_walls(vtkDataObject* input, const std::string& array, const WallSettings& settings);

}  // namespace bubbles::paraview
