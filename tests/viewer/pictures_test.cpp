// Pictures that read: the camera frames the bubbles, walls and obstacles are drawn (optionally
// translucent), the colour bar has numbers and a title, the axes triad, one colour range over a
// run; every bundled scene renders with the default camera to a picture its content fills.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"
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

bool is_background(const Image& im, int x, int y) {
  const auto* p = im.pixel(x, y);
  return p[0] >= 250 && p[1] >= 250 && p[2] >= 250;
}

// The share of pixels that are not the white background.
double content_share(const Image& im) {
  std::size_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += !is_background(im, x, y);
  return double(n) / (double(im.width) * im.height);
}

int run_bubbles(const std::string& args) {
  const std::string cmd = std::string(BUBBLES_EXE) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A uniform flow along +x through a 4 x 4 x 4 unit grid whose z- side is a wall (a floor).
ViewerScene floor_scene() {
  ViewerScene s;
  s.name = "floor";
  flow::GridDims dims{5, 5, 5};
  std::vector<Vec3> v(125, Vec3(1, 0, 0));
  flow::WallOptions walls;
  walls.wall_sides[static_cast<int>(flow::GridSide::k_min)] = true;
  s.objects.field = std::make_shared<const flow::UniformGridField>(
      dims, Vec3(0, 0, 0), Vec3(1, 1, 1), std::move(v), std::vector<int>{}, walls);
  flow::BoxSeed b;
  b.centre = Vec3(1.5, 2, 1);
  b.size = Vec3::Constant(0.5);
  s.objects.seeds = {{"seeds[0]", "one", flow::seed_box(b)}};
  s.objects.steps = 4;
  s.objects.simulation.dt = 0.1;
  return s;
}

}  // namespace

TEST(ViewerCamera, FrameBoxShowsEveryCornerAndFillsTheView) {
  Box box;
  box.add(Vec3(2, -1, 0));
  box.add(Vec3(6, 1, 0.5));  // long and flat, like a rake
  for (const double az : {0.0, 30.0, 75.0}) {
    const Camera c = frame_box(box, 4.0 / 3.0, az, 20);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (int k = 0; k < 8; ++k) {
      const Vec3 p((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                   (k & 4) ? box.hi.z() : box.lo.z());
      const auto q = project(c, 400, 300, p);
      ASSERT_TRUE(q);
      x0 = std::min(x0, q->x()), x1 = std::max(x1, q->x());
      y0 = std::min(y0, q->y()), y1 = std::max(y1, q->y());
    }
    // Inside the 5% margins, and touching them on one axis at least: as near as it can be.
    EXPECT_GE(x0, 20 - 1e-6) << az;
    EXPECT_LE(x1, 380 + 1e-6) << az;
    EXPECT_GE(y0, 15 - 1e-6) << az;
    EXPECT_LE(y1, 285 + 1e-6) << az;
    EXPECT_TRUE(x0 < 20.5 || x1 > 379.5 || y0 < 15.5 || y1 > 284.5) << az;
    // The old sphere fit stood further back than this one.
    EXPECT_LT(c.distance, fit_camera(box, az, 20).distance) << az;
  }
  // The near and far planes widen to hold what is drawn, the camera does not move.
  Camera c = frame_box(box, 1.0);
  const Vec3 eye = c.eye();
  Box far;
  far.add(Vec3(-100, -100, -100));
  far.add(Vec3(100, 100, 100));
  hold_in_depth(c, far);
  EXPECT_NEAR((c.eye() - eye).norm(), 0, 1e-12);
  EXPECT_GE(c.scene_radius, std::sqrt(3.0) * 100 - 10);
}

TEST(ViewerCamera, WheelZoomKeepsThePointUnderTheCursor) {
  Box box;
  box.add(Vec3(-1, -1, -1));
  box.add(Vec3(1, 1, 1));
  Camera c = frame_box(box, 640.0 / 480.0, 30, 20);
  const double x = 500, y = 100;  // off centre
  Vec3 o, d;
  pixel_ray(c, 640, 480, x, y, o, d);
  const Vec3 p = o + d * (c.distance / d.dot(c.forward()));  // on the target's plane
  const double before = c.distance;
  zoom_at(c, 640, 480, x, y, 2.0);
  EXPECT_NEAR(c.distance, before / 2, 1e-12);
  const auto q = project(c, 640, 480, p);
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->x(), x, 1e-6);
  EXPECT_NEAR(q->y(), y, 1e-6);
  // The old zoom went to the centre: the point moved away from the cursor.
  Camera centre = frame_box(box, 640.0 / 480.0, 30, 20);
  zoom(centre, 2.0);
  EXPECT_GT(std::abs(project(centre, 640, 480, p)->x() - x), 50);
  zoom_at(c, 640, 480, x, y, NAN);  // ignored
  EXPECT_NEAR(c.distance, before / 2, 1e-12);
}

