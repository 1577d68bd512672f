#include "vtk_inputs.h"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkCleanPolyData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSet.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkGenericCell.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "flow/seeds.h"
#include "geometry/exceptions.h"

namespace bubbles::paraview {

namespace {

std::vector<vtkDataSet*> leaves(vtkDataObject* data) {
  std::vector<vtkDataSet*> out;
  if (auto* ds = vtkDataSet::SafeDownCast(data)) {
    out.push_back(ds);
  } else if (auto* cd = vtkCompositeDataSet::SafeDownCast(data)) {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(cd->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject())) out.push_back(leaf);
  }
  return out;
}

bool has_3d_cells(vtkDataSet* ds) {
  for (vtkIdType c = 0; c < ds->GetNumberOfCells(); ++c)
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(ds->GetCellType(c))) == 3)
      return true;
  return false;
}

void add_cells(vtkDataSet* ds, std::size_t leaf, std::vector<geometry::HexCell>& out) {
  // Voxel corners are in (i, j, k) bit order (i + 2j + 4k); a HexCell's are the table's.
  const auto voxel_point = [](int corner) {
    const auto& uvw = geometry::kUnitCubeCorners[static_cast<std::size_t>(corner)];
    return uvw[0] + 2 * uvw[1] + 4 * uvw[2];
  };
  for (vtkIdType c = 0; c < ds->GetNumberOfCells(); ++c) {
    const int type = ds->GetCellType(c);
    if (type != VTK_HEXAHEDRON && type != VTK_VOXEL) {
      vtkCell* cell = ds->GetCell(c);
      throw InvalidInput("Seeds: cell " + std::to_string(c) +
                         (leaf > 0 ? " of block " + std::to_string(leaf) : std::string()) +
                         " is a " + cell->GetClassName() +
                         ", not a hexahedron; seed cells must be hexahedra (or voxels), or "
                         "set Seed Type to Points to seed a cube at every point");
    }
    vtkCell* cell = ds->GetCell(c);
    geometry::HexCell hex;
    for (int k = 0; k < 8; ++k) {
      double p[3];
      ds->GetPoint(cell->GetPointId(type == VTK_VOXEL ? voxel_point(k) : k), p);
      hex.corners[k] = geometry::Vec3(p[0], p[1], p[2]);
    }
    out.push_back(hex);
  }
}

void add_points(vtkDataSet* ds, std::vector<geometry::Vec3>& centres) {
  for (vtkIdType i = 0; i < ds->GetNumberOfPoints(); ++i) {
    double p[3];
    ds->GetPoint(i, p);
    centres.emplace_back(p[0], p[1], p[2]);
  }
}

}  // namespace

std::vector<geometry::HexCell> seeds_from_vtk(vtkDataObject* data, const SeedOptions& options) {
  const std::vector<vtkDataSet*> blocks = leaves(data);
  if (blocks.empty()) throw InvalidInput("Seeds: no seed data (connect a dataset to Seeds)");
  SeedMode mode = options.mode;
  if (mode == SeedMode::automatic) {
    mode = SeedMode::points;
    for (vtkDataSet* ds : blocks)
      if (has_3d_cells(ds)) mode = SeedMode::cells;
  }
  std::vector<geometry::HexCell> seeds;
  if (mode == SeedMode::cells) {
    for (std::size_t b = 0; b < blocks.size(); ++b) add_cells(blocks[b], b, seeds);
  } else {
    if (!(std::isfinite(options.size) && options.size > 0))
      throw InvalidInput("Seeds: Seed Size must be finite and > 0, got " +
                         std::to_string(options.size));
    std::vector<geometry::Vec3> centres;
    for (vtkDataSet* ds : blocks) add_points(ds, centres);
    // Exact duplicates seeded once, keeping the order of first appearance.
    std::vector<std::size_t> order(centres.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](std::size_t i) {
      return std::make_tuple(centres[i].x(), centres[i].y(), centres[i].z());
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    std::vector<char> keep(centres.size(), 0);
    for (std::size_t k = 0; k < order.size(); ++k)
      if (k == 0 || key(order[k]) != key(order[k - 1])) keep[order[k]] = 1;
    for (std::size_t i = 0; i < centres.size(); ++i) {
      if (!keep[i]) continue;
      flow::BoxSeed box;  // the same cube as a scene's {"type": "box"} seed
      box.centre = centres[i];
      box.size = geometry::Vec3::Constant(options.size);
      seeds.push_back(flow::seed_box(box));
    }
  }
  if (seeds.empty())
    throw InvalidInput(mode == SeedMode::cells ? "Seeds: the seed data has no cells"
                                               : "Seeds: the seed data has no points");
  return seeds;
}

std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles_from_vtk(vtkDataObject* data) {
  std::vector<std::shared_ptr<const geometry::Obstacle>> out;
  if (data == nullptr) return out;
  const std::vector<vtkDataSet*> blocks = leaves(data);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    vtkDataSet* ds = blocks[b];
    if (ds->GetNumberOfCells() == 0) continue;
    vtkSmartPointer<vtkPolyData> surface = vtkPolyData::SafeDownCast(ds);
    if (!surface) {  // a volume mesh: its outer surface
      auto extract = vtkSmartPointer<vtkDataSetSurfaceFilter>::New();
      extract->SetInputData(ds);
      extract->Update();
      surface = extract->GetOutput();
    }
    auto triangles = vtkSmartPointer<vtkTriangleFilter>::New();
    triangles->SetInputData(surface);
    triangles->PassVertsOff();
    triangles->PassLinesOff();
    auto clean = vtkSmartPointer<vtkCleanPolyData>::New();
    clean->SetInputConnection(triangles->GetOutputPort());
    clean->PointMergingOn();
    clean->SetTolerance(0);
    clean->Update();
    vtkPolyData* mesh = clean->GetOutput();
    std::vector<geometry::Vec3> positions(mesh->GetNumberOfPoints());
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) {
      double p[3];
      mesh->GetPoint(i, p);
      positions[i] = geometry::Vec3(p[0], p[1], p[2]);
    }
    std::vector<geometry::Tri> tris;
    vtkCellArray* polys = mesh->GetPolys();
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
      if (npts == 3)
        tris.push_back(
            {static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2])});
    const std::string name = "Obstacles block " + std::to_string(b);
    if (tris.empty())
      throw InvalidInput(name + ": no polygons (obstacles must be closed surfaces)");
    geometry::ObstacleOptions options;
    options.reorient = true;
    out.push_back(
        std::make_shared<geometry::Obstacle>(name, std::move(positions), std::move(tris), options));
  }
  return out;
}

}  // namespace bubbles::paraview
