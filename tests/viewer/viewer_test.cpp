// The viewer: camera maths, frames, headless renders checked by their content, the render
// command, and the interactive window under Xvfb with scripted input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "flow/analytic.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"
#include "geometry/obstacle.h"
#include "geometry/spline_bubble.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "io/mesh_io.h"
#include "tests/support/temp_dir_test.h"
#include "viewer/commands.h"
#include "viewer/frame.h"
#include "viewer/headless.h"
#include "viewer/scene.h"
#include "viewer/script.h"
#include "viewer/window.h"

namespace fs = std::filesystem;
using namespace bubbles;
using namespace bubbles::viewer;

namespace {

// Rigid rotation about z; two axis-aligned cube seeds on the x axis, 0.6 and 1.0 on a side.
ViewerScene two_cubes(double dt = 0.1) {
  ViewerScene s;
  s.name = "two cubes";
  s.objects.field = std::shared_ptr<const flow::VectorField>(flow::make_analytic_field("rotation"));
  s.objects.simulation.dt = dt;
  flow::BoxSeed small, large;
  small.centre = Vec3(-1, 0, 0);
  small.size = Vec3::Constant(0.6);
  large.centre = Vec3(1, 0, 0);
  large.size = Vec3::Constant(1.0);
  s.objects.seeds = {{"seeds[0]", "small", flow::seed_box(small)},
                     {"seeds[1]", "large", flow::seed_box(large)}};
  s.objects.steps = 10;
  s.display.scalar = ColourScalar::volume;
  return s;
}

Frame frame_of(const ViewerScene& scene, int step, FrameBuilder& builder) {
  Run run(scene);
  run.advance_to(step);
  Frame f;
  builder.build(run.recording(), step, scene.objects.obstacles, domain_box(scene),
                scene.objects.surface, scene.display, f);
  return f;
}

Vec3 pixel_rgb(const Image& im, int x, int y) {
  const auto* p = im.pixel(x, y);
  return Vec3(p[0], p[1], p[2]) / 255.0;
}

Vec3 centroid(const geometry::HexCell& c) {
  Vec3 m = Vec3::Zero();
  for (const Vec3& p : c.corners) m += p / 8.0;
  return m;
}

}  // namespace