TEST(ViewerOverlay, RoundTicksAndLabelsInsideTheImage) {
  const auto t = nice_ticks(0.216, 1.0, 5);
  ASSERT_EQ(t.size(), 4u);  // 0.4 0.6 0.8 1
  EXPECT_NEAR(t[0], 0.4, 1e-12);
  EXPECT_NEAR(t[3], 1.0, 1e-12);
  EXPECT_EQ(nice_ticks(1, 1).size(), 0u);
  EXPECT_EQ(nice_ticks(-3, 7, 5).size(), 5u);  // -2 0 2 4 6
  EXPECT_EQ(tick_label(-0.0), "0");
  EXPECT_EQ(tick_label(2.954321), "2.954");

  Frame f;
  f.scalar = ColourScalar::speed;
  f.scalar_min = 0.4485;
  f.scalar_max = 2.954;
  f.has_traces = true;
  f.trace_min = 0;
  f.trace_max = 3.5;
  const Camera cam = frame_box(Box(), 4.0 / 3.0);
  for (const auto& [w, h] : {std::pair{160, 120}, std::pair{960, 720}, std::pair{1920, 1440}}) {
    const Overlay o = make_overlay(f, cam, w, h, true, true);
    ASSERT_EQ(o.bars.size(), h < 200 ? 1u : 2u);  // no room for the traces' bar at 160x120
    EXPECT_TRUE(o.bar_area.inside(w, h)) << w;
    if (o.bars.size() == 2) {
      EXPECT_FALSE(o.bars[0].rect.overlaps(o.bars[1].rect));
    }
    bool has_min = false, has_max = false, has_title = false;
    for (const OverlayText& t : o.texts) {
      EXPECT_TRUE(PixelRect({t.x, t.y, t.x + text_width(t.text, text_scale(h)),
                             t.y + text_height(text_scale(h))})
                      .inside(w, h))
          << t.text << " at " << w;
      has_min |= t.text == "0.4485";
      has_max |= t.text == "2.954";
      has_title |= t.text == "speed";
    }
    EXPECT_TRUE(has_min && has_max && has_title) << w;
  }
}

TEST(ViewerOverlay, TextIsDrawnWhereItIsPlaced) {
  Image im;
  im.width = 80;
  im.height = 30;
  im.rgba.assign(4 * 80 * 30, 255);
  draw_text(im, "1.25", 10, 5, Vec3(0, 0, 0));
  int dark = 0, outside = 0;
  const float w = text_width("1.25");
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 80; ++x) {
      if (im.pixel(x, y)[0] < 128) {
        ++dark;
        if (x < 10 || x > 10 + w || y < 5 || y > 5 + text_height()) ++outside;
      }
    }
  }
  EXPECT_GT(dark, 15);
  EXPECT_EQ(outside, 0);
}

