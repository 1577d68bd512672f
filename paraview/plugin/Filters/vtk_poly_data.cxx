#include "vtk_poly_data.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <string>
#include <vector>

#include "geometry/exceptions.h"

namespace bubbles::paraview {

namespace {

int vtk_type(io::VtkType t) {
  switch (t) {
    case io::VtkType::float32:
      return VTK_TYPE_FLOAT32;
    case io::VtkType::float64:
      return VTK_TYPE_FLOAT64;
    case io::VtkType::int32:
      return VTK_TYPE_INT32;
    case io::VtkType::int64:
      return VTK_TYPE_INT64;
  }
  return VTK_TYPE_FLOAT64;
}

vtkSmartPointer<vtkDataArray> to_vtk_array(const io::DataArray& a, std::size_t tuples,
                                           const char* where) {
  if (a.tuples() != tuples)
    throw InvalidInput(std::string("to_vtk_poly_data: ") + where + " array '" + a.name + "' has " +
                       std::to_string(a.tuples()) + " tuples for " + std::to_string(tuples));
  vtkSmartPointer<vtkDataArray> out;
  out.TakeReference(vtkDataArray::CreateDataArray(vtk_type(a.type)));
  out->SetName(a.name.c_str());
  out->SetNumberOfComponents(a.components);
  out->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  const vtkIdType n = static_cast<vtkIdType>(tuples) * a.components;
  switch (a.type) {
    case io::VtkType::int64: {
      auto* p = static_cast<vtkTypeInt64*>(out->GetVoidPointer(0));
      for (vtkIdType k = 0; k < n; ++k) p[k] = a.integers[k];
      break;
    }
    case io::VtkType::int32: {
      auto* p = static_cast<vtkTypeInt32*>(out->GetVoidPointer(0));
      for (vtkIdType k = 0; k < n; ++k) p[k] = static_cast<vtkTypeInt32>(a.integers[k]);
      break;
    }
    case io::VtkType::float32: {
      auto* p = static_cast<vtkTypeFloat32*>(out->GetVoidPointer(0));
      for (vtkIdType k = 0; k < n; ++k) p[k] = static_cast<vtkTypeFloat32>(a.reals[k]);
      break;
    }
    case io::VtkType::float64: {
      auto* p = static_cast<vtkTypeFloat64*>(out->GetVoidPointer(0));
      for (vtkIdType k = 0; k < n; ++k) p[k] = a.reals[k];
      break;
    }
  }
  return out;
}

// The cells of `lists` (each a list of point indices) as a vtkCellArray.
template <class Lists>
vtkSmartPointer<vtkCellArray> cells(const Lists& lists) {
  vtkIdType total = 0;
  for (const auto& c : lists) total += static_cast<vtkIdType>(c.size());
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(lists.size()) + 1);
  connectivity->SetNumberOfValues(total);
  vtkIdType* off = offsets->GetPointer(0);
  vtkIdType* conn = connectivity->GetPointer(0);
  vtkIdType at = 0;
  off[0] = 0;
  for (std::size_t c = 0; c < lists.size(); ++c) {
    for (const int v : lists[c]) conn[at++] = v;
    off[c + 1] = at;
  }
  auto out = vtkSmartPointer<vtkCellArray>::New();
  out->SetData(offsets, connectivity);
  return out;
}

}  // namespace

vtkSmartPointer<vtkPolyData> to_vtk_poly_data(const io::PolyData& data) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(data.points.size()));
  double* xyz = static_cast<double*>(points->GetVoidPointer(0));
  for (std::size_t v = 0; v < data.points.size(); ++v)
    for (int c = 0; c < 3; ++c) xyz[3 * v + c] = data.points[v][c];
  out->SetPoints(points);
  if (!data.lines.empty()) out->SetLines(cells(data.lines));
  if (!data.triangles.empty()) out->SetPolys(cells(data.triangles));
  if (!data.strips.empty()) out->SetStrips(cells(data.strips));
  for (const io::DataArray& a : data.point_data)
    out->GetPointData()->AddArray(to_vtk_array(a, data.points.size(), "point"));
  for (const io::DataArray& a : data.cell_data)
    out->GetCellData()->AddArray(to_vtk_array(a, data.n_cells(), "cell"));
  if (!data.active_scalars.empty())
    out->GetPointData()->SetActiveScalars(data.active_scalars.c_str());
  if (!data.active_normals.empty())
    out->GetPointData()->SetActiveNormals(data.active_normals.c_str());
  return out;
}

}  // namespace bubbles::paraview
