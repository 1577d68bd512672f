// bench_viewer: the viewer's renderer on this machine's rasterizer (headless EGL; Mesa llvmpipe
// without a GPU) for 10, 100 and 1000 depth-2 bubbles at 960x720, 4x multisampled. The cost of a
// step's frame is measured in parts: the surfaces (fairing, parallel over bubbles), the vertex
// buffer from built surfaces, the upload, and the draw itself (fps = 1 / draw time).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "flow/analytic.h"
#include "flow/recording.h"
#include "flow/scalars.h"
#include "flow/scene_objects.h"
#include "flow/seeds.h"
#include "viewer/frame.h"
#include "viewer/headless.h"

namespace {

using namespace bubbles;
using namespace bubbles::viewer;

// n cubes of edge 0.08 on a lattice of spacing 0.1, slightly rotated so that no two are alike,
// recorded at step 0 of a rigid rotation (so that their speeds differ).
flow::Recording lattice(int n) {
  flow::SceneObjects scene;
  scene.field = std::shared_ptr<const flow::VectorField>(flow::make_analytic_field("rotation"));
  const int side = static_cast<int>(std::ceil(std::cbrt(n)));
  for (int i = 0; i < n; ++i) {
    flow::BoxSeed box;
    box.centre = 0.1 * Vec3(i % side, (i / side) % side, i / (side * side));
    box.size = Vec3::Constant(0.08);
    box.orientation = Eigen::AngleAxisd(0.05 * i, Vec3(1, 1, 1).normalized()).toRotationMatrix();
    scene.seeds.push_back({"", "b" + std::to_string(i), flow::seed_box(box)});
  }
  flow::Recording r;
  r.record(*flow::make_simulation(scene));
  return r;
}

struct Fixture {
  flow::Recording recording;
  FrameBuilder builder;
  Frame frame;
  geometry::SurfaceOptions surface;  // depth 2, curvature-weighted fairing
  FrameOptions options;
  explicit Fixture(int n) : recording(lattice(n)) {
    options.scalar = ColourScalar::speed;
    builder.build(recording, 0, {}, Box(), surface, options, frame);
  }
};

HeadlessRenderer& renderer() {
  static HeadlessRenderer r(960, 720, 4);
  return r;
}

void BM_FrameSurfaces(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    f.builder.build(f.recording, 0, {}, Box(), f.surface, f.options, f.frame);
    benchmark::DoNotOptimize(f.frame.bubbles.vertices.data());
  }
  state.counters["bubbles"] = static_cast<double>(state.range(0));
}

void BM_VertexBuffer(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  const auto surfaces = f.builder.surfaces();
  const std::vector<flow::RecordedBubble> bubbles(f.recording.step(0).begin(),
                                                  f.recording.step(0).end());
  for (auto _ : state) {
    f.builder.fill_bubbles(bubbles, f.surface.depth, surfaces, f.frame);
    benchmark::DoNotOptimize(f.frame.bubbles.vertices.data());
  }
  state.counters["vertices"] = static_cast<double>(f.frame.bubbles.vertices.size());
  state.counters["MB"] = f.frame.bubbles.vertices.size() * sizeof(MeshVertex) / 1e6;
}

void BM_Upload(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  HeadlessRenderer& r = renderer();
  for (auto _ : state) {
    r.upload(f.frame);
    r.redraw(fit_camera(f.frame.bounds), RenderOptions());  // the upload is only done when drawn
  }
}

void BM_Draw(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  HeadlessRenderer& r = renderer();
  r.upload(f.frame);
  const Camera cam = fit_camera(f.frame.bounds);
  RenderOptions opt;
  opt.framed = state.range(1) != 0;
  opt.texture = state.range(1) != 0;
  r.redraw(cam, opt);
  for (auto _ : state) r.redraw(cam, opt);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(f.frame.bubbles.indices.size() / 3);
  state.SetLabel(r.gl_renderer());
}

BENCHMARK(BM_FrameSurfaces)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VertexBuffer)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Upload)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Draw)
    ->ArgsProduct({{10, 100, 1000}, {0, 1}})
    ->ArgNames({"bubbles", "textured_framed"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