TEST(ViewerCamera, ProjectsTheTargetToTheCentreAndRaysHitWhatTheyProject) {
  Box box;
  box.add(Vec3(-1, -2, -3));
  box.add(Vec3(3, 2, 1));
  const Camera c = fit_camera(box, 40, 25);
  EXPECT_NEAR((c.target - Vec3(1, 0, -1)).norm(), 0, 1e-12);
  const auto centre = project(c, 640, 480, c.target);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 320, 1e-9);
  EXPECT_NEAR(centre->y(), 240, 1e-9);
  // Every corner of the box is in view.
  for (int i = 0; i < 8; ++i) {
    const Vec3 p((i & 1) ? 3 : -1, (i & 2) ? 2 : -2, (i & 4) ? 1 : -3);
    const auto q = project(c, 640, 480, p);
    ASSERT_TRUE(q);
    EXPECT_GT(q->x(), 0);
    EXPECT_LT(q->x(), 640);
    EXPECT_GT(q->y(), 0);
    EXPECT_LT(q->y(), 480);
    Vec3 o, d;
    pixel_ray(c, 640, 480, q->x(), q->y(), o, d);
    EXPECT_NEAR(((p - o) - (p - o).dot(d) * d).norm(), 0, 1e-9);  // p lies on the ray
  }
  // Azimuth 0, elevation 0 looks along +y with z up and x to the right.
  const Camera front = fit_camera(box, 0, 0);
  EXPECT_NEAR((front.forward() - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_GT(project(front, 100, 100, front.target + Vec3(1, 0, 0))->x(), 50);
  EXPECT_LT(project(front, 100, 100, front.target + Vec3(0, 0, 1))->y(), 50);
}

TEST(ViewerFrame, OneBufferForAllBubblesWithTheirColourMapColours) {
  const ViewerScene scene = two_cubes();
  FrameBuilder builder;
  const Frame f = frame_of(scene, 0, builder);
  ASSERT_EQ(f.drawn_bubbles.size(), 2u);
  const std::size_t tris = geometry::triangle_count(scene.objects.surface.depth);
  EXPECT_EQ(f.bubbles.indices.size(), 2 * 3 * tris);
  ASSERT_EQ(f.first_index.size(), 3u);
  EXPECT_EQ(f.first_index[1], 3 * tris);
  // Seam-split vertices: more than the topology's, half of the buffer each.
  EXPECT_GT(f.bubbles.vertices.size(), 2u * geometry::vertex_count(scene.objects.surface.depth));
  EXPECT_EQ(f.bubbles.vertices.size() % 2, 0u);
  // Automatic range: the small cube is the bottom of the map, the large one the top.
  EXPECT_NEAR(f.scalar_min, 0.216, 1e-9);
  EXPECT_NEAR(f.scalar_max, 1.0, 1e-9);
  const Vec3 lo = flow::colour_map(0.0), hi = flow::colour_map(1.0);
  const std::size_t half = f.bubbles.vertices.size() / 2;
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(f.bubbles.vertices[0].colour[k], static_cast<float>(lo[k]));
    EXPECT_FLOAT_EQ(f.bubbles.vertices[half].colour[k], static_cast<float>(hi[k]));
  }
  // Unit normals, texture coordinates in the atlas, 12 edges a cell, no traces asked for.
  for (const MeshVertex& v : f.bubbles.vertices) {
    EXPECT_NEAR(std::sqrt(v.normal[0] * v.normal[0] + v.normal[1] * v.normal[1] +
                          v.normal[2] * v.normal[2]),
                1.0, 1e-5);
    EXPECT_GE(v.uv[0], 0.0f);
    EXPECT_LE(v.uv[0], 1.0f);
  }
  EXPECT_EQ(f.cell_edges.vertices.size(), 2u * 24u);
  EXPECT_TRUE(f.streamlines.vertices.empty());
  EXPECT_TRUE(f.domain.vertices.empty());  // the rotation field is unbounded
}