TEST(ViewerHeadless, GridWallsAreDrawnAndCanBeSeenThrough) {
  const ViewerScene scene = floor_scene();
  const auto walls = wall_mesh(scene);
  ASSERT_TRUE(walls);
  EXPECT_EQ(walls->indices.size(), 4u * 4u * 2u * 3u);  // 16 faces, 2 triangles each
  viewer::Run run(scene);
  run.advance_to(2);
  FrameBuilder builder;
  Frame f;
  builder.build(run.recording(), 2, {}, domain_box(scene), scene.objects.surface, scene.display, f);
  f.walls = walls;
  // From below the floor: the wall hides the bubble unless it is translucent.
  Camera cam = frame_box(f.bubble_bounds, 1.0, 0, -40);
  cam.distance = 5;  // the eye below the floor
  Box all = f.bounds;
  all.add(Vec3(0, 0, 0));
  all.add(Vec3(4, 4, 4));
  hold_in_depth(cam, all);
  HeadlessRenderer r(120, 120, 0);
  RenderOptions opt;
  opt.colour_bar = opt.axes = opt.domain = false;
  opt.lighting = false;
  const Image opaque = r.render(f, cam, opt);
  const auto* centre = opaque.pixel(60, 60);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(centre[k], 255 * kWallColour[k], 2) << k;
  opt.surroundings_opacity = 0.4;
  const Image see = r.render(f, cam, opt);
  const Vec3 bubble = frame_colour(f, bubble_scalar(f.drawn_bubbles[0], f.scalar));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(see.pixel(60, 60)[k], 255 * (0.4 * kWallColour[k] + 0.6 * bubble[k]), 3) << k;
    EXPECT_EQ(see.pixel(60, 60)[3], 255);  // the PNG stays opaque
  }
  opt.walls = false;
  const Image none = r.render(f, cam, opt);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(none.pixel(60, 60)[k], 255 * bubble[k], 2) << k;
}

TEST(ViewerFrame, OneColourRangeForTheRunUnlessPerStep) {
  // One bubble in rigid rotation, coloured by speed: the run's range holds every recorded
  // bubble's speed; per step, one bubble's one value sits in the middle of a widened range.
  ViewerScene s = floor_scene();
  s.objects.field = std::shared_ptr<const flow::VectorField>(flow::make_analytic_field("rotation"));
  flow::BoxSeed small;
  small.centre = Vec3(1, 0, 0);
  small.size = Vec3::Constant(0.4);
  s.objects.seeds = {{"seeds[0]", "a", flow::seed_box(small)}};
  s.display.scalar = ColourScalar::speed;
  s.display.streamlines = true;
  viewer::Run run(s);
  run.advance_to(4);
  FrameBuilder builder;
  Frame whole, step;
  builder.build(run.recording(), 0, {}, Box(), s.objects.surface, s.display, whole);
  s.display.range_per_step = true;
  builder.build(run.recording(), 0, {}, Box(), s.objects.surface, s.display, step);
  // The run's range holds every recorded bubble's speed.
  for (int k = 0; k < run.recording().size(); ++k)
    for (const auto& b : run.recording().step(k)) {
      EXPECT_GE(b.speed, whole.scalar_min - 1e-12);
      EXPECT_LE(b.speed, whole.scalar_max + 1e-12);
    }
  // One bubble at one step: a range of one value, widened about it.
  EXPECT_NEAR(0.5 * (step.scalar_min + step.scalar_max), run.recording().step(0)[0].speed, 1e-12);
  // Traces have their own range, of the values along them.
  Frame traced;
  s.display.range_per_step = false;
  builder.build(run.recording(), 4, {}, Box(), s.objects.surface, s.display, traced);
  EXPECT_TRUE(traced.has_traces);
  EXPECT_FALSE(traced.streamlines.vertices.empty());
  EXPECT_LT(traced.trace_min, traced.trace_max);
}

class ViewerPictures : public bubbles::testing::TempDirTest {};

// Every bundled scene with the default camera, 160x120, 10 steps: the share of the picture
// that is not background, and of it the bubbles alone (no walls, obstacles, domain, bar, axes).
TEST_F(ViewerPictures, EveryBundledSceneFillsItsPicture) {
  const fs::path scenes = fs::path(BUBBLES_SOURCE_DIR) / "data" / "scenes";
  int n = 0;
  for (const auto& e : fs::directory_iterator(scenes)) {
    if (e.path().extension() != ".json") continue;
    const std::string name = e.path().stem().string();
    const std::string all = file(name + ".png"), alone = file(name + "-bubbles.png");
    const std::string common = e.path().string() + " --steps 10 --step 10 --size 160x120";
    ASSERT_EQ(run_bubbles("render " + common + " --out " + all), 0) << name;
    ASSERT_EQ(run_bubbles("render " + common + " --out " + alone +
                          " --no-walls --no-obstacles --no-domain --no-colour-bar --no-axes"),
              0)
        << name;
    const double share = content_share(read_png(all)), bubbles = content_share(read_png(alone));
    std::printf("  %-24s content %5.1f%%  bubbles alone %5.1f%%\n", name.c_str(), 100 * share,
                100 * bubbles);
    RecordProperty(name + "_content_percent", static_cast<int>(std::lround(100 * share)));
    RecordProperty(name + "_bubbles_percent", static_cast<int>(std::lround(100 * bubbles)));
    // Before the camera framed the bubbles the real-data scenes were 97.5% background.
    EXPECT_GE(share, 0.15) << name;
    EXPECT_GE(bubbles, 0.01) << name;
    ++n;
  }
  EXPECT_GE(n, 12);
}

