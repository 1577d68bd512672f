#pragma once
// The filter's outputs built from a cached run: the bubbles of one step as triangle meshes, and
// the traces (streamlines, ribbons, tubes, flow/traces.h) of the bubbles up to that step.
#include <vtkSmartPointer.h>

#include "bubble_run.h"
#include "geometry/surface.h"

class vtkPolyData;

namespace bubbles::paraview {

/// The live bubbles of one step, in bubble order, each with its own points and triangles
/// (geometry::surface_triangles: vertex_count(depth) points and triangle_count(depth) triangles
/// for a uniform bubble, more for one refined by options.adaptive), built by the builder of
/// `bubbles run`'s .vtp files (io::BubblePolyDataBuilder), so with its point arrays and their
/// types: bubble_id, parent_id (Int64), erosions (Int32), volume, relative_volume, speed,
/// surface_volume (Float64, the bubble's values on each of its vertices) and Normals (Float32,
/// the active normals); the active scalars are relative_volume. Surfaces are built in parallel
/// (oneTBB, one workspace per thread) by flow::bubble_surface. `must_break` counts the bubbles
/// whose surface is the unfaired control surface (SurfaceStatus::must_break: not star-shaped,
/// degenerate or inverted). Throws InvalidInput for bad options.
vtkSmartPointer<vtkPolyData> bubble_surfaces(const flow::RecordedStep& bubbles,
                                             const geometry::SurfaceOptions& options,
                                             int& must_break);

struct TraceSettings {
  bool streamlines = true;  ///< the 8 corner paths of every bubble
  int ribbon_edge = -1;     ///< hex edge 0..11 (geometry::kHexEdges) of a ribbon; -1: none
  int tube_face = -1;       ///< hex face 0..5 (geometry::kHexFaces) of a tube; -1: none
};

/// The traces of every bubble of this rank alive at some step <= `step`, from its birth to
/// `step` (or its end): polylines and triangles, the pieces `bubbles run` writes one file each
/// (io::traces_poly_data) in one dataset by io::TracesPolyDataBuilder, with point arrays
/// bubble_id (Int64), trace (Int32: 0 streamline, 1 ribbon, 2 tube), time, speed,
/// relative_volume (Float64; speed the active scalars) and corner (Int32, -1 off streamlines).
/// Throws InvalidInput for an edge or face out of range.
vtkSmartPointer<vtkPolyData> bubble_traces(const RunRecord& record, int step,
                                           const TraceSettings& settings);

}  // namespace bubbles::paraview