TEST(ViewerFrame, EachBubbleCanHaveItsOwnDepth) {
  // Multi-resolution: the large cube at depth 3, the small one at the scene's depth 2, in one
  // buffer; the large one's vertices are exactly its depth-3 surface.
  ViewerScene scene = two_cubes();
  scene.objects.surface.depth = 2;
  FrameBuilder builder;
  const Frame plain = frame_of(scene, 0, builder);
  const std::int64_t large = plain.drawn_bubbles[1].id;
  scene.display.bubble_depth[large] = 3;
  const Frame f = frame_of(scene, 0, builder);
  ASSERT_EQ(f.first_index.size(), 3u);
  EXPECT_EQ(f.first_index[1], 3 * geometry::triangle_count(2));
  EXPECT_EQ(f.first_index[2] - f.first_index[1], 3 * geometry::triangle_count(3));
  // The small bubble is unchanged; the large one has the depth-3 surface's positions.
  const std::size_t small_vertices = f.bubbles.indices[f.first_index[1]];
  for (std::size_t i = 0; i < small_vertices; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(f.bubbles.vertices[i].position[k], plain.bubbles.vertices[i].position[k]);
  geometry::SurfaceOptions so = scene.objects.surface;
  so.depth = 3;
  const geometry::Surface deep = geometry::make_surface(f.drawn_bubbles[1].cell, so);
  for (std::uint32_t i = f.first_index[1]; i < f.first_index[2]; ++i) {
    const MeshVertex& v = f.bubbles.vertices[f.bubbles.indices[i]];
    double best = 1e30;
    for (const Vec3& p : deep.positions)
      best = std::min(best, (p - Vec3(v.position[0], v.position[1], v.position[2])).norm());
    ASSERT_LT(best, 1e-6) << "index " << i;
    if (i > f.first_index[1] + 300) break;  // a sample is enough
  }
}

TEST(ViewerFrame, PicksTheBubbleInFrontAndTracesFollowTheCorners) {
  ViewerScene scene = two_cubes();
  scene.display.streamlines = true;
  scene.display.tubes = true;
  FrameBuilder builder;
  const Frame f = frame_of(scene, 4, builder);
  ASSERT_EQ(f.drawn_bubbles.size(), 2u);
  for (int b = 0; b < 2; ++b) {
    const Vec3 c = centroid(f.drawn_bubbles[b].cell);
    double t = 0;
    EXPECT_EQ(pick_bubble(f, c + Vec3(0, 0, 10), Vec3(0, 0, -1), &t), b);
    EXPECT_GT(t, 9.0);
    EXPECT_LT(t, 10.0);
  }
  EXPECT_EQ(pick_bubble(f, Vec3(0, 0, 10), Vec3(0, 0, -1)), -1);  // between the two
  // 8 corner paths of 4 segments each per bubble, tubes of 8 triangles per step per bubble.
  EXPECT_EQ(f.streamlines.vertices.size(), 2u * 8u * 4u * 2u);
  EXPECT_EQ(f.tubes.indices.size(), 2u * 8u * 4u * 3u);
  // A streamline of a rigid rotation stays on its circle.
  const auto& v = f.streamlines.vertices;
  for (std::size_t i = 0; i < 8; ++i) {
    const double r0 = std::hypot(v[2 * i].position[0], v[2 * i].position[1]);
    const double r1 = std::hypot(v[2 * i + 1].position[0], v[2 * i + 1].position[1]);
    EXPECT_NEAR(r0, r1, 1e-5);
  }
}

TEST(ViewerScript, ParsesCommandsAndNamesTheBadOne) {
  const auto s = parse_script("wait 5; key n\nstep 3 ;screenshot a.png; click 10 20.5; quit");
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].verb, "wait");
  EXPECT_EQ(s[0].count, 5);
  EXPECT_EQ(s[1].args[0], "n");
  EXPECT_EQ(s[2].count, 3);
  EXPECT_EQ(s[4].numbers[1], 20.5);
  try {
    parse_script("wait 1; jump 3");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("command 2 ' jump 3'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_script("wait -1"), InvalidInput);
  EXPECT_THROW(parse_script("click 1"), InvalidInput);
}

TEST(ViewerCommands, ParsesOptionsAndRejectsUnknownOnes) {
  const auto o = parse_command_options(
      "render", {"scene.json", "--step", "7", "--size", "320x200", "--camera", "10,20,5",
                 "--scalar", "speed", "--texture", "--range", "0,2"});
  EXPECT_EQ(o.scene, "scene.json");
  EXPECT_EQ(o.step, 7);
  EXPECT_EQ(o.width, 320);
  EXPECT_EQ(o.height, 200);
  EXPECT_EQ((*o.camera)[2], 5);
  EXPECT_EQ(*o.scalar, ColourScalar::speed);
  EXPECT_TRUE(o.render.texture);
  EXPECT_THROW(parse_command_options("render", {"s", "--bogus"}), InvalidInput);
  EXPECT_THROW(parse_command_options("render", {"s", "--size", "10"}), InvalidInput);
  EXPECT_THROW(parse_command_options("render", {"--step", "1"}), InvalidInput);  // no scene
  EXPECT_THROW(parse_command_options("view", {"s", "--out", "x.png"}), InvalidInput);
}

TEST(ViewerFrame, DrawsAdaptiveBubblesWithTheirOwnTriangles) {
  ViewerScene scene = two_cubes();
  // Flattened to 8% and two corners moved in the plane (a flattened box alone is an affine
  // image of a cube, whose bubble bends by 18 degrees and is not refined by default): the rims
  // bend by more than the threshold, and the refined surfaces, which are smoother, are kept.
  for (auto& seed : scene.objects.seeds) {
    auto& c = seed.cell.corners;
    const double size = (c[1] - c[0]).norm();
    for (Vec3& p : c) p.z() *= 0.08;
    c[6] += size * Vec3(0.1, 0.05, 0);
    c[1] += size * Vec3(0.05, -0.08, 0);
  }
  scene.objects.surface.adaptive.enabled = false;  // the scene asks for uniform depth
  apply_overrides(parse_command_options("render", {"s", "--adaptive"}), scene);
  ASSERT_TRUE(scene.objects.surface.adaptive.enabled);
  FrameBuilder builder;
  const Frame f = frame_of(scene, 3, builder);
  ASSERT_EQ(f.drawn_bubbles.size(), 2u);
  ASSERT_EQ(f.first_index.size(), 3u);
  const std::size_t uniform = geometry::triangle_count(scene.objects.surface.depth);
  for (std::size_t b = 0; b < 2; ++b) {
    const geometry::Surface s =
        geometry::make_surface(f.drawn_bubbles[b].cell, scene.objects.surface);
    ASSERT_TRUE(geometry::is_adaptive(s));
    const std::size_t tris = geometry::surface_triangles(s).size();
    EXPECT_GT(tris, uniform);
    EXPECT_LE(tris, 2 * uniform);  // the default budget
    EXPECT_EQ(f.first_index[b + 1] - f.first_index[b], 3 * tris) << "bubble " << b;
  }
  for (const std::uint32_t i : f.bubbles.indices) ASSERT_LT(i, f.bubbles.vertices.size());
  // Without a flag the scene's own setting stays (on by default); --uniform turns it off, and
  // the two flags together are refused.
  ViewerScene plain = two_cubes();
  apply_overrides(parse_command_options("render", {"s"}), plain);
  EXPECT_TRUE(plain.objects.surface.adaptive.enabled);
  plain.objects.surface.adaptive.enabled = false;
  apply_overrides(parse_command_options("render", {"s"}), plain);
  EXPECT_FALSE(plain.objects.surface.adaptive.enabled);
  plain.objects.surface.adaptive.enabled = true;
  apply_overrides(parse_command_options("render", {"s", "--uniform"}), plain);
  EXPECT_FALSE(plain.objects.surface.adaptive.enabled);
  EXPECT_THROW(parse_command_options("render", {"s", "--uniform", "--adaptive"}), InvalidInput);
}

// Headless renders -----------------------------------------------------------------------------

TEST(ViewerHeadless, ShowsEachBubblesColourWhereItsCentroidProjects) {
  const ViewerScene scene = two_cubes();
  FrameBuilder builder;
  const Frame f = frame_of(scene, 0, builder);
  const int w = 400, h = 300;
  const Camera cam = fit_camera(f.bounds, 0, 0);  // head-on: the front faces face the light
  HeadlessRenderer r(w, h);
  RenderOptions opt;
  const Image im = r.render(f, cam, opt);
  ASSERT_EQ(im.width, w);
  // The background is not everything, nor nothing.
  std::size_t background = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if ((pixel_rgb(im, x, y) - opt.background).norm() < 1e-6) ++background;
    }
  }
  EXPECT_LT(background, static_cast<std::size_t>(0.9 * w * h));
  EXPECT_GT(background, static_cast<std::size_t>(0.3 * w * h));
  for (int b = 0; b < 2; ++b) {
    const auto q = project(cam, w, h, centroid(f.drawn_bubbles[b].cell));
    ASSERT_TRUE(q);
    const Vec3 want = flow::colour_map(b == 0 ? 0.0 : 1.0);
    const Vec3 got = pixel_rgb(im, static_cast<int>(q->x()), static_cast<int>(q->y()));
    EXPECT_LT((got - want).lpNorm<Eigen::Infinity>(), 0.03)
        << "bubble " << b << ": got " << got.transpose() << ", want " << want.transpose();
  }
  // Between the two bubbles: background.
  const auto mid = project(cam, w, h, Vec3(0, 0, 0));
  EXPECT_LT((pixel_rgb(im, int(mid->x()), int(mid->y())) - opt.background).norm(), 1e-6);
}

