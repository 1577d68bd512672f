#include "vtk_grid_walls.h"

#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "flow/grid_field.h"
#include "flow/grid_walls.h"
#include "flow/multiblock_field.h"
#include "geometry/exceptions.h"
#include "vtk_vector_field.h"

namespace bubbles::paraview {

namespace {

std::vector<flow::Vec3> point_vectors(vtkDataArray* array) {
  std::vector<flow::Vec3> v(static_cast<std::size_t>(array->GetNumberOfTuples()));
  double t[3];
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i) {
    array->GetTuple(i, t);
    v[static_cast<std::size_t>(i)] = flow::Vec3(t[0], t[1], t[2]);
  }
  return v;
}

std::vector<flow::Vec3> dataset_points(vtkDataSet* ds) {
  std::vector<flow::Vec3> p(static_cast<std::size_t>(ds->GetNumberOfPoints()));
  double x[3];
  for (vtkIdType i = 0; i < ds->GetNumberOfPoints(); ++i) {
    ds->GetPoint(i, x);
    p[static_cast<std::size_t>(i)] = flow::Vec3(x[0], x[1], x[2]);
  }
  return p;
}

// The leaf's iblank (flow/grid_field.h; empty when no point is blanked): 0 at a point hidden by
// the point ghost array (HIDDENPOINT: vtkStructuredGrid::BlankPoint), or whose every cell is
// hidden (HIDDENCELL: ParaView's PLOT3D reader hides each cell with an IBLANK 0 corner and hides
// no point), so the library's cells with a blanked corner are exactly the hidden ones there. A
// lone hidden cell among live points blanks no point (docs/paraview.md, "Blanked points").
std::vector<int> iblank_of(vtkDataSet* ds, const int dims[3]) {
  const vtkIdType n = ds->GetNumberOfPoints();
  const auto points = hidden_entries(ds->GetPointData(), n, vtkDataSetAttributes::HIDDENPOINT);
  const auto cells =
      hidden_entries(ds->GetCellData(), ds->GetNumberOfCells(), vtkDataSetAttributes::HIDDENCELL);
  if (points.empty() && cells.empty()) return {};
  std::vector<int> iblank(static_cast<std::size_t>(n), cells.empty() ? 1 : 0);
  if (!cells.empty()) {
    // A point is live when any of its cells is (cell (i, j, k) has corners (i..i+1, ...)).
    const int cx = dims[0] - 1, cy = dims[1] - 1, cz = dims[2] - 1;
    for (int k = 0; k < cz; ++k)
      for (int j = 0; j < cy; ++j)
        for (int i = 0; i < cx; ++i) {
          if (cells[static_cast<std::size_t>(i) +
                    static_cast<std::size_t>(cx) * (j + static_cast<std::size_t>(cy) * k)])
            continue;
          for (int c = 0; c < 8; ++c)
            iblank[static_cast<std::size_t>(i + (c & 1)) +
                   static_cast<std::size_t>(dims[0]) *
                       (j + ((c >> 1) & 1) + static_cast<std::size_t>(dims[1]) * (k + (c >> 2)))] =
                1;
        }
  }
  for (std::size_t p = 0; p < points.size(); ++p)
    if (points[p]) iblank[p] = 0;
  if (std::find(iblank.begin(), iblank.end(), 0) == iblank.end()) iblank.clear();
  return iblank;
}

// Whether every component of the array is finite at the points not blanked (the field's own
// check names the point; blanked data may be NaN).
bool finite(vtkDataArray* array, const std::vector<int>& iblank) {
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i) {
    if (!iblank.empty() && iblank[static_cast<std::size_t>(i)] == 0) continue;
    for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      if (!std::isfinite(array->GetComponent(i, c))) return false;
  }
  return true;
}

