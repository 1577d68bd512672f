// Loop subdivision of the bubble control mesh: OpenSubdiv as the reference and the project's own
// composed stencils on the shared topology (see loop_reference.h).
#include "geometry/loop_reference.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "geometry/exceptions.h"

namespace bubbles::geometry {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

void require_depth(int depth, const char* function) {
  if (depth < 0 || depth > kMaxDepth) {
    throw InvalidInput(std::string(function) + ": depth " + std::to_string(depth) +
                       " is outside 0.." + std::to_string(kMaxDepth));
  }
}

// ---------------------------------------------------------------------------------------------
// OpenSubdiv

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

/// A refiner of the control mesh, uniformly refined to `depth` with full topology in the last
/// level (PrimvarRefiner::Limit and the edge queries need it).
std::unique_ptr<Far::TopologyRefiner> make_refiner(int depth) {
  const std::vector<Tri>& triangles = surface_topology(0).levels[0].triangles;
  std::vector<int> verts_per_face(triangles.size(), 3);
  std::vector<Far::Index> indices;
  indices.reserve(3 * triangles.size());
  for (const Tri& t : triangles) indices.insert(indices.end(), t.begin(), t.end());

  Far::TopologyDescriptor desc;
  desc.numVertices = kControlVertices;
  desc.numFaces = static_cast<int>(triangles.size());
  desc.numVertsPerFace = verts_per_face.data();
  desc.vertIndicesPerFace = indices.data();

  Sdc::Options sdc_options;  // boundary rules are irrelevant: the control mesh is closed
  sdc_options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc_options)));
  if (!refiner) throw Error("OpenSubdiv rejected the bubble control mesh");
  if (depth > 0) {
    Far::TopologyRefiner::UniformOptions options(depth);
    options.fullTopologyInLastLevel = true;
    refiner->RefineUniform(options);
  }
  return refiner;
}

std::vector<OsdPoint> osd_control_points(const HexCell& cell) {
  std::array<Vec3, kControlVertices> control;
  control_positions(cell.corners, control.data());
  std::vector<OsdPoint> points(kControlVertices);
  for (int i = 0; i < kControlVertices; ++i) {
    for (int k = 0; k < 3; ++k) points[i].p[k] = control[i][k];
  }
  return points;
}

/// Interpolates the control points level by level; returns the finest level's points.
std::vector<OsdPoint> osd_interpolate(const Far::TopologyRefiner& refiner, const HexCell& cell) {
  std::vector<OsdPoint> src = osd_control_points(cell), dst;
  Far::PrimvarRefinerReal<double> primvar(refiner);
  for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
    dst.assign(refiner.GetLevel(level).GetNumVertices(), OsdPoint{});
    const OsdPoint* from = src.data();
    OsdPoint* to = dst.data();
    primvar.Interpolate(level, from, to);
    src.swap(dst);
  }
  return src;
}