TEST(ViewerHeadless, TexturedBubbleShowsBothCheckerColours) {
  ViewerScene scene = two_cubes();
  scene.objects.seeds.resize(1);  // the small cube alone: colour at the middle of the bar
  FrameBuilder builder;
  const Frame f = frame_of(scene, 0, builder);
  const Vec3 colour = flow::colour_map(0.5);
  const int w = 240, h = 240;
  HeadlessRenderer r(w, h, 0);  // no multisampling: every pixel one of the two colours
  RenderOptions opt;
  opt.texture = true;
  opt.lighting = false;
  opt.colour_bar = false;
  const Image im = r.render(f, fit_camera(f.bounds, 30, 20), opt);
  int light = 0, dark = 0, other = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Vec3 p = pixel_rgb(im, x, y);
      if ((p - opt.background).norm() < 1e-6) continue;
      if ((p - colour).lpNorm<Eigen::Infinity>() < 1.5 / 255) {
        ++light;
      } else if ((p - kCheckerDark * colour).lpNorm<Eigen::Infinity>() < 1.5 / 255) {
        ++dark;
      } else {
        ++other;
      }
    }
  }
  const int bubble = light + dark + other;
  EXPECT_GT(bubble, w * h / 10);
  EXPECT_GT(light, bubble / 5);
  EXPECT_GT(dark, bubble / 5);
  EXPECT_LT(other, bubble / 20);  // only the cell edges' neighbours, never a third colour
  // Without the texture: one colour only.
  opt.texture = false;
  const Image plain = r.render(f, fit_camera(f.bounds, 30, 20), opt);
  int dark_plain = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if ((pixel_rgb(plain, x, y) - kCheckerDark * colour).lpNorm<Eigen::Infinity>() < 1.5 / 255) {
        ++dark_plain;
      }
    }
  }
  EXPECT_EQ(dark_plain, 0);
}

