#include "vtk_outputs.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <set>

#include "flow/bubble_surface.h"
#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "geometry/topology.h"

namespace bubbles::paraview {

namespace {

template <class Array>
vtkSmartPointer<Array> named(const char* name, vtkIdType n) {
  auto a = vtkSmartPointer<Array>::New();
  a->SetName(name);
  a->SetNumberOfTuples(n);
  return a;
}

}  // namespace

vtkSmartPointer<vtkPolyData> bubble_surfaces(const flow::RecordedStep& bubbles,
                                             const geometry::SurfaceOptions& options,
                                             int& must_break) {
  // Each bubble's surface is kept until its points are copied out: an adaptive bubble has its own
  // vertex and triangle counts (geometry::surface_triangles), so the offsets are known only
  // after every surface is built.
  const std::size_t n_bubbles = bubbles.size();
  std::vector<geometry::Surface> surfaces(n_bubbles);
  tbb::enumerable_thread_specific<geometry::SurfaceWorkspace> workspaces;
  tbb::parallel_for(std::size_t(0), n_bubbles, [&](std::size_t b) {
    flow::bubble_surface(bubbles[b].cell, options, workspaces.local(), surfaces[b]);
  });
  must_break = 0;
  std::vector<vtkIdType> first_point(n_bubbles + 1, 0), first_cell(n_bubbles + 1, 0);
  for (std::size_t b = 0; b < n_bubbles; ++b) {
    must_break += surfaces[b].status == geometry::SurfaceStatus::must_break;
    first_point[b + 1] = first_point[b] + static_cast<vtkIdType>(surfaces[b].positions.size());
    first_cell[b + 1] =
        first_cell[b] + static_cast<vtkIdType>(geometry::surface_triangles(surfaces[b]).size());
  }
  const vtkIdType n_points = first_point[n_bubbles], n_cells = first_cell[n_bubbles];

  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n_points);
  double* xyz = static_cast<double*>(points->GetVoidPointer(0));
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(n_cells + 1);
  connectivity->SetNumberOfValues(3 * n_cells);
  vtkIdType* off = offsets->GetPointer(0);
  vtkIdType* conn = connectivity->GetPointer(0);
  tbb::parallel_for(std::size_t(0), n_bubbles, [&](std::size_t b) {
    const geometry::Surface& s = surfaces[b];
    double* out = xyz + 3 * first_point[b];
    for (std::size_t v = 0; v < s.positions.size(); ++v)
      for (int c = 0; c < 3; ++c) out[3 * v + c] = s.positions[v][c];
    const auto& triangles = geometry::surface_triangles(s);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const vtkIdType cell = first_cell[b] + static_cast<vtkIdType>(t);
      off[cell] = 3 * cell;
      for (int c = 0; c < 3; ++c) conn[3 * cell + c] = first_point[b] + triangles[t][c];
    }
  });
  off[n_cells] = 3 * n_cells;
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->SetData(offsets, connectivity);

  auto id = named<vtkIntArray>("bubble_id", n_points);
  auto parent = named<vtkIntArray>("parent_id", n_points);
  auto erosions = named<vtkIntArray>("erosions", n_points);
  auto volume = named<vtkDoubleArray>("volume", n_points);
  auto relative = named<vtkDoubleArray>("relative_volume", n_points);
  auto speed = named<vtkDoubleArray>("speed", n_points);
  for (std::size_t b = 0; b < n_bubbles; ++b) {
    const flow::RecordedBubble& s = bubbles[b];
    for (vtkIdType v = first_point[b]; v < first_point[b + 1]; ++v) {
      id->SetValue(v, static_cast<int>(s.id));
      parent->SetValue(v, static_cast<int>(s.parent));
      erosions->SetValue(v, s.erosions);
      volume->SetValue(v, s.volume);
      relative->SetValue(v, s.relative_volume());
      speed->SetValue(v, s.speed);
    }
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(points);
  out->SetPolys(polys);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(id), static_cast<vtkDataArray*>(parent),
                          static_cast<vtkDataArray*>(erosions), static_cast<vtkDataArray*>(volume),
                          static_cast<vtkDataArray*>(relative), static_cast<vtkDataArray*>(speed)})
    out->GetPointData()->AddArray(a);
  out->GetPointData()->SetActiveScalars("relative_volume");
  return out;
}

