#pragma once
// Pieces of FrameBuilder (viewer/frame.cpp) shared with the traces' part (viewer/frame_traces.cpp):
// vertex helpers and the traces of a frame. Internal to the viewer library; no OpenGL.
#include <vector>

#include "viewer/frame.h"

namespace bubbles::viewer::detail {

inline void set3(float* dst, const Vec3& v) {
  dst[0] = static_cast<float>(v.x());
  dst[1] = static_cast<float>(v.y());
  dst[2] = static_cast<float>(v.z());
}

/// Appends the segment a-b in `colour` (GL_LINES).
inline void add_line(Lines& lines, const Vec3& a, const Vec3& b, const Vec3& colour) {
  LineVertex va, vb;
  set3(va.position, a);
  set3(va.colour, colour);
  set3(vb.position, b);
  set3(vb.colour, colour);
  lines.vertices.push_back(va);
  lines.vertices.push_back(vb);
}

/// Appends a triangle mesh with smooth area-weighted normals and per-vertex colours.
void add_smooth_mesh(Mesh& mesh, const std::vector<Vec3>& positions,
                     const std::vector<geometry::Tri>& triangles, const std::vector<Vec3>& colours);

/// The traces (FrameOptions::streamlines, ribbons, tubes) of the first options.max_traced of
/// `drawn` from their recorded steps up to `step`, into out.streamlines, out.ribbons and
/// out.tubes (appended), coloured by options.scalar on their own range (out.trace_min,
/// out.trace_max, out.has_traces). Thread-safe for distinct `out`.
void fill_traces(const flow::Recording& recording, int step,
                 const std::vector<flow::RecordedBubble>& drawn, const FrameOptions& options,
                 Frame& out);

}  // namespace bubbles::viewer::detail
