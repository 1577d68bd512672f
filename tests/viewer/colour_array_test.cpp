// Colouring by a point array of the field's dataset (docs/scenes.md colour.array) in render and
// view: on a grid whose "Pressure" is affine in space the vertex colours are the colour rule of
// the affine value at the vertex, on one range for the run (or the step's), titled by the array;
// a run's output gives the same colours from its PLYs; bad names are clear errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "apps/view_scene.h"
#include "flow/bubble_surface.h"
#include "geometry/exceptions.h"
#include "geometry/spline_bubble.h"
#include "io/scene.h"
#include "tests/support/temp_dir_test.h"
#include "viewer/commands.h"
#include "viewer/frame.h"
#include "viewer/headless.h"
#include "viewer/overlay.h"
#include "viewer/run_output.h"
#include "viewer/scene.h"

namespace fs = std::filesystem;
using namespace bubbles;
using namespace bubbles::viewer;

namespace {

double pressure(const Vec3& p) {
  return 2 * p.x() + 3 * p.y() - p.z();
}

int run_bubbles(const std::string& args, const std::string& log = "/dev/null") {
  const std::string cmd = std::string(BUBBLES_EXE) + " " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class ColourArray : public bubbles::testing::TempDirTest {
 protected:
  // A 13 x 13 x 5 grid over [-3, 3]^2 x [-1, 1] in rigid rotation about z (linear, so trilinear
  // interpolation is exact) with Pressure = 2x + 3y - z at its points, and a scene of two cubes
  // coloured by it.
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream vtk(file("grid.vtk"));
    vtk << "# vtk DataFile Version 3.0\naffine pressure\nASCII\nDATASET STRUCTURED_POINTS\n"
           "DIMENSIONS 13 13 5\nORIGIN -3 -3 -1\nSPACING 0.5 0.5 0.5\nPOINT_DATA 845\n"
           "VECTORS velocity double\n";
    const auto at = [](int i, int j, int k) {
      return Vec3(-3 + 0.5 * i, -3 + 0.5 * j, -1 + 0.5 * k);
    };
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 13; ++j)
        for (int i = 0; i < 13; ++i) vtk << -at(i, j, k).y() << " " << at(i, j, k).x() << " 0\n";
    vtk << "SCALARS Pressure double 1\nLOOKUP_TABLE default\n";
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 13; ++j)
        for (int i = 0; i < 13; ++i) vtk << pressure(at(i, j, k)) << "\n";
    vtk.close();
    write_scene("scene.json", "Pressure");
  }

  void write_scene(const std::string& name, const std::string& array) {
    std::ofstream(file(name))
        << "{\"field\": {\"type\": \"vtk\", \"file\": \"grid.vtk\"},\n"
           " \"seeds\": [{\"type\": \"box\", \"name\": \"a\", \"centre\": [1.2, 0, 0], \"size\": "
           "0.6},\n"
           "           {\"type\": \"box\", \"name\": \"b\", \"centre\": [0, -1.5, 0.2], \"size\": "
           "0.8}],\n"
           " \"integration\": {\"method\": \"rk4\", \"dt\": 0.15, \"steps\": 6},\n"
           " \"surface\": {\"depth\": 1},\n"
           " \"colour\": {\"array\": \""
        << array
        << "\", \"map\": \"coolwarm\"},\n \"output\": {\"formats\": [\"ply\", \"vtp\"]}}\n";
  }

  ViewerScene scene() const { return apps::load_for_viewer(file("scene.json")); }
};

// The min and max of the affine pressure over every vertex of every recorded step's surfaces
// (built here, apart from the frame builder), or of step `only`.
std::pair<double, double> affine_range(const flow::Recording& rec,
                                       const geometry::SurfaceOptions& so, int only = -1) {
  double lo = INFINITY, hi = -INFINITY;
  geometry::SurfaceWorkspace work;
  geometry::Surface s;
  for (int k = 0; k < rec.size(); ++k) {
    if (only >= 0 && k != only) continue;
    for (const flow::RecordedBubble& b : rec.step(k)) {
      flow::bubble_surface(b.cell, so, work, s);
      for (const Vec3& p : s.positions)
        lo = std::min(lo, pressure(p)), hi = std::max(hi, pressure(p));
    }
  }
  return {lo, hi};
}