namespace {

// Appends points and their scalars for a trace; returns the index of its first point.
struct TraceBuilder {
  vtkSmartPointer<vtkPoints> points = vtkSmartPointer<vtkPoints>::New();
  vtkSmartPointer<vtkCellArray> lines = vtkSmartPointer<vtkCellArray>::New();
  vtkSmartPointer<vtkCellArray> polys = vtkSmartPointer<vtkCellArray>::New();
  vtkSmartPointer<vtkIntArray> id = named<vtkIntArray>("bubble_id", 0);
  vtkSmartPointer<vtkIntArray> kind = named<vtkIntArray>("trace", 0);
  vtkSmartPointer<vtkDoubleArray> time = named<vtkDoubleArray>("time", 0);
  vtkSmartPointer<vtkDoubleArray> speed = named<vtkDoubleArray>("speed", 0);
  vtkSmartPointer<vtkDoubleArray> relative = named<vtkDoubleArray>("relative_volume", 0);
  TraceBuilder() { points->SetDataTypeToDouble(); }

  vtkIdType add_points(const std::vector<geometry::Vec3>& p, const std::vector<double>& t,
                       const std::vector<double>& s, const std::vector<double>& r,
                       std::int64_t bubble, int trace) {
    const vtkIdType first = points->GetNumberOfPoints();
    for (std::size_t i = 0; i < p.size(); ++i) {
      points->InsertNextPoint(p[i].x(), p[i].y(), p[i].z());
      id->InsertNextValue(static_cast<int>(bubble));
      kind->InsertNextValue(trace);
      time->InsertNextValue(t[i]);
      speed->InsertNextValue(s[i]);
      relative->InsertNextValue(r[i]);
    }
    return first;
  }
  void add_mesh(const flow::TraceMesh& m, std::int64_t bubble, int trace) {
    const vtkIdType first =
        add_points(m.positions, m.time, m.speed, m.relative_volume, bubble, trace);
    for (const geometry::Tri& t : m.triangles) {
      const vtkIdType ids[3] = {first + t[0], first + t[1], first + t[2]};
      polys->InsertNextCell(3, ids);
    }
  }
};

}  // namespace

vtkSmartPointer<vtkPolyData> bubble_traces(const RunRecord& record, int step,
                                           const TraceSettings& settings) {
  if (settings.ribbon_edge < -1 || settings.ribbon_edge > 11)
    throw InvalidInput("Ribbon Edge must be -1 (none) or a hex edge 0..11, got " +
                       std::to_string(settings.ribbon_edge));
  if (settings.tube_face < -1 || settings.tube_face > 5)
    throw InvalidInput("Tube Face must be -1 (none) or a hex face 0..5, got " +
                       std::to_string(settings.tube_face));
  std::set<std::int64_t> ids;
  const int last = std::min<int>(step, record.recording.size() - 1);
  for (int k = 0; k <= last; ++k)
    for (const flow::RecordedBubble& b : record.recording.step(k)) ids.insert(b.id);
  TraceBuilder tb;
  for (std::int64_t id : ids) {
    const flow::BubbleHistory h = record.recording.history(id, last);
    if (h.time.size() < 2) continue;  // one position is not a path
    if (settings.streamlines) {
      for (const flow::TracePolyline& line : flow::streamlines(h)) {
        const vtkIdType first =
            tb.add_points(line.positions, line.time, line.speed, line.relative_volume, id, 0);
        std::vector<vtkIdType> ids_line(line.positions.size());
        for (std::size_t i = 0; i < ids_line.size(); ++i) ids_line[i] = first + vtkIdType(i);
        tb.lines->InsertNextCell(static_cast<vtkIdType>(ids_line.size()), ids_line.data());
      }
    }
    if (settings.ribbon_edge >= 0) {
      const auto& e = geometry::kHexEdges[settings.ribbon_edge];
      tb.add_mesh(flow::stream_ribbon(h, e[0], e[1]), id, 1);
    }
    if (settings.tube_face >= 0) tb.add_mesh(flow::stream_tube(h, settings.tube_face), id, 2);
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(tb.points);
  out->SetLines(tb.lines);
  out->SetPolys(tb.polys);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(tb.id), static_cast<vtkDataArray*>(tb.kind),
                          static_cast<vtkDataArray*>(tb.time), static_cast<vtkDataArray*>(tb.speed),
                          static_cast<vtkDataArray*>(tb.relative)})
    out->GetPointData()->AddArray(a);
  out->GetPointData()->SetActiveScalars("speed");
  return out;
}

}  // namespace bubbles::paraview