TEST_F(ViewerPictures, ColourBarNumbersAreInThePng) {
  const std::string scene =
      (fs::path(BUBBLES_SOURCE_DIR) / "data" / "scenes" / "fig04-erosion.json").string();
  const std::string common = scene + " --steps 2 --step 2 --size 320x240 --no-axes";
  ASSERT_EQ(run_bubbles("render " + common + " --out " + file("bar.png")), 0);
  ASSERT_EQ(run_bubbles("render " + common + " --no-colour-bar --out " + file("none.png")), 0);
  const Image bar = read_png(file("bar.png")), none = read_png(file("none.png"));
  // Dark text pixels right of the bar strip (the numbers), none there without the bar.
  Frame f;
  const Overlay o = make_overlay(f, Camera(), 320, 240, true, false);
  int text = 0, text_none = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = static_cast<int>(o.bars[0].rect.x1) + 6; x < 320; ++x) {
      text += bar.pixel(x, y)[0] < 100;
      text_none += none.pixel(x, y)[0] < 100;
    }
  EXPECT_GT(text, 40);
  EXPECT_LT(text_none, text / 4);
}

TEST_F(ViewerPictures, StepPastTheEndIsAnErrorNamingTheLastStep) {
  const std::string scene =
      (fs::path(BUBBLES_SOURCE_DIR) / "data" / "scenes" / "fig04-erosion.json").string();
  const std::string cmd = std::string(BUBBLES_EXE) + " render " + scene +
                          " --steps 3 --step 9 --out " + file("x.png") + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  ASSERT_TRUE(p);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  EXPECT_EQ(WEXITSTATUS(rc), 1) << out;
  EXPECT_NE(out.find("last step 3"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(file("x.png")));
}

namespace {

std::string output_of(const std::string& args, int* rc) {
  const std::string cmd = std::string(BUBBLES_EXE) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace

// `render RUN_DIR` draws what `bubbles run` wrote, without simulating: the same picture as
// rendering the scene, the written steps only, errors naming the last step.
TEST_F(ViewerPictures, RendersARunsOutputDirectoryWithoutSimulating) {
  const std::string scene =
      (fs::path(BUBBLES_SOURCE_DIR) / "data" / "scenes" / "fig04-erosion.json").string();
  int rc = 0;
  output_of("run " + scene + " --steps 20 --out " + file("run"), &rc);
  ASSERT_EQ(rc, 0);
  const std::string common = " --size 240x180 --samples 0";
  output_of("render " + scene + " --steps 20 --step 20 --out " + file("scene.png") + common, &rc);
  ASSERT_EQ(rc, 0);
  const std::string out = output_of("render " + file("run") + " --step 20 --scene " + scene +
                                        " --out " + file("run.png") + common,
                                    &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("step 20 of the run"), std::string::npos) << out;
  const Image a = read_png(file("scene.png")), b = read_png(file("run.png"));
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  std::size_t differ = 0, content = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      content += !is_background(a, x, y);
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(a.pixel(x, y)[k] - b.pixel(x, y)[k]));
      differ += d > 12;  // float normals and positions from the file
    }
  EXPECT_GT(content, 2000u);
  // Edges differ by the file's rounding (2.0-2.3% of the content pixels measured, the sanitizer
  // build's code the higher); a wrong or missing step differs over its bubbles, most of them.
  EXPECT_LT(differ, content / 20) << "of " << content;
  // Past the end, and a step the run did not write (it writes every 10).
  std::string err = output_of("render " + file("run") + " --step 30 --out " + file("x.png"), &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("last step written"), std::string::npos) << err;
  EXPECT_NE(err.find("step 20"), std::string::npos) << err;
  err = output_of("render " + file("run") + " --step 15 --out " + file("x.png"), &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("10 and 20"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(file("x.png")));
  // Every written step as a frame; a video only through ffmpeg, a clear error without it.
  err = output_of("render " + file("run") + " --frames " + file("frames") + " --video " +
                      file("run.mp4") + " --size 64x48",
                  &rc);
  if (find_program("ffmpeg").empty()) {
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("Debian package ffmpeg"), std::string::npos) << err;
  } else {
    EXPECT_EQ(rc, 0) << err;
    EXPECT_TRUE(fs::exists(file("frames/frame_00002.png")));
    EXPECT_GT(fs::file_size(file("run.mp4")), 0u);
  }
  output_of("render " + file("run") + " --frames " + file("frames2") + " --size 64x48", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(fs::exists(file("frames2/frame_00002.png")));  // steps 0, 10, 20
  EXPECT_FALSE(fs::exists(file("frames2/frame_00003.png")));
}

TEST_F(ViewerPictures, ReadsTheBubblesOfARunsPly) {
  const std::string scene =
      (fs::path(BUBBLES_SOURCE_DIR) / "data" / "scenes" / "fig07-split.json").string();
  int rc = 0;
  output_of("run " + scene + " --steps 10 --out " + file("run"), &rc);
  ASSERT_EQ(rc, 0);
  const RunOutput run = open_run_output(file("run"));
  ASSERT_FALSE(run.steps.empty());
  EXPECT_EQ(run.steps.front().step, 0);
  EXPECT_TRUE(is_run_output(file("run")));
  EXPECT_TRUE(is_run_output(file("run/bubbles.pvd")));
  EXPECT_FALSE(is_run_output(scene));
  const OutputBubbles b = read_output_bubbles(run.steps.front().ply);
  ASSERT_FALSE(b.bubbles.empty());
  EXPECT_EQ(b.positions.size(), b.vertex_bubble.size());
  for (const flow::RecordedBubble& r : b.bubbles) {
    EXPECT_GT(r.volume, 0);
    EXPECT_NEAR(r.relative_volume(), 1.0, 1e-6);  // step 0: V = V0
  }
  // A file that is not a PLY is refused naming it.
  { std::ofstream(file("bad.ply")) << "solid x\n"; }
  try {
    read_output_bubbles(file("bad.ply"));
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ply"), std::string::npos);
  }
}

// The window's panels (panel_layout): on screen, apart, clear of the colour bars, their labels
// and the axes triad, from 640x480 to 1920x1080 (the issue was the events panel over the bar at
// 960x720 and the seeds panel off the screen at 1280x800).
TEST(ViewerWindowLayout, PanelsStayOnScreenApartAndClearOfTheBars) {
  Frame f;
  f.scalar = ColourScalar::relative_volume;
  f.scalar_min = 0.123456;
  f.scalar_max = 1234.5;
  f.has_traces = true;
  f.trace_min = -0.5;
  f.trace_max = 2;
  const Camera cam = frame_box(Box(), 1.0);
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{960, 720}, std::pair{1280, 800},
                             std::pair{1920, 1080}}) {
    const Overlay o = make_overlay(f, cam, w, h, true, true);
    const PanelLayout l = panel_layout(w, h, o);
    const PixelRect rects[4] = {l.playback, l.display, l.seeds, l.bubble};
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(rects[i].inside(w, h)) << i << " at " << w << "x" << h;
      EXPECT_GE(rects[i].width(), 150) << i << " at " << w;
      EXPECT_GE(rects[i].height(), 60) << i << " at " << w;
      EXPECT_FALSE(rects[i].overlaps(o.bar_area)) << i << " at " << w;
      EXPECT_FALSE(rects[i].overlaps(o.axes_area)) << i << " at " << w;
      for (int j = 0; j < i; ++j) EXPECT_FALSE(rects[i].overlaps(rects[j])) << i << j << " at " << w;
    }
    // Every label of the bars is inside the bar area.
    for (const OverlayText& t : o.texts) {
      const PixelRect r{t.x, t.y, t.x + text_width(t.text), t.y + text_height()};
      if (t.text == "x" || t.text == "y" || t.text == "z") continue;
      EXPECT_GE(r.x0, o.bar_area.x0 - 0.5f) << t.text;
      EXPECT_LE(r.x1, o.bar_area.x1 + 0.5f) << t.text;
    }
  }
}