class ViewerFiles : public bubbles::testing::TempDirTest {};

TEST_F(ViewerFiles, TwoRendersOfTheSameInputAreIdentical) {
  const ViewerScene scene = two_cubes();
  FrameBuilder b1, b2;
  const Frame f1 = frame_of(scene, 3, b1), f2 = frame_of(scene, 3, b2);
  RenderOptions opt;
  opt.texture = true;
  opt.framed = true;
  const Camera cam = fit_camera(f1.bounds);
  render_png(f1, cam, 320, 240, opt, file("a.png"));
  render_png(f2, cam, 320, 240, opt, file("b.png"));
  const auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = bytes(file("a.png")), b = bytes(file("b.png"));
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(entries(), (std::set<std::string>{"a.png", "b.png"}));  // no temporary left
  const Image im = read_png(file("a.png"));
  EXPECT_EQ(im.width, 320);
  EXPECT_EQ(im.height, 240);
}

TEST_F(ViewerFiles, RenderCommandWritesOneStepOrEveryStep) {
  const SceneFileLoader load = [](const std::string& name) {
    if (name != "cubes") throw IoError("no scene '" + name + "'");
    return two_cubes();
  };
  ASSERT_EQ(
      run_render({"cubes", "--step", "3", "--out", file("s3.png"), "--size", "200x150"}, load), 0);
  const Image s3 = read_png(file("s3.png"));
  EXPECT_EQ(s3.width, 200);
  EXPECT_EQ(s3.height, 150);
  ASSERT_EQ(run_render({"cubes", "--frames", file("run"), "--steps", "2", "--size", "64x48"}, load),
            0);
  for (const char* n : {"frame_00000.png", "frame_00001.png", "frame_00002.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(file("run")) / n)) << n;
  }
  EXPECT_FALSE(fs::exists(fs::path(file("run")) / "frame_00003.png"));
  // The bubbles move: step 0 and step 2 differ.
  EXPECT_NE(read_png(file("run/frame_00000.png")).rgba, read_png(file("run/frame_00002.png")).rgba);
  EXPECT_THROW(run_render(std::vector<std::string>{"nothing"}, load), IoError);
}

// The window under Xvfb ----------------------------------------------------------------------

// The test binary runs itself under xvfb-run with BUBBLES_VIEWER_WINDOW set; that child opens
// the window with a script and exits with run_window's code.
TEST_F(ViewerFiles, WindowPlaysStepsOnKeysAndScreenshotsDiffer) {
  if (const char* script = std::getenv("BUBBLES_VIEWER_WINDOW")) {
    WindowOptions o;
    o.width = 480;
    o.height = 360;
    o.script = script;
    const int code = run_window(two_cubes(), o);
    std::error_code ec;
    fs::remove_all(dir_, ec);  // exit() skips TearDown
    std::exit(code);
  }
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
  }
  const std::string a = file("step0.png"), b = file("step5.png");
  const std::string script = "wait 3; screenshot " + a +
                             "; key n; key n; key n; key n; key n; wait 2; screenshot " + b +
                             "; quit";
  // This executable, resolved now (in the child shell /proc/self would be the shell).
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  const std::string run = "BUBBLES_VIEWER_WINDOW='" + script +
                          "' xvfb-run -a -s '-screen 0 640x480x24' '" + exe +
                          "' --gtest_filter=ViewerFiles.WindowPlaysStepsOnKeysAndScreenshotsDiffer"
                          " > '" +
                          file("log.txt") + "' 2>&1";
  const int status = std::system(run.c_str());
  std::ifstream log(file("log.txt"));
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  const Image i0 = read_png(a), i5 = read_png(b);
  EXPECT_EQ(i0.width, 480);
  EXPECT_EQ(i0.height, 360);
  ASSERT_EQ(i0.rgba.size(), i5.rgba.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < i0.rgba.size(); i += 4) {
    if (i0.rgba[i] != i5.rgba[i] || i0.rgba[i + 1] != i5.rgba[i + 1] ||
        i0.rgba[i + 2] != i5.rgba[i + 2]) {
      ++differ;
    }
  }
  EXPECT_GT(differ, 1000u) << text;  // the bubbles turned by 0.5 rad about z
  EXPECT_NE(text.find("(step 5)"), std::string::npos) << text;
}