// The largest difference between a vertex's colour and the colour of the affine pressure at its
// (float) position on the frame's range.
double worst_colour_error(const Frame& f) {
  double worst = 0;
  for (const MeshVertex& v : f.bubbles.vertices) {
    const Vec3 p(v.position[0], v.position[1], v.position[2]);
    const Vec3 want = flow::colour_of(pressure(p), {f.scalar_min, f.scalar_max}, f.colour_map);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(v.colour[k] - want[k]));
  }
  return worst;
}

std::set<std::tuple<int, int, int>> distinct_colours(const Frame& f, std::size_t b) {
  std::set<std::tuple<int, int, int>> c;
  for (std::uint32_t i = f.first_index[b]; i < f.first_index[b + 1]; ++i) {
    const MeshVertex& v = f.bubbles.vertices[f.bubbles.indices[i]];
    c.insert({int(v.colour[0] * 1e4f), int(v.colour[1] * 1e4f), int(v.colour[2] * 1e4f)});
  }
  return c;
}

}  // namespace

TEST_F(ColourArray, VertexColoursAreTheAffineValuesOnTheRunsRange) {
  const ViewerScene s = scene();
  ASSERT_EQ(s.display.colour_array, "Pressure");
  ASSERT_TRUE(s.display.point_arrays);
  viewer::Run run(s);
  run.advance_to(s.objects.steps);
  FrameBuilder builder;
  Frame f;
  builder.build(run.recording(), 3, {}, Box(), s.objects.surface, s.display, f);
  EXPECT_EQ(f.colour_array, "Pressure");
  ASSERT_EQ(f.drawn_bubbles.size(), 2u);
  // Every vertex: the colour rule of 2x + 3y - z there (float positions: a few 1e-7 of the range).
  EXPECT_LT(worst_colour_error(f), 2e-5);
  // The range is the run's: the extremes over every step's vertices.
  const auto [lo, hi] = affine_range(run.recording(), s.objects.surface);
  EXPECT_NEAR(f.scalar_min, lo, 1e-9 * (hi - lo));
  EXPECT_NEAR(f.scalar_max, hi, 1e-9 * (hi - lo));
  // Not one colour a bubble: a bubble 0.6 across spans 2.2 units of pressure.
  EXPECT_GT(distinct_colours(f, 0).size(), 50u);
  EXPECT_GT(distinct_colours(f, 1).size(), 50u);

  // The same builder, another step: the kept ranges give the same run range.
  Frame g;
  builder.build(run.recording(), 6, {}, Box(), s.objects.surface, s.display, g);
  EXPECT_EQ(g.scalar_min, f.scalar_min);
  EXPECT_EQ(g.scalar_max, f.scalar_max);
  EXPECT_LT(worst_colour_error(g), 2e-5);

  // Per step: the drawn step's own extremes, narrower than the run's.
  FrameOptions per = s.display;
  per.range_per_step = true;
  builder.build(run.recording(), 3, {}, Box(), s.objects.surface, per, g);
  const auto [slo, shi] = affine_range(run.recording(), s.objects.surface, 3);
  EXPECT_NEAR(g.scalar_min, slo, 1e-9 * (shi - slo));
  EXPECT_NEAR(g.scalar_max, shi, 1e-9 * (shi - slo));
  EXPECT_GT(slo - lo + hi - shi, 0.1 * (hi - lo));
  EXPECT_LT(worst_colour_error(g), 2e-5);

  // The scene's explicit range applies to the array.
  FrameOptions fixed = s.display;
  fixed.scalar_min = -1;
  fixed.scalar_max = 1;
  builder.build(run.recording(), 3, {}, Box(), s.objects.surface, fixed, g);
  EXPECT_EQ(g.scalar_min, -1);
  EXPECT_EQ(g.scalar_max, 1);
  EXPECT_LT(worst_colour_error(g), 2e-5);
}

