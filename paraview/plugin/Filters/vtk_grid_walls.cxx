#include "vtk_grid_walls.h"

#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>

#include <cmath>
#include <vector>

#include "flow/grid_field.h"
#include "flow/grid_walls.h"
#include "flow/multiblock_field.h"
#include "geometry/exceptions.h"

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

// Whether every component of the array is finite (the field's own check names the point).
bool finite(vtkDataArray* array) {
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
    for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      if (!std::isfinite(array->GetComponent(i, c))) return false;
  return true;
}

// One structured leaf as the library's grid field with the walls' options; null for a leaf of
// another type, without the array, with non-finite vectors (VtkVectorField reports those), or
// flat (a grid field needs 2 points along each axis).
std::unique_ptr<flow::GridField> grid_of(vtkDataSet* ds, const std::string& array,
                                         const flow::WallOptions& walls) {
  vtkDataArray* vectors = ds->GetPointData()->GetArray(array.c_str());
  if (vectors == nullptr || vectors->GetNumberOfComponents() != 3 || !finite(vectors))
    return nullptr;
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
                                                      point_vectors(vectors), std::vector<int>{},
                                                      walls);
    }
    // An oriented image: its points are a curvilinear grid.
    return std::make_unique<flow::CurvilinearGridField>(
        gd, dataset_points(ds), point_vectors(vectors), std::vector<int>{}, walls);
  }
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds)) {
    std::array<std::vector<double>, 3> c;
    vtkDataArray* axes[3] = {rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates()};
    for (int a = 0; a < 3; ++a) {
      if (axes[a] == nullptr || axes[a]->GetNumberOfTuples() != dims[a]) return nullptr;
      for (int i = 0; i < dims[a]; ++i) c[a].push_back(axes[a]->GetComponent(i, 0));
    }
    return std::make_unique<flow::RectilinearGridField>(c[0], c[1], c[2], point_vectors(vectors),
                                                        std::vector<int>{}, walls);
  }
  return std::make_unique<flow::CurvilinearGridField>(
      gd, dataset_points(ds), point_vectors(vectors), std::vector<int>{}, walls);
}

}  // namespace

GridWalls grid_walls(vtkDataObject* input, const std::string& array, const WallSettings& settings) {
  if (!(std::isfinite(settings.speed_fraction) && settings.speed_fraction >= 0))
    throw InvalidInput("Wall Speed Fraction must be finite and >= 0, got " +
                       std::to_string(settings.speed_fraction));
  flow::WallOptions walls;
  walls.wall_speed_fraction = settings.speed_fraction;
  walls.wall_sides = settings.sides;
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