// One structured leaf as the library's grid field with the walls' options; null for a leaf of
// another type, without the array, with non-finite vectors (VtkVectorField reports those), or
// flat (a grid field needs 2 points along each axis).
std::unique_ptr<flow::GridField> grid_of(vtkDataSet* ds, const std::string& array,
                                         const flow::WallOptions& walls) {
  vtkDataArray* vectors = ds->GetPointData()->GetArray(array.c_str());
  if (vectors == nullptr || vectors->GetNumberOfComponents() != 3) return nullptr;
  int dims[3] = {0, 0, 0};
  if (auto* img = vtkImageData::SafeDownCast(ds)) {
    img->GetDimensions(dims);
  } else if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds)) {
    rg->GetDimensions(dims);
  } else if (auto* sg = vtkStructuredGrid::SafeDownCast(ds)) {
    sg->GetDimensions(dims);
  } else {
    return nullptr;
  }
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2) return nullptr;
  std::vector<int> iblank = iblank_of(ds, dims);
  if (!finite(vectors, iblank)) return nullptr;
  const flow::GridDims gd{dims[0], dims[1], dims[2]};
  if (auto* img = vtkImageData::SafeDownCast(ds)) {
    vtkMatrix3x3* direction = img->GetDirectionMatrix();
    if (direction == nullptr || direction->IsIdentity()) {
      // Point (i, j, k) of the extent is at origin + (extent start + (i, j, k)) * spacing.
      const int* e = img->GetExtent();
      const double* o = img->GetOrigin();
      const double* s = img->GetSpacing();
      const flow::Vec3 origin(o[0] + e[0] * s[0], o[1] + e[2] * s[1], o[2] + e[4] * s[2]);
      return std::make_unique<flow::UniformGridField>(gd, origin, flow::Vec3(s[0], s[1], s[2]),
                                                      point_vectors(vectors), std::move(iblank),
                                                      walls);
    }
    // An oriented image: its points are a curvilinear grid.
    return std::make_unique<flow::CurvilinearGridField>(
        gd, dataset_points(ds), point_vectors(vectors), std::move(iblank), walls);
  }
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds)) {
    std::array<std::vector<double>, 3> c;
    vtkDataArray* axes[3] = {rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates()};
    for (int a = 0; a < 3; ++a) {
      if (axes[a] == nullptr || axes[a]->GetNumberOfTuples() != dims[a]) return nullptr;
      for (int i = 0; i < dims[a]; ++i) c[a].push_back(axes[a]->GetComponent(i, 0));
    }
    bool increasing = true;
    for (int a = 0; a < 3; ++a)
      for (int i = 1; i < dims[a]; ++i) increasing = increasing && c[a][i] > c[a][i - 1];
    if (increasing)
      return std::make_unique<flow::RectilinearGridField>(c[0], c[1], c[2], point_vectors(vectors),
                                                          std::move(iblank), walls);
    // Coordinates that decrease along an axis (VTK draws such a grid): only the library's
    // rectilinear grid needs increasing axes, so the walls come from its curvilinear grid
    // through the same points.
  }
  return std::make_unique<flow::CurvilinearGridField>(
      gd, dataset_points(ds), point_vectors(vectors), std::move(iblank), walls);
}

}  // namespace

GridWalls grid_walls(vtkDataObject* input, const std::string& array, const WallSettings& settings) {
  if (!(std::isfinite(settings.speed_fraction) && settings.speed_fraction >= 0))
    throw InvalidInput("Wall Speed Fraction must be finite and >= 0, got " +
                       std::to_string(settings.speed_fraction));
  flow::WallOptions walls;
  walls.wall_speed_fraction = settings.speed_fraction;
  walls.wall_sides = settings.sides;
  walls.blanked_walls = settings.blanked_walls;
  std::vector<vtkDataSet*> leaves;
  if (auto* ds = vtkDataSet::SafeDownCast(input)) {
    leaves.push_back(ds);
  } else if (auto* composite = vtkCompositeDataSet::SafeDownCast(input)) {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject())) leaves.push_back(leaf);
  }
  std::vector<std::unique_ptr<flow::GridField>> grids;
  for (std::size_t b = 0; b < leaves.size(); ++b) {
    try {
      if (auto grid = grid_of(leaves[b], array, walls)) grids.push_back(std::move(grid));
    } catch (const InvalidInput& e) {
      throw InvalidInput("Input: the walls of " +
                         (leaves.size() > 1 ? "block " + std::to_string(b) + " (" : std::string()) +
                         leaves[b]->GetClassName() + (leaves.size() > 1 ? ")" : "") + ": " +
                         e.what() + "; turn Wall Obstacles off to run without walls");
    }
  }
  GridWalls out;
  out.blocks = static_cast<int>(grids.size());
  if (grids.empty()) return out;
  std::shared_ptr<const flow::VectorField> grid;
  if (grids.size() == 1)
    grid = std::shared_ptr<const flow::GridField>(std::move(grids.front()));
  else
    grid = std::make_shared<const flow::MultiBlockField>(std::move(grids));
  out.obstacle = flow::wall_obstacle(*grid);
  if (out.obstacle) out.grid = std::move(grid);
  return out;
}

}  // namespace bubbles::paraview
