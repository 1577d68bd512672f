#include "vtk_outputs.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <vtkPointData.h>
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
  // The pieces `bubbles run` writes one file each (io::traces_poly_data), in one dataset.
  io::TracesPolyDataBuilder traces;
  for (std::int64_t id : ids) {
    const flow::BubbleHistory h = record.recording.history(id, last);
    if (h.time.size() < 2) continue;  // one position is not a path
    if (settings.streamlines)
      traces.add(id, io::TraceKind::streamline, io::traces_poly_data(flow::streamlines(h)));
    if (settings.ribbon_edge >= 0) {
      const auto& e = geometry::kHexEdges[settings.ribbon_edge];
      traces.add(id, io::TraceKind::ribbon,
                 io::traces_poly_data(flow::stream_ribbon(h, e[0], e[1])));
    }
    if (settings.tube_face >= 0)
      traces.add(id, io::TraceKind::tube,
                 io::traces_poly_data(flow::stream_tube(h, settings.tube_face)));
  }
  return to_vtk_poly_data(traces.poly_data());
}

}  // namespace bubbles::paraview
