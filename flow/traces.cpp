#include "flow/traces.h"

#include <string>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"

namespace bubbles::flow {

namespace {

std::size_t checked_steps(const BubbleHistory& h, const char* who) {
  const std::size_t n = h.corners_per_step.size();
  if (n == 0) throw InvalidInput(std::string(who) + ": the bubble history has no step");
  if (h.time.size() != n || h.speed.size() != n || h.relative_volume.size() != n)
    throw InvalidInput(std::string(who) + ": history lengths differ (corners " + std::to_string(n) +
                       ", time " + std::to_string(h.time.size()) + ", speed " +
                       std::to_string(h.speed.size()) + ", relative volume " +
                       std::to_string(h.relative_volume.size()) + ")");
  return n;
}

void add_vertex(TraceMesh& mesh, const BubbleHistory& h, std::size_t step, int corner) {
  mesh.positions.push_back(h.corners_per_step[step][corner]);
  mesh.time.push_back(h.time[step]);
  mesh.speed.push_back(h.speed[step][corner]);
  mesh.relative_volume.push_back(h.relative_volume[step]);
}

}  // namespace

std::vector<TracePolyline> streamlines(const BubbleHistory& history) {
  const std::size_t n = checked_steps(history, "streamlines");
  std::vector<TracePolyline> out(8);
  for (int c = 0; c < 8; ++c) {
    TracePolyline& line = out[c];
    line.corner = c;
    line.positions.reserve(n);
    for (std::size_t s = 0; s < n; ++s) {
      line.positions.push_back(history.corners_per_step[s][c]);
      line.speed.push_back(history.speed[s][c]);
    }
    line.time = history.time;
    line.relative_volume = history.relative_volume;
  }
  return out;
}

TraceMesh stream_ribbon(const BubbleHistory& history, int a, int b) {
  bool edge = false;
  for (const auto& e : geometry::kHexEdges)
    edge = edge || (e[0] == a && e[1] == b) || (e[0] == b && e[1] == a);
  if (!edge)
    throw InvalidInput("stream_ribbon: corners " + std::to_string(a) + " and " + std::to_string(b) +
                       " are not the ends of a hex edge");
  const std::size_t n = checked_steps(history, "stream_ribbon");
  TraceMesh mesh;
  for (std::size_t s = 0; s < n; ++s) {
    add_vertex(mesh, history, s, a);
    add_vertex(mesh, history, s, b);
  }
  for (int s = 0; s + 1 < int(n); ++s) {
    const int a0 = 2 * s, b0 = 2 * s + 1, a1 = 2 * s + 2, b1 = 2 * s + 3;
    mesh.triangles.push_back({a0, b0, b1});
    mesh.triangles.push_back({a0, b1, a1});
  }
  return mesh;
}

TraceMesh stream_tube(const BubbleHistory& history, int face) {
  if (face < 0 || face >= 6)
    throw InvalidInput("stream_tube: face " + std::to_string(face) + " is not in 0..5");
  const std::size_t n = checked_steps(history, "stream_tube");
  const auto& f = geometry::kHexFaces[face];
  TraceMesh mesh;
  for (std::size_t s = 0; s < n; ++s)
    for (int m = 0; m < 4; ++m) add_vertex(mesh, history, s, f[m]);

  // Which way the polygon winds about the sweep decides which quad orientation is outward: for
  // a polygon counter-clockwise about the sweep d, edge e x d points away from the axis.
  double winding = 0;
  for (std::size_t s = 0; s + 1 < n; ++s) {
    const auto& p = history.corners_per_step[s];
    const auto& q = history.corners_per_step[s + 1];
    const Vec3 area = (p[f[2]] - p[f[0]]).cross(p[f[3]] - p[f[1]]);  // quad vector area x 2
    const Vec3 motion =
        (q[f[0]] + q[f[1]] + q[f[2]] + q[f[3]]) - (p[f[0]] + p[f[1]] + p[f[2]] + p[f[3]]);
    winding += area.dot(motion);
  }
  const bool along = winding >= 0;
  for (int s = 0; s + 1 < int(n); ++s)
    for (int m = 0; m < 4; ++m) {
      const int a0 = 4 * s + m, a1 = 4 * s + (m + 1) % 4;  // step s
      const int b0 = a0 + 4, b1 = a1 + 4;                  // step s + 1
      if (along) {
        mesh.triangles.push_back({a0, a1, b1});
        mesh.triangles.push_back({a0, b1, b0});
      } else {
        mesh.triangles.push_back({a0, b1, a1});
        mesh.triangles.push_back({a0, b0, b1});
      }
    }
  return mesh;
}

}  // namespace bubbles::flow
