// Catmull-Clark limit surface of a hex cell's faces with OpenSubdiv (see spline_bubble.h).
#include "geometry/spline_bubble.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <memory>
#include <string>

#include "geometry/exceptions.h"

namespace bubbles::geometry {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

/// A position in the form PrimvarRefiner expects (Clear / AddWithWeight).
struct OsdPoint {
  double p[3];
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0.0; }
  void AddWithWeight(const OsdPoint& src, double weight) {
    p[0] += weight * src.p[0];
    p[1] += weight * src.p[1];
    p[2] += weight * src.p[2];
  }
};

}  // namespace

SplineBubble spline_bubble(const HexCell& cell, int depth) {
  if (depth < 0 || depth > kMaxSplineDepth) {
    throw InvalidInput("spline_bubble: depth " + std::to_string(depth) + " is outside 0.." +
                       std::to_string(kMaxSplineDepth));
  }
  int verts_per_face[6] = {4, 4, 4, 4, 4, 4};
  Far::Index indices[24];
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 4; ++k) indices[4 * f + k] = kHexFaces[f][k];

  Far::TopologyDescriptor desc;
  desc.numVertices = 8;
  desc.numFaces = 6;
  desc.numVertsPerFace = verts_per_face;
  desc.vertIndicesPerFace = indices;
  Sdc::Options sdc_options;  // the control mesh is closed: boundary rules do not apply
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc_options)));
  if (!refiner) throw Error("OpenSubdiv rejected the hex control mesh");
  if (depth > 0) {
    Far::TopologyRefiner::UniformOptions options(depth);
    options.fullTopologyInLastLevel = true;  // Limit() needs it
    refiner->RefineUniform(options);
  }

  std::vector<OsdPoint> src(8), dst;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) src[i].p[k] = cell.corners[i][k];
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  for (int level = 1; level <= depth; ++level) {
    dst.assign(refiner->GetLevel(level).GetNumVertices(), OsdPoint{});
    const OsdPoint* from = src.data();
    OsdPoint* to = dst.data();
    primvar.Interpolate(level, from, to);
    src.swap(dst);
  }
  std::vector<OsdPoint> limit(src.size(), OsdPoint{});
  {
    const OsdPoint* from = src.data();
    OsdPoint* to = limit.data();
    primvar.Limit(from, to);
  }

  SplineBubble out;
  out.positions.resize(limit.size());
  for (std::size_t i = 0; i < limit.size(); ++i)
    out.positions[i] = Vec3(limit[i].p[0], limit[i].p[1], limit[i].p[2]);
  const Far::TopologyLevel& last = refiner->GetLevel(depth);
  out.triangles.reserve(2 * static_cast<std::size_t>(last.GetNumFaces()));
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const Far::ConstIndexArray q = last.GetFaceVertices(f);
    if (q.size() != 4) throw Error("OpenSubdiv Catmull-Clark refinement produced a non-quad");
    // Child faces keep their parent's orientation, so the kHexFaces orientation (outward)
    // carries over.
    out.triangles.push_back({q[0], q[1], q[2]});
    out.triangles.push_back({q[0], q[2], q[3]});
  }
  return out;
}

}  // namespace bubbles::geometry
