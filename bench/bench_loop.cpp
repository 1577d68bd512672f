// Loop subdivision of a bubble's control mesh, per bubble, against named baselines:
//   BM_Loop_OpenSubdiv_FromScratch  OpenSubdiv refiner built per bubble + PrimvarRefiner
//   BM_Loop_OpenSubdiv_CachedStencil  OpenSubdiv StencilTable built once, UpdateValues per bubble
//   BM_Loop_OpenMesh_LoopT          OpenMesh mesh filled per bubble + Uniform::LoopT
//   BM_Loop_Project                 the project's composed stencils (loop_positions)
//   BM_Loop_Project_Limit           the same for the limit positions (loop_limit_positions)
//   BM_Surface_Faired               the faired bubble (make_surface, reused workspace): the
//                                   default (2 finishing pairs in the normalised frame, at most
//                                   100 radial iterations), the earlier default (5 pairs, own
//                                   frame, no radial steps) and the paper's schedule alone
//   BM_Surface_Faired_Portable      the default with the radial smoothing's portable kernels
//                                   instead of its AVX2 ones (the same bubbles)
// The argument is the depth. Each iteration is one bubble of a jittered cube (64 cells in turn).
#include <benchmark/benchmark.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <memory>
#include <vector>

#include "geometry/fairing_pass.h"
#include "geometry/hex_cell.h"
#include "geometry/loop_reference.h"
#include "geometry/surface.h"
#include "geometry/topology.h"

namespace {

using namespace bubbles::geometry;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

const std::vector<HexCell>& jittered_cubes() {
  static const std::vector<HexCell> cells = [] {
    std::vector<HexCell> c;
    for (std::uint64_t seed = 1; seed <= 64; ++seed)
      c.push_back(random_cell(CellKind::convex, seed));
    return c;
  }();
  return cells;
}

struct OsdPoint {
  double p[3];
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0.0; }
  void AddWithWeight(const OsdPoint& src, double weight) {
    p[0] += weight * src.p[0];
    p[1] += weight * src.p[1];
    p[2] += weight * src.p[2];
  }
};

void control_points(const HexCell& cell, OsdPoint* out) {
  std::array<Vec3, kControlVertices> control;
  control_positions(cell.corners, control.data());
  for (int i = 0; i < kControlVertices; ++i) {
    for (int k = 0; k < 3; ++k) out[i].p[k] = control[i][k];
  }
}

std::unique_ptr<Far::TopologyRefiner> refined_control_mesh(int depth) {
  const std::vector<Tri>& triangles = surface_topology(0).levels[0].triangles;
  std::vector<int> verts_per_face(triangles.size(), 3);
  std::vector<Far::Index> indices;
  for (const Tri& t : triangles) indices.insert(indices.end(), t.begin(), t.end());
  Far::TopologyDescriptor desc;
  desc.numVertices = kControlVertices;
  desc.numFaces = static_cast<int>(triangles.size());
  desc.numVertsPerFace = verts_per_face.data();
  desc.vertIndicesPerFace = indices.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, Sdc::Options())));
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(depth));
  return refiner;
}

