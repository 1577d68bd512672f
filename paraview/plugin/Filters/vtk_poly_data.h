#pragma once
// io::PolyData (what `bubbles run` writes as .vtp, io/vtk_xml.h) as a vtkPolyData, so that the
// filter's outputs are built by the same code as the command line's files and carry the same
// arrays with the types VTK's own .vtp reader gives them (docs/paraview.md, "One path").
#include <vtkSmartPointer.h>

#include "io/vtk_xml.h"

class vtkPolyData;

namespace bubbles::paraview {

/// `data` as a vtkPolyData: double points, the lines then the triangles then the strips (VTK's
/// cell order, which io::PolyData's cell arrays follow), every point and cell array under its
/// name with its components and the VTK type of its io::VtkType (VTK_TYPE_FLOAT32, _FLOAT64,
/// _INT32, _INT64), and the active scalars and normals. Copies every value. Throws InvalidInput
/// when an array's tuple count is not the point (or cell) count. Thread-safe for distinct data.
vtkSmartPointer<vtkPolyData> to_vtk_poly_data(const io::PolyData& data);

}  // namespace bubbles::paraview
