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
#include "geometry/metrics.h"
#include "geometry/topology.h"
#include "io/vtk_xml.h"
#include "vtk_poly_data.h"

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
  // The surfaces and the volumes they enclose in parallel; then the same builder as the .vtp
  // files of `bubbles run` (io/vtk_xml.h), so that both carry the same arrays.
  const std::size_t n_bubbles = bubbles.size();
  std::vector<geometry::Surface> surfaces(n_bubbles);
  std::vector<double> enclosed(n_bubbles);
  tbb::enumerable_thread_specific<geometry::SurfaceWorkspace> workspaces;
  tbb::parallel_for(std::size_t(0), n_bubbles, [&](std::size_t b) {
    geometry::Surface& s = surfaces[b];
    flow::bubble_surface(bubbles[b].cell, options, workspaces.local(), s);
    enclosed[b] = geometry::enclosed_volume(s.positions, geometry::surface_triangles(s));
  });
  must_break = 0;
  io::BubblePolyDataBuilder builder;
  builder.reserve(n_bubbles, geometry::vertex_count(options.depth),
                  geometry::triangle_count(options.depth));
  for (std::size_t b = 0; b < n_bubbles; ++b) {
    must_break += surfaces[b].status == geometry::SurfaceStatus::must_break;
    builder.add(geometry::surface_triangles(surfaces[b]), surfaces[b].positions,
                io::bubble_values(bubbles[b], enclosed[b]));
  }
  auto out = to_vtk_poly_data(builder.poly_data());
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