void BM_Loop_OpenSubdiv_FromScratch(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto& cells = jittered_cubes();
  std::size_t i = 0;
  std::vector<OsdPoint> src, dst;
  for (auto _ : state) {
    const auto refiner = refined_control_mesh(depth);
    const Far::PrimvarRefinerReal<double> primvar(*refiner);
    src.resize(kControlVertices);
    control_points(cells[i++ % cells.size()], src.data());
    for (int level = 1; level <= depth; ++level) {
      dst.resize(refiner->GetLevel(level).GetNumVertices());
      const OsdPoint* from = src.data();
      OsdPoint* to = dst.data();
      primvar.Interpolate(level, from, to);
      src.swap(dst);
    }
    benchmark::DoNotOptimize(src.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Loop_OpenSubdiv_CachedStencil(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto refiner = refined_control_mesh(depth);
  Far::StencilTableFactoryReal<double>::Options options;
  options.generateIntermediateLevels = false;  // the finest level only, from the control points
  options.generateOffsets = true;
  const std::unique_ptr<const Far::StencilTableReal<double>> stencils(
      Far::StencilTableFactoryReal<double>::Create(*refiner, options));
  const auto& cells = jittered_cubes();
  std::vector<OsdPoint> control(kControlVertices), fine(stencils->GetNumStencils());
  std::size_t i = 0;
  for (auto _ : state) {
    control_points(cells[i++ % cells.size()], control.data());
    stencils->UpdateValues(control.data(), fine.data());
    benchmark::DoNotOptimize(fine.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["stencils"] = stencils->GetNumStencils();
}

struct PlainTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using PlainMesh = OpenMesh::TriMesh_ArrayKernelT<PlainTraits>;

void BM_Loop_OpenMesh_LoopT(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const std::vector<Tri>& triangles = surface_topology(0).levels[0].triangles;
  const auto& cells = jittered_cubes();
  OpenMesh::Subdivider::Uniform::LoopT<PlainMesh, double> loop;
  std::array<Vec3, kControlVertices> control;
  std::size_t i = 0;
  for (auto _ : state) {
    control_positions(cells[i++ % cells.size()].corners, control.data());
    PlainMesh mesh;
    std::array<PlainMesh::VertexHandle, kControlVertices> vh;
    for (int v = 0; v < kControlVertices; ++v) {
      vh[v] = mesh.add_vertex(PlainMesh::Point(control[v].x(), control[v].y(), control[v].z()));
    }
    for (const Tri& t : triangles) mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    loop.attach(mesh);
    loop(depth);
    loop.detach();
    benchmark::DoNotOptimize(mesh.points());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Loop_Project(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto& cells = jittered_cubes();
  std::size_t i = 0;
  for (auto _ : state) {
    std::vector<Vec3> p = loop_positions(cells[i++ % cells.size()], depth);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Loop_Project_Limit(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto& cells = jittered_cubes();
  std::size_t i = 0;
  for (auto _ : state) {
    std::vector<Vec3> p = loop_limit_positions(cells[i++ % cells.size()], depth);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// The timed loop of the surface benchmarks: make_surface over the cells in turn (by default the
// jittered cubes).
void time_surfaces(benchmark::State& state, const SurfaceOptions& options,
                   const std::vector<HexCell>& cells = jittered_cubes()) {
  SurfaceWorkspace work;
  Surface out;
  std::size_t i = 0;
  for (auto _ : state) {
    make_surface(cells[i++ % cells.size()], options, work, out);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// The uniform schedules (adaptive subdivision off): the speed target of docs/performance.md is
// for uniform depth 2.
void BM_Surface_Faired(benchmark::State& state) {
  SurfaceOptions options;
  options.adaptive.enabled = false;
  options.depth = static_cast<int>(state.range(0));
  options.finishing_pairs = static_cast<int>(state.range(1));
  options.radial_iterations = static_cast<int>(state.range(2));
  options.normalised_frame = state.range(3) != 0;
  time_surfaces(state, options);
}

void BM_Surface_Faired_Portable(benchmark::State& state) {
  namespace in = bubbles::geometry::internal;
  in::set_radial_kernels(in::RadialKernels::portable);
  SurfaceOptions options;
  options.adaptive.enabled = false;
  options.depth = static_cast<int>(state.range(0));
  time_surfaces(state, options);
  in::set_radial_kernels(in::RadialKernels::automatic);
}

// The default bubble (adaptive subdivision on) on the jittered cubes; BM_Surface_Faired's
// {2, 2, 100, 1} is the same with adaptive subdivision off.
void BM_Surface_Default(benchmark::State& state) {
  time_surfaces(state, SurfaceOptions{});
}

// Adaptive subdivision (docs/adaptive-subdivision.md) where it refines: thin cells (random_cell's
// thin kind, 3-10% thick), uniform depth (adaptive:0) against the default (adaptive:1).
void BM_Surface_Thin(benchmark::State& state) {
  static const std::vector<HexCell> cells = [] {
    std::vector<HexCell> c;
    for (int i = 0; i < 64; ++i) c.push_back(random_cell(CellKind::thin, 500 + i));
    return c;
  }();
  SurfaceOptions options;
  options.adaptive.enabled = state.range(0) != 0;
  time_surfaces(state, options, cells);
}

BENCHMARK(BM_Loop_OpenSubdiv_FromScratch)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Loop_OpenSubdiv_CachedStencil)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Loop_OpenMesh_LoopT)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Loop_Project)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Loop_Project_Limit)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
// Arguments: depth, finishing pairs, radial iterations at most, normalised frame (1 on).
// {d, 2, 100, 1} is the default with uniform depth, {2, 2, 0, 1} the default without its radial
// smoothing, {d, 5, 0, 0} the earlier default, {d, 0, 0, 0} the paper's schedule alone.
BENCHMARK(BM_Surface_Faired)
    ->ArgNames({"depth", "finishing", "radial", "frame"})
    ->Args({2, 2, 100, 1})
    ->Args({2, 2, 0, 1})
    ->Args({2, 5, 0, 0})
    ->Args({2, 0, 0, 0})
    ->Args({3, 2, 100, 1})
    ->Args({3, 5, 0, 0})
    ->Args({3, 0, 0, 0})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Surface_Faired_Portable)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Surface_Default)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Surface_Thin)->ArgName("adaptive")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