// `bubbles view RUN_DIR` under Xvfb: the written steps are shown (the step keys move through
// them), and the screenshot key writes the 3D view with the bar's numbers into the working
// directory.
TEST_F(ViewerPictures, WindowShowsARunsOutputAndTheScreenshotKeyWritesIt) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
  }
  const std::string scene =
      (fs::path(BUBBLES_SOURCE_DIR) / "data" / "scenes" / "fig04-erosion.json").string();
  int rc = 0;
  output_of("run " + scene + " --steps 20 --out " + file("run"), &rc);
  ASSERT_EQ(rc, 0);
  const std::string script = "wait 3; screenshot " + file("a.png") + "; key n; key n; wait 2; " +
                             "screenshot " + file("b.png") + "; key s; wait 3; quit";
  const std::string cmd = "cd '" + dir_.string() + "' && xvfb-run -a -s '-screen 0 640x480x24' " +
                          std::string(BUBBLES_EXE) + " view run --size 480x360 --script '" +
                          script + "' 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  ASSERT_TRUE(p);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("(step 0)"), std::string::npos) << out;
  EXPECT_NE(out.find("(step 20)"), std::string::npos) << out;  // the third written step
  const Image a = read_png(file("a.png")), b = read_png(file("b.png"));
  EXPECT_NE(a.rgba, b.rgba);
  EXPECT_GT(content_share(a), 0.05);
  const std::string key = file("bubbles-run-step20.png");
  ASSERT_TRUE(fs::exists(key)) << out;
  const Image k = read_png(key);
  EXPECT_EQ(k.width, 480);
  // The key's screenshot has the bar's numbers; the view under it is b's.
  std::size_t text = 0;
  const Overlay o = make_overlay(Frame(), Camera(), 480, 360, true, false);
  for (int y = 0; y < 360; ++y)
    for (int x = static_cast<int>(o.bars[0].rect.x1) + 6; x < 480; ++x) text += k.pixel(x, y)[0] < 100;
  EXPECT_GT(text, 40u);
}