// Bubbles at their own depths (multi-resolution) and the spline display sample their own
// vertices: each bubble's values are found at its own offset.
TEST_F(ColourArray, OwnDepthsAndSplinesAreColouredAtTheirVertices) {
  const ViewerScene s = scene();
  viewer::Run run(s);
  run.advance_to(3);
  FrameBuilder builder;
  Frame f;
  FrameOptions own = s.display;
  own.bubble_depth[run.recording().step(2)[0].id] = 3;  // 3072 triangles beside 192
  builder.build(run.recording(), 2, {}, Box(), s.objects.surface, own, f);
  EXPECT_GT(f.first_index[1] - f.first_index[0], 10 * (f.first_index[2] - f.first_index[1]));
  EXPECT_LT(worst_colour_error(f), 2e-5);

  FrameOptions spline = s.display;
  spline.surface_kind = SurfaceKind::spline;
  builder.build(run.recording(), 2, {}, Box(), s.objects.surface, spline, f);
  ASSERT_EQ(f.surface_kind, SurfaceKind::spline);
  EXPECT_EQ(f.vertices_outside, 0);  // cubes: the spline stays in its cell
  EXPECT_LT(worst_colour_error(f), 2e-5);
  double lo = INFINITY, hi = -INFINITY;  // the splines' extremes over the recorded steps
  for (int k = 0; k < run.recording().size(); ++k)
    for (const flow::RecordedBubble& b : run.recording().step(k))
      for (const Vec3& p : geometry::spline_bubble(b.cell, s.objects.surface.depth + 1).positions)
        lo = std::min(lo, pressure(p)), hi = std::max(hi, pressure(p));
  EXPECT_NEAR(f.scalar_min, lo, 1e-9 * (hi - lo));
  EXPECT_NEAR(f.scalar_max, hi, 1e-9 * (hi - lo));
}

// The viewer's Save keeps the point array, or the scalar chosen instead.
TEST_F(ColourArray, SaveWritesTheColourArray) {
  const io::Scene original = io::load_scene(file("scene.json"));
  ViewerScene v = apps::make_viewer_scene(original);
  const std::vector<flow::SeedCell> seeds = v.objects.seeds;
  EXPECT_EQ(apps::edited_scene(original, seeds, v).colour.array, "Pressure");
  v.display.colour_array.clear();
  v.display.scalar = ColourScalar::speed;
  const io::Scene edited = apps::edited_scene(original, seeds, v);
  EXPECT_EQ(edited.colour.array, "");
  EXPECT_EQ(edited.colour.scalar, ColourScalar::speed);
}

TEST_F(ColourArray, KeptRangesFollowTheSurfaceAndANewRun) {
  ViewerScene s = scene();
  FrameBuilder builder;
  Frame f;
  {
    viewer::Run run(s);
    run.advance_to(4);
    builder.build(run.recording(), 1, {}, Box(), s.objects.surface, s.display, f);
    // Depth 0: other vertices, so another range, built again rather than kept.
    geometry::SurfaceOptions coarse = s.objects.surface;
    coarse.depth = 0;
    builder.build(run.recording(), 1, {}, Box(), coarse, s.display, f);
    const auto [lo, hi] = affine_range(run.recording(), coarse);
    EXPECT_NEAR(f.scalar_min, lo, 1e-9 * (hi - lo));
    EXPECT_NEAR(f.scalar_max, hi, 1e-9 * (hi - lo));
  }
  // A new run with a moved seed (its recording may reuse the old one's memory): step 0's
  // bubbles differ, so its range is sampled again.
  s.objects.seeds[0].cell = s.objects.seeds[1].cell;
  for (Vec3& c : s.objects.seeds[0].cell.corners) c += Vec3(0, 2.5, 0);
  viewer::Run run(s);
  run.advance_to(4);
  builder.build(run.recording(), 2, {}, Box(), s.objects.surface, s.display, f);
  const auto [lo, hi] = affine_range(run.recording(), s.objects.surface);
  EXPECT_NEAR(f.scalar_min, lo, 1e-9 * (hi - lo));
  EXPECT_NEAR(f.scalar_max, hi, 1e-9 * (hi - lo));
  EXPECT_LT(worst_colour_error(f), 2e-5);
}