std::vector<Vec3> to_vec3(const std::vector<OsdPoint>& points) {
  std::vector<Vec3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i] = Vec3(points[i].p[0], points[i].p[1], points[i].p[2]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The project's stencils

/// Loop's original vertex weight for valence n, computed as in OpenSubdiv's
/// Sdc::Scheme<SCHEME_LOOP>::assignSmoothMaskForVertex: beta = (5/8 - (3/8 + cos(2pi/n)/4)^2) / n.
double loop_beta(int n) {
  if (n == 6) return 0.0625;
  const double inv = 1.0 / n;
  const double c = 0.25 * std::cos(M_PI * 2.0 * inv) + 0.375;
  return (0.625 - c * c) * inv;
}

/// Weight of each 1-ring neighbour in the Loop limit mask (OpenSubdiv's assignSmoothLimitMask):
/// 1 / (n + 3 / (8 beta)); the vertex itself gets 1 - n times that.
double loop_limit_edge_weight(int n) {
  if (n == 6) return 1.0 / 12.0;
  return 1.0 / (n + 3.0 / (8.0 * loop_beta(n)));
}

/// Stencils from the 26 control vertices, compressed by row: vertex v is
/// sum over k in [offsets[v], offsets[v+1]) of weights[k] * control[index[k]].
struct StencilTable {
  std::vector<int> offsets{0};
  std::vector<std::uint8_t> index;
  std::vector<double> weights;
  int size() const { return static_cast<int>(offsets.size()) - 1; }

  /// Appends a row from a dense accumulator (and clears it).
  void append(std::array<double, kControlVertices>& dense) {
    for (int i = 0; i < kControlVertices; ++i) {
      if (dense[i] != 0.0) {
        index.push_back(static_cast<std::uint8_t>(i));
        weights.push_back(dense[i]);
        dense[i] = 0.0;
      }
    }
    offsets.push_back(static_cast<int>(index.size()));
  }
  /// dense += w * row v.
  void accumulate(int v, double w, std::array<double, kControlVertices>& dense) const {
    for (int k = offsets[v]; k < offsets[v + 1]; ++k) dense[index[k]] += w * weights[k];
  }
  std::vector<Vec3> evaluate(const HexCell& cell) const {
    std::array<Vec3, kControlVertices> control;
    control_positions(cell.corners, control.data());
    static_assert(sizeof(control) == 3 * kControlVertices * sizeof(double), "packed Vec3");
    const double* c = control[0].data();  // 26 contiguous xyz triples
    std::vector<Vec3> out(size());
    for (int v = 0; v < size(); ++v) {
      double x = 0, y = 0, z = 0;
      for (int k = offsets[v]; k < offsets[v + 1]; ++k) {
        const double w = weights[k];
        const double* q = c + 3 * index[k];
        x += w * q[0];
        y += w * q[1];
        z += w * q[2];
      }
      out[v] = Vec3(x, y, z);
    }
    return out;
  }
};

struct LoopStencils {
  StencilTable positions;  ///< depth-d vertices
  StencilTable limit;      ///< their limit positions
};

/// Sorted, de-duplicated 1-ring neighbours of every vertex of a closed triangle mesh.
std::vector<std::vector<int>> neighbours(const TopologyLevel& level) {
  std::vector<std::vector<int>> ring(level.n_vertices);
  for (const Tri& t : level.triangles) {
    for (int i = 0; i < 3; ++i) {
      ring[t[i]].push_back(t[(i + 1) % 3]);
      ring[t[i]].push_back(t[(i + 2) % 3]);
    }
  }
  for (auto& r : ring) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  return ring;
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

std::unique_ptr<LoopStencils> build_stencils(int depth) {
  const SurfaceTopology& topology = surface_topology(depth);
  auto out = std::make_unique<LoopStencils>();
  std::array<double, kControlVertices> dense{};

  StencilTable current;  // level 0: identity
  for (int v = 0; v < kControlVertices; ++v) {
    dense[v] = 1.0;
    current.append(dense);
  }

  for (int l = 0; l < depth; ++l) {
    const TopologyLevel& level = topology.levels[l];
    const int nv = level.n_vertices;
    const auto ring = neighbours(level);

    // The two vertices opposite each edge (Loop's odd mask: 3/8 ends, 1/8 opposite).
    std::unordered_map<std::uint64_t, int> edge_index;
    edge_index.reserve(2 * level.edges.size());
    for (std::size_t e = 0; e < level.edges.size(); ++e) {
      edge_index.emplace(edge_key(level.edges[e][0], level.edges[e][1]), static_cast<int>(e));
    }
    std::vector<std::array<int, 2>> opposite(level.edges.size(), {-1, -1});
    for (const Tri& t : level.triangles) {
      for (int i = 0; i < 3; ++i) {
        const auto it = edge_index.find(edge_key(t[i], t[(i + 1) % 3]));
        if (it == edge_index.end()) throw Error("loop stencils: triangle edge missing from edges");
        auto& opp = opposite[it->second];
        (opp[0] < 0 ? opp[0] : opp[1]) = t[(i + 2) % 3];
      }
    }

    StencilTable next;
    next.offsets.reserve(nv + level.edges.size() + 1);
    for (int v = 0; v < nv; ++v) {  // even vertices keep their index
      const int n = static_cast<int>(ring[v].size());
      const double beta = loop_beta(n);
      current.accumulate(v, 1.0 - n * beta, dense);
      for (int u : ring[v]) current.accumulate(u, beta, dense);
      next.append(dense);
    }
    for (std::size_t e = 0; e < level.edges.size(); ++e) {  // odd vertex nv + e
      if (opposite[e][1] < 0) throw Error("loop stencils: the level is not a closed manifold");
      current.accumulate(level.edges[e][0], 0.375, dense);
      current.accumulate(level.edges[e][1], 0.375, dense);
      current.accumulate(opposite[e][0], 0.125, dense);
      current.accumulate(opposite[e][1], 0.125, dense);
      next.append(dense);
    }
    if (next.size() != topology.levels[l + 1].n_vertices) {
      throw Error("loop stencils: level " + std::to_string(l + 1) + " vertex count mismatch");
    }
    current = std::move(next);
  }

  const auto ring = neighbours(topology.levels[depth]);
  for (int v = 0; v < current.size(); ++v) {
    const int n = static_cast<int>(ring[v].size());
    const double w = loop_limit_edge_weight(n);
    current.accumulate(v, 1.0 - n * w, dense);
    for (int u : ring[v]) current.accumulate(u, w, dense);
    out->limit.append(dense);
  }
  out->positions = std::move(current);
  return out;
}

/// The stencils of `depth`, built on first use (thread-safe; lock-free once built). They live
/// until the program ends.
const LoopStencils& loop_stencils(int depth) {
  static std::array<std::atomic<const LoopStencils*>, kMaxDepth + 1> cache{};
  static std::mutex mutex;
  std::atomic<const LoopStencils*>& slot = cache[depth];
  if (const LoopStencils* built = slot.load(std::memory_order_acquire)) return *built;
  std::lock_guard<std::mutex> lock(mutex);
  if (!slot.load(std::memory_order_relaxed)) {
    slot.store(build_stencils(depth).release(), std::memory_order_release);
  }
  return *slot.load(std::memory_order_relaxed);
}

}  // namespace

std::vector<OsdLevelTopology> opensubdiv_loop_topology(int depth) {
  require_depth(depth, "opensubdiv_loop_topology");
  const auto refiner = make_refiner(depth);
  std::vector<OsdLevelTopology> levels(depth + 1);
  for (int l = 0; l <= depth; ++l) {
    const Far::TopologyLevel& level = refiner->GetLevel(l);
    OsdLevelTopology& out = levels[l];
    out.n_vertices = level.GetNumVertices();
    out.triangles.resize(level.GetNumFaces());
    for (int f = 0; f < level.GetNumFaces(); ++f) {
      const Far::ConstIndexArray fv = level.GetFaceVertices(f);
      if (fv.size() != 3) throw Error("OpenSubdiv Loop refinement produced a non-triangle");
      out.triangles[f] = {fv[0], fv[1], fv[2]};
    }
    out.parent_edge.assign(out.n_vertices, {-1, -1});
    out.parent_vertex.assign(out.n_vertices, -1);
    if (l == 0) continue;
    const Far::TopologyLevel& parent = refiner->GetLevel(l - 1);
    for (int v = 0; v < parent.GetNumVertices(); ++v) {
      const Far::Index child = parent.GetVertexChildVertex(v);
      if (child >= 0) out.parent_vertex[child] = v;
    }
    for (int e = 0; e < parent.GetNumEdges(); ++e) {
      const Far::Index child = parent.GetEdgeChildVertex(e);
      if (child < 0) continue;
      const Far::ConstIndexArray ev = parent.GetEdgeVertices(e);
      out.parent_edge[child] = {ev[0], ev[1]};
    }
  }
  return levels;
}

std::vector<Vec3> opensubdiv_loop_positions(const HexCell& cell, int depth) {
  require_depth(depth, "opensubdiv_loop_positions");
  const auto refiner = make_refiner(depth);
  return to_vec3(osd_interpolate(*refiner, cell));
}

std::vector<Vec3> opensubdiv_loop_limit(const HexCell& cell, int depth) {
  require_depth(depth, "opensubdiv_loop_limit");
  const auto refiner = make_refiner(depth);
  const std::vector<OsdPoint> fine = osd_interpolate(*refiner, cell);
  std::vector<OsdPoint> limit(fine.size(), OsdPoint{});
  const OsdPoint* from = fine.data();
  OsdPoint* to = limit.data();
  Far::PrimvarRefinerReal<double>(*refiner).Limit(from, to);
  return to_vec3(limit);
}

std::vector<Vec3> loop_positions(const HexCell& cell, int depth) {
  require_depth(depth, "loop_positions");
  return loop_stencils(depth).positions.evaluate(cell);
}

std::vector<Vec3> loop_limit_positions(const HexCell& cell, int depth) {
  require_depth(depth, "loop_limit_positions");
  return loop_stencils(depth).limit.evaluate(cell);
}

}  // namespace bubbles::geometry