// The spline display (Fig. 1-2) ----------------------------------------------------------------

namespace {

// The concave cell of data/cells/fig01-concave.txt: corner 6 pushed 80% toward the centre (and
// corner 1 in a little), deep enough that the spline bubble through the 8 corners leaves it.
geometry::HexCell fig01_concave_cell() {
  geometry::HexCell c;
  c.corners = {Vec3(0, 0, 0), Vec3(0.85, 0.15, 0.15), Vec3(1, 1, 0),       Vec3(0, 1, 0),
               Vec3(0, 0, 1), Vec3(1, 0, 1),          Vec3(0.6, 0.6, 0.6), Vec3(0, 1, 1)};
  return c;
}

// The cell's bounding volume (its 48 control triangles) as a solid with exact inside tests.
geometry::Obstacle cell_solid(const geometry::HexCell& cell) {
  std::vector<Vec3> control(26);
  geometry::control_positions(cell.corners, control.data());
  return geometry::Obstacle("cell", control, geometry::surface_topology(0).levels[0].triangles);
}

}  // namespace

// The spline bubble of a concave cell leaves the cell by under 1% of its size, inside the cell's
// silhouette from every side, so the check is by depth: looking into the dent at corner 6, the
// surface seen at a pixel (ray-cast through the frame's triangles) lies outside the cell for some
// spline pixels and for no bubble pixel.
TEST(ViewerHeadless, SplineBubbleOfAConcaveCellIsSeenOutsideTheCellWhereTheBubbleIsNot) {
  ViewerScene scene;
  scene.objects.field =
      std::shared_ptr<const flow::VectorField>(flow::make_analytic_field("rotation"));
  scene.objects.seeds = {{"seeds[0]", "concave", fig01_concave_cell()}};
  scene.objects.steps = 0;
  scene.objects.surface.depth = 2;
  scene.objects.surface.adaptive.enabled = false;  // the uniform count, compared below

  FrameBuilder builder;
  const Frame bubble = frame_of(scene, 0, builder);
  scene.display.surface_kind = SurfaceKind::spline;
  const Frame spline = frame_of(scene, 0, builder);
  EXPECT_EQ(bubble.surface_kind, SurfaceKind::bubble);
  EXPECT_EQ(spline.surface_kind, SurfaceKind::spline);
  // As many triangles as the depth-2 bubble (48 * 4^2), the same cell edges, all in the buffer.
  EXPECT_EQ(spline.bubbles.indices.size(), 3u * 48u * 16u);
  EXPECT_EQ(spline.bubbles.indices.size(), bubble.bubbles.indices.size());
  EXPECT_EQ(spline.cell_edges.vertices.size(), 24u);
  ASSERT_EQ(spline.first_index.size(), 2u);
  EXPECT_EQ(spline.first_index[1], spline.bubbles.indices.size());
  // The frame names the spline that leaves its cell and marks its outside vertices.
  // (exact, geometry::verify_surface; the premise is that there are some).
  const geometry::SplineBubble sb = geometry::spline_bubble(fig01_concave_cell(), 3);
  const int outside =
      geometry::verify_surface(sb.positions, sb.triangles, fig01_concave_cell()).vertices_outside;
  ASSERT_GT(outside, 0);
  EXPECT_EQ(spline.leaves_cell, std::vector<std::int64_t>{0});
  EXPECT_EQ(spline.vertices_outside, outside);
  EXPECT_TRUE(bubble.leaves_cell.empty());
  int red_vertices = 0;
  for (const MeshVertex& v : spline.bubbles.vertices) red_vertices += v.colour[0] == 1.0f;
  EXPECT_EQ(red_vertices, outside);

  // Eye on the (1, 1, 1) diagonal from the cell's middle: straight into the dent at corner 6.
  const int w = 160, h = 160;
  Camera cam = fit_camera(bubble.bounds, 135, std::asin(1 / std::sqrt(3.0)) * 180 / M_PI);
  cam.distance = 1.6;
  HeadlessRenderer r(w, h, 0);  // no multisampling: a pixel is covered or background
  RenderOptions opt;
  opt.lighting = false;
  opt.colour_bar = false;
  opt.axes = false;  // its red x axis would count as red pixels
  opt.domain = false;
  const Image bi = r.render(bubble, cam, opt), si = r.render(spline, cam, opt);
  const geometry::Obstacle cell = cell_solid(fig01_concave_cell());
  const auto seen_outside = [&](const Frame& f, int x, int y) {
    Vec3 o, d;
    pixel_ray(cam, w, h, x + 0.5, y + 0.5, o, d);
    double t = 0;
    if (pick_bubble(f, o, d, &t) < 0) return false;
    return cell.signed_distance(o + t * d) > 1e-4;  // float positions: well above rounding
  };
  int bubble_px = 0, spline_px = 0, bubble_out = 0, spline_out = 0, differ = 0;
  int bubble_red = 0, spline_red = 0;  // kOutsideColour dominates the pixel
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool b = (pixel_rgb(bi, x, y) - opt.background).norm() > 1e-6;
      const bool s = (pixel_rgb(si, x, y) - opt.background).norm() > 1e-6;
      bubble_px += b;
      spline_px += s;
      differ += b != s;
      bubble_red += pixel_rgb(bi, x, y).x() > 0.6 && pixel_rgb(bi, x, y).y() < 0.4;
      spline_red += pixel_rgb(si, x, y).x() > 0.6 && pixel_rgb(si, x, y).y() < 0.4;
      if (b && seen_outside(bubble, x, y)) ++bubble_out;
      if (s && seen_outside(spline, x, y)) ++spline_out;
    }
  }
  EXPECT_GT(bubble_px, w * h / 10);
  EXPECT_GT(spline_px, w * h / 10);
  EXPECT_GT(differ, w * h / 50);                    // the spline is the smaller, rounder surface
  EXPECT_EQ(bubble_out, 0) << "of " << bubble_px;   // the bubble stays in its cell
  EXPECT_GT(spline_out, 20) << "of " << spline_px;  // the spline bulges out of the dent
  EXPECT_EQ(bubble_red, 0);
  EXPECT_GT(spline_red, 20);  // and its outside vertices show red there
}

TEST(ViewerCommands, SplineAndTargetOptions) {
  const auto o = parse_command_options("render", {"s", "--spline", "--target", "1,-2,0.5"});
  EXPECT_TRUE(o.spline);
  ASSERT_TRUE(o.target);
  EXPECT_EQ((*o.target)[1], -2);
  ViewerScene scene = two_cubes();
  apply_overrides(o, scene);
  EXPECT_EQ(scene.display.surface_kind, SurfaceKind::spline);
  EXPECT_THROW(parse_command_options("render", {"s", "--target", "1,2"}), InvalidInput);
  EXPECT_THROW(parse_command_options("view", {"s", "--target", "1,2,3"}), InvalidInput);
  // Every bubble depth 0..6 has a spline (depth + 1 <= 7); a negative depth is rejected.
  FrameBuilder builder;
  scene.objects.surface.depth = -1;
  EXPECT_THROW(frame_of(scene, 0, builder), InvalidInput);
}