TEST_F(ColourArray, TheBarIsTitledByTheArraysName) {
  const ViewerScene s = scene();
  viewer::Run run(s);
  FrameBuilder builder;
  Frame f;
  builder.build(run.recording(), 0, {}, Box(), s.objects.surface, s.display, f);
  Box box;
  box.add(f.bubble_bounds);
  const Overlay o = make_overlay(f, frame_box(box, 4.0 / 3), 640, 480, true, false);
  int titled = 0;
  for (const OverlayText& t : o.texts) {
    titled += t.text == "Pressure";
    EXPECT_EQ(t.text.find("volume"), std::string::npos) << t.text;
  }
  EXPECT_EQ(titled, 1);
}

TEST_F(ColourArray, AnUnknownArrayIsTheRunsErrorAndTheBuildersToo) {
  write_scene("bad.json", "Nope");
  std::string message;
  try {
    apps::load_for_viewer(file("bad.json"));
  } catch (const InvalidInput& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("colour.array"), std::string::npos) << message;
  EXPECT_NE(message.find("'Nope'"), std::string::npos) << message;
  EXPECT_NE(message.find("Pressure"), std::string::npos) << message;
  // `bubbles run` says the same, and so do render and view (exit 1).
  EXPECT_EQ(run_bubbles("run " + file("bad.json") + " --out " + file("out"), file("run.log")), 1);
  EXPECT_NE(read_text(file("run.log")).find(message), std::string::npos)
      << read_text(file("run.log"));
  EXPECT_EQ(
      run_bubbles("render " + file("bad.json") + " --out " + file("x.png"), file("render.log")), 1);
  EXPECT_NE(read_text(file("render.log")).find(message), std::string::npos);
  EXPECT_EQ(run_bubbles("render " + file("scene.json") + " --array Nope --out " + file("x.png"),
                        file("flag.log")),
            1);
  EXPECT_NE(read_text(file("flag.log")).find("--array 'Nope'"), std::string::npos);
  EXPECT_NE(read_text(file("flag.log")).find("Pressure"), std::string::npos);
  EXPECT_FALSE(fs::exists(file("x.png")));

  // The builder itself: a name the arrays lack, and a field without arrays.
  ViewerScene s = scene();
  viewer::Run run(s);
  FrameBuilder builder;
  Frame f;
  FrameOptions o = s.display;
  o.colour_array = "Density";
  try {
    builder.build(run.recording(), 0, {}, Box(), s.objects.surface, o, f);
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'Density'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Pressure"), std::string::npos) << e.what();
  }
  o.point_arrays = nullptr;
  EXPECT_THROW(builder.build(run.recording(), 0, {}, Box(), s.objects.surface, o, f), InvalidInput);
}