// --frame domain fits the domain box, obstacles and walls that are drawn; --no-domain refits
// without the box; the default fits the bubbles alone.
TEST(ViewerCommands, FramingFollowsWhatIsDrawn) {
  const ViewerScene scene = floor_scene();  // a 4 x 4 x 4 grid, a floor wall, one small seed
  const auto walls = wall_mesh(scene);
  RenderOptions all;
  const Box everything = drawn_surroundings(all, scene, walls.get());
  EXPECT_NEAR((everything.hi - everything.lo).norm(), std::sqrt(48.0), 1e-9);
  RenderOptions no_domain = all;
  no_domain.domain = false;
  const Box floor_only = drawn_surroundings(no_domain, scene, walls.get());
  EXPECT_NEAR(floor_only.hi.z() - floor_only.lo.z(), 0, 1e-12);  // only the floor is left
  no_domain.walls = false;
  EXPECT_TRUE(drawn_surroundings(no_domain, scene, walls.get()).empty());

  CommandOptions o = parse_command_options("render", {"s", "--frame", "domain", "--no-domain"});
  EXPECT_EQ(o.framing, Framing::domain);
  EXPECT_FALSE(o.render.domain);
  EXPECT_THROW(parse_command_options("render", {"s", "--frame", "world"}), InvalidInput);
  EXPECT_THROW(parse_command_options("render", {"s", "--opacity", "0"}), InvalidInput);
  EXPECT_EQ(parse_command_options("render", {"s", "--opacity", "0.3"}).render.surroundings_opacity,
            0.3);
  Box seed;
  for (const Vec3& p : scene.objects.seeds[0].cell.corners) seed.add(p);
  const Camera bubbles = command_camera(o, seed, everything);
  const Camera domain = command_camera(o, everything, everything);
  const Camera floor = command_camera(o, floor_only, everything);
  EXPECT_LT(bubbles.distance, floor.distance);
  EXPECT_LT(floor.distance, domain.distance);
  EXPECT_GE(bubbles.scene_radius, std::sqrt(48.0) / 2 - 1e-9);  // the planes hold the grid
}