TEST_F(ColourArray, ARunsOutputGivesTheScenesColours) {
  ASSERT_EQ(run_bubbles("run " + file("scene.json") + " --out " + file("run")), 0);
  const RunOutput out = open_run_output(file("run"));
  ASSERT_EQ(out.steps.size(), 7u);
  EXPECT_EQ(out.colour_array, "Pressure");  // the .vtp's active scalars
  // The default is the run's array; --scalar switches it off, --array names another.
  CommandOptions o;
  EXPECT_EQ(output_colour_array(o, false, "", out), "Pressure");
  EXPECT_EQ(output_colour_array(o, true, "", out), "");  // --scene without colour.array
  o.scalar = ColourScalar::speed;
  EXPECT_EQ(output_colour_array(o, false, "", out), "");

  // The scene path and the run's files, step 4, each on its run range.
  const ViewerScene s = scene();
  viewer::Run run(s);
  run.advance_to(s.objects.steps);
  FrameBuilder builder;
  Frame from_scene;
  builder.build(run.recording(), 4, {}, Box(), s.objects.surface, s.display, from_scene);
  std::vector<OutputBubbles> steps;
  for (const OutputStep& st : out.steps) steps.push_back(read_output_bubbles(st.ply, "Pressure"));
  FrameOptions display;
  display.colour_array = "Pressure";
  display.colour_map = "coolwarm";
  const flow::ColourRange range = output_range(steps, display);
  // The files hold float values: the range to float rounding.
  const double span = from_scene.scalar_max - from_scene.scalar_min;
  EXPECT_NEAR(range.min, from_scene.scalar_min, 1e-6 * span);
  EXPECT_NEAR(range.max, from_scene.scalar_max, 1e-6 * span);
  Frame from_files;
  output_frame(out.steps[4], steps[4], display, range, Box(), {}, from_files);
  EXPECT_EQ(from_files.colour_array, "Pressure");
  // Every vertex of the scene's frame (seam copies included) has a vertex of the file at the
  // same float position, with the same colour to float rounding.
  std::map<std::tuple<float, float, float>, const MeshVertex*> by_position;
  for (const MeshVertex& v : from_files.bubbles.vertices)
    by_position[{v.position[0], v.position[1], v.position[2]}] = &v;
  ASSERT_EQ(steps[4].positions.size(), by_position.size());
  double worst = 0;
  std::size_t matched = 0;
  for (const MeshVertex& v : from_scene.bubbles.vertices) {
    const auto it = by_position.find({v.position[0], v.position[1], v.position[2]});
    if (it == by_position.end()) continue;
    ++matched;
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, double(std::abs(v.colour[k] - it->second->colour[k])));
  }
  EXPECT_EQ(matched, from_scene.bubbles.vertices.size());
  EXPECT_LT(worst, 2e-5);

  // A property the files lack: the error names the file and lists what they have.
  try {
    read_output_bubbles(out.steps[0].ply, "Density");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(out.steps[0].ply), std::string::npos) << m;
    EXPECT_NE(m.find("'Density'"), std::string::npos) << m;
    EXPECT_NE(m.find("bubble_id, volume, relative_volume, speed"), std::string::npos) << m;
    EXPECT_NE(m.find("Pressure"), std::string::npos) << m;
  }
  EXPECT_EQ(run_bubbles("render " + file("run") + " --array Density --out " + file("y.png"),
                        file("density.log")),
            1);
  EXPECT_NE(read_text(file("density.log")).find("'Density'"), std::string::npos);
  EXPECT_EQ(run_bubbles("render " + file("run") + " --step 4 --out " + file("y.png")), 0);
  EXPECT_TRUE(fs::exists(file("y.png")));
}

// The picture: unlit and without multisampling a bubble coloured by its scalar is one colour;
// coloured by the pressure it is many.
TEST_F(ColourArray, APictureShowsTheArrayAcrossEachBubble) {
  ViewerScene s = scene();
  viewer::Run run(s);
  FrameBuilder builder;
  Frame f;
  HeadlessRenderer r(320, 240, 0);
  RenderOptions opt;
  opt.lighting = false;
  opt.colour_bar = opt.axes = opt.domain = false;
  const auto colours = [&](const FrameOptions& display) {
    builder.build(run.recording(), 0, {}, Box(), s.objects.surface, display, f);
    const Image im = r.render(f, frame_box(f.bubble_bounds, 320.0 / 240), opt);
    std::set<std::tuple<int, int, int>> c;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const auto* p = im.pixel(x, y);
        if (p[0] < 250 || p[1] < 250 || p[2] < 250) c.insert({p[0], p[1], p[2]});
      }
    return c.size();
  };
  FrameOptions by_array = s.display;
  by_array.range_per_step = true;  // the whole map over the step's pressures
  EXPECT_GT(colours(by_array), 100u);
  FrameOptions by_scalar = s.display;
  by_scalar.colour_array.clear();
  EXPECT_LE(colours(by_scalar), 2u);
}

// Real data: the blunt fin's PLOT3D pressure (computed as VTK does, docs/flow.md) on bubbles in
// front of the fin. Every vertex's colour is the pressure the field's arrays give there, on a
// range inside the dataset's own, and bubbles in the shock's gradient show many colours.
TEST(ColourArrayRealData, TheBluntFinsPressure) {
  const std::string dir = std::string(BUBBLES_SOURCE_DIR) + "/data/real/";
  const fs::path scene_file = fs::path(::testing::TempDir()) /
                              ("bubbles_fin_pressure_" + std::to_string(::getpid()) + ".json");
  std::ofstream(scene_file)
      << "{\"field\": {\"type\": \"plot3d\", \"grid\": \"" << dir << "bluntfinxyz.bin\", "
      << "\"solution\": \"" << dir << "bluntfinq.bin\"},\n"
      << " \"seeds\": [{\"type\": \"rake\", \"name\": \"high\", \"start\": [-2, 0.3, 0.6], "
         "\"end\": [-2, 0.3, 2.5], \"sizes\": [0.25, 0.25, 0.25]}],\n"
         " \"integration\": {\"method\": \"rk4\", \"dt\": 0.02, \"steps\": 40},\n"
         " \"surface\": {\"depth\": 2}, \"colour\": {\"array\": \"Pressure\", \"map\": "
         "\"coolwarm\"}}\n";
  const ViewerScene s = apps::load_for_viewer(scene_file.string());
  fs::remove(scene_file);
  ASSERT_TRUE(s.display.point_arrays);
  const flow::PointArrays& arrays = *s.display.point_arrays;
  const std::size_t k = arrays.find("Pressure");
  ASSERT_LT(k, arrays.size());
  double data_lo = INFINITY, data_hi = -INFINITY;
  for (std::size_t b = 0; b < arrays.block_count(); ++b)
    for (const double v : arrays.values(k, b))
      data_lo = std::min(data_lo, v), data_hi = std::max(data_hi, v);
  viewer::Run run(s);
  run.advance_to(40);
  FrameBuilder builder;
  Frame f;
  builder.build(run.recording(), 40, {}, Box(), s.objects.surface, s.display, f);
  EXPECT_EQ(f.colour_array, "Pressure");
  EXPECT_GE(f.scalar_min, data_lo);
  EXPECT_LE(f.scalar_max, data_hi);
  EXPECT_GT(f.scalar_max - f.scalar_min, 0.5);  // the bubbles pass through the shock
  double worst = 0;
  std::vector<Vec3> at;
  for (const MeshVertex& v : f.bubbles.vertices)
    at.emplace_back(v.position[0], v.position[1], v.position[2]);
  const std::vector<double> p = arrays.sample(k, at);
  for (std::size_t i = 0; i < at.size(); ++i) {
    const Vec3 want = flow::colour_of(p[i], {f.scalar_min, f.scalar_max}, "coolwarm");
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, double(std::abs(f.bubbles.vertices[i].colour[c] - want[c])));
  }
  EXPECT_LT(worst, 1e-4);  // float positions against the frame's doubles
  std::size_t most = 0;
  for (std::size_t b = 0; b < f.drawn_bubbles.size(); ++b)
    most = std::max(most, distinct_colours(f, b).size());
  EXPECT_GT(most, 100u);
}
