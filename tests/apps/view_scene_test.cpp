// Tests of apps/view_scene: the viewer's scene made from a scene file and its Save hook. A seed
// moved in the viewer is saved and loads back moved (a box stays a box, an untouched rake stays a
// rake); the edited options are in the saved file; an unedited save loads as the original; a
// value the reader rejects is not saved; colour.checker switches the checker texture on, in the
// scene and in the rendered picture.
#include "apps/view_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/exceptions.h"
#include "io/scene.h"
#include "viewer/commands.h"
#include "viewer/image.h"

namespace bubbles::apps {
namespace {

namespace fs = std::filesystem;
using geometry::Vec3;

class ViewSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("bubbles_view_scene_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

// A box, a rake of three cubes and an explicit cell in a uniform field.
const char* kScene = R"({
  "field": {"type": "analytic", "name": "uniform"},
  "seeds": [
    {"type": "box", "name": "box", "centre": [0, 0, 0], "size": [0.5, 0.4, 0.3],
     "orientation": {"axis": [0, 0, 1], "degrees": 30}},
    {"type": "rake", "name": "rake", "start": [0, 2, 0], "end": [0, 3, 0], "sizes": [0.1, 0.2, 0.3]},
    {"type": "cell", "name": "cell", "preset": "concave", "translate": [2, 0, 0]}
  ],
  "integration": {"dt": 0.02, "steps": 50},
  "colour": {"map": "coolwarm"}
})";

TEST_F(ViewSceneTest, SaveWritesAMovedSeedAndTheEditedOptions) {
  const std::string path = write("run.json", kScene);
  viewer::ViewerScene v = load_for_viewer(path);
  ASSERT_TRUE(v.save);
  EXPECT_EQ(fs::path(v.save_path), dir_ / "run-edited.json");
  ASSERT_EQ(v.objects.seeds.size(), 5u);  // box, rake[0..2], cell
  EXPECT_EQ(v.objects.seeds[1].name, "rake[0]");

  // As the window does: move the box's centre, edit options, then Save.
  viewer::ViewerScene edited = v;
  const Vec3 shift(0.25, -0.5, 0.125);
  for (Vec3& p : edited.objects.seeds[0].cell.corners) p += shift;
  edited.objects.simulation.dt = 0.005;
  edited.objects.simulation.break_enabled = true;
  edited.objects.simulation.break_options.max_aspect_ratio = 6;
  edited.objects.simulation.break_options.min_size = 0.2;
  edited.objects.steps = 80;
  edited.objects.surface.depth = 3;
  edited.objects.surface.fairing = geometry::FairingOperator::umbrella;
  edited.display.scalar = viewer::ColourScalar::speed;
  edited.display.scalar_min = 0.5;
  edited.display.scalar_max = 1.5;
  edited.display.tubes = true;
  edited.display.tube_face = 2;
  edited.texture = true;
  v.save(edited, v.save_path);

  const io::Scene s = io::load_scene(v.save_path);
  ASSERT_EQ(s.seeds.size(), 3u);
  // The moved box is a box again, at the moved centre, with its size and orientation.
  EXPECT_EQ(s.seeds[0].kind, io::SceneSeed::Kind::box);
  EXPECT_EQ(s.seeds[0].name, "box");
  EXPECT_LE((s.seeds[0].box.centre - shift).norm(), 1e-15);
  EXPECT_LE((s.seeds[0].box.size - Vec3(0.5, 0.4, 0.3)).norm(), 1e-15);
  const double c = std::cos(M_PI / 6), sn = std::sin(M_PI / 6);
  EXPECT_NEAR(s.seeds[0].box.orientation(0, 0), c, 1e-15);
  EXPECT_NEAR(s.seeds[0].box.orientation(1, 0), sn, 1e-15);
  // Untouched: the rake is still a rake, the cell its corners.
  EXPECT_EQ(s.seeds[1].kind, io::SceneSeed::Kind::rake);
  EXPECT_EQ(s.seeds[1].sizes, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(s.seeds[2].kind, io::SceneSeed::Kind::cell);
  EXPECT_EQ(s.seeds[2].name, "cell");
  // The options edited.
  EXPECT_EQ(s.simulation.dt, 0.005);
  EXPECT_TRUE(s.simulation.break_enabled);
  EXPECT_EQ(s.simulation.break_options.max_aspect_ratio, 6);
  EXPECT_EQ(s.simulation.break_options.min_size, 0.2);
  EXPECT_EQ(s.steps, 80);
  EXPECT_EQ(s.surface.depth, 3);
  EXPECT_EQ(s.surface.fairing, geometry::FairingOperator::umbrella);
  EXPECT_EQ(s.colour.scalar, flow::ColourScalar::speed);
  EXPECT_EQ(s.colour.map, "coolwarm");
  EXPECT_FALSE(s.colour.auto_range);
  EXPECT_EQ(s.colour.range_min, 0.5);
  EXPECT_EQ(s.colour.range_max, 1.5);
  EXPECT_TRUE(s.colour.checker);
  EXPECT_EQ(s.output.tubes, (std::vector<int>{2}));

  // Shown again, the saved scene has the viewer's seeds: the moved one where it was put.
  const viewer::ViewerScene again = load_for_viewer(v.save_path);
  ASSERT_EQ(again.objects.seeds.size(), edited.objects.seeds.size());
  for (std::size_t i = 0; i < again.objects.seeds.size(); ++i) {
    EXPECT_EQ(again.objects.seeds[i].name, edited.objects.seeds[i].name);
    for (int k = 0; k < 8; ++k)
      EXPECT_LE(
          (again.objects.seeds[i].cell.corners[k] - edited.objects.seeds[i].cell.corners[k]).norm(),
          1e-15)
          << i << " corner " << k;
  }
  EXPECT_TRUE(again.texture);
  // The original file is untouched.
  EXPECT_EQ(io::load_scene(path).simulation.dt, 0.02);
}

TEST_F(ViewSceneTest, EditedRakeCubesAddedCopiesAndRemovedSeedsAreWrittenOut) {
  viewer::ViewerScene v = load_for_viewer(write("run.json", kScene));
  viewer::ViewerScene edited = v;
  // Scale rake[1] along x (the window's "scale"), remove the box, add a copy of the cell.
  const flow::SeedCell cube = edited.objects.seeds[2];
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : cube.cell.corners) centre += p / 8.0;
  for (Vec3& p : edited.objects.seeds[2].cell.corners)
    p.x() = centre.x() + 2 * (p.x() - centre.x());
  edited.objects.seeds.erase(edited.objects.seeds.begin());
  flow::SeedCell copy = edited.objects.seeds.back();
  copy.name += "+";
  for (Vec3& p : copy.cell.corners) p += Vec3(0, 0, 1);
  edited.objects.seeds.push_back(copy);
  const fs::path out = dir_ / "other" / "saved.json";
  fs::create_directories(out.parent_path());
  v.save(edited, out.string());

  const io::Scene s = io::load_scene(out);
  ASSERT_EQ(s.seeds.size(), 5u);  // rake[0], rake[1], rake[2] (explicit), cell (kept), copy
  const char* names[] = {"rake[0]", "rake[1]", "rake[2]", "cell", "cell+"};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(s.seeds[i].name, names[i]);
    EXPECT_EQ(s.seeds[i].key, "seeds[" + std::to_string(i) + "]");
  }
  EXPECT_EQ(s.seeds[0].kind, io::SceneSeed::Kind::box);
  EXPECT_EQ(s.seeds[1].kind, io::SceneSeed::Kind::box);  // an axis-aligned box, stretched
  EXPECT_LE((s.seeds[1].box.size - Vec3(0.4, 0.2, 0.2)).norm(), 1e-15);
  EXPECT_EQ(s.seeds[3].kind, io::SceneSeed::Kind::cell);
  EXPECT_EQ(s.seeds[4].kind, io::SceneSeed::Kind::cell);  // concave: its corners
  for (int k = 0; k < 8; ++k) EXPECT_EQ(s.seeds[4].cell.corners[k], copy.cell.corners[k]);
}

TEST_F(ViewSceneTest, AnUneditedSaveLoadsAsTheOriginal) {
  const std::string path = write("run.json", kScene);
  viewer::ViewerScene v = load_for_viewer(path);
  v.save(v, v.save_path);
  const io::Scene a = io::load_scene(path), b = io::load_scene(v.save_path);
  ASSERT_EQ(b.seeds.size(), a.seeds.size());
  for (std::size_t i = 0; i < a.seeds.size(); ++i) {
    EXPECT_EQ(b.seeds[i].kind, a.seeds[i].kind);
    EXPECT_EQ(b.seeds[i].name, a.seeds[i].name);
  }
  EXPECT_EQ(b.seeds[0].box.orientation, a.seeds[0].box.orientation);
  EXPECT_EQ(b.seeds[2].cell.corners, a.seeds[2].cell.corners);
  EXPECT_EQ(b.simulation.dt, a.simulation.dt);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.colour.map, a.colour.map);
  EXPECT_TRUE(b.colour.auto_range);
  EXPECT_FALSE(b.colour.checker);
  EXPECT_FALSE(b.output.traces());
}

TEST_F(ViewSceneTest, AValueTheReaderRejectsIsNotSaved) {
  viewer::ViewerScene v = load_for_viewer(write("run.json", kScene));
  viewer::ViewerScene edited = v;
  edited.objects.simulation.dt = 0;  // typed into the window's dt field
  try {
    v.save(edited, v.save_path);
    ADD_FAILURE() << "saved dt = 0";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("integration.dt"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(v.save_path));
}

TEST_F(ViewSceneTest, SaveOptionSetsWhereTheWindowSaves) {
  const viewer::CommandOptions o =
      viewer::parse_command_options("view", {"run.json", "--save", "mine.json"});
  EXPECT_EQ(o.save_path, "mine.json");
  viewer::ViewerScene v = load_for_viewer(write("run.json", kScene));
  viewer::apply_overrides(o, v);
  EXPECT_EQ(v.save_path, "mine.json");
  EXPECT_THROW(viewer::parse_command_options("render", {"run.json", "--save", "x.json"}),
               InvalidInput);
}

TEST_F(ViewSceneTest, CheckerInTheSceneSwitchesTheTextureOn) {
  const char* one = R"({"field": {"type": "analytic", "name": "uniform"},
    "seeds": [{"type": "box", "centre": [0, 0, 0], "size": 1}], "colour": {"checker": %s}})";
  char on[512], off[512];
  std::snprintf(on, sizeof on, one, "true");
  std::snprintf(off, sizeof off, one, "false");
  const std::string with = write("on.json", on), without = write("off.json", off);
  EXPECT_TRUE(load_for_viewer(with).texture);
  EXPECT_FALSE(load_for_viewer(without).texture);

  // Rendered: the checker's dark squares (0.4 x the colour) only with the scene's checker on;
  // --texture gives the same picture for the scene without it.
  const auto render = [&](const std::string& scene, const std::string& png, bool flag) {
    std::vector<std::string> args = {scene,    "--out",   (dir_ / png).string(),
                                     "--size", "96x72",   "--samples",
                                     "0",      "--unlit", "--no-colour-bar"};
    if (flag) args.push_back("--texture");
    EXPECT_EQ(viewer::run_render(args, load_for_viewer), 0);
    return viewer::read_png((dir_ / png).string());
  };
  const viewer::Image a = render(with, "on.png", false), b = render(without, "off.png", false),
                      c = render(without, "flag.png", true);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_NE(a.rgba, b.rgba);
  EXPECT_EQ(a.rgba, c.rgba);
}

TEST_F(ViewSceneTest, UntouchedGridAndCellsSeedsKeepTheirFormAnEditedOneIsExplicit) {
  write("cells.txt",
        "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
        "2 0 0 3 0 0 3 1 0 2 1 0 2 0 1 3 0 1 3 1 1 2 1 1\n");
  const std::string path = write("grid.json", R"({
    "field": {"type": "analytic", "name": "uniform"},
    "seeds": [
      {"type": "grid", "name": "g", "box": {"centre": [0, 5, 0], "size": 2}, "counts": [2, 2, 2]},
      {"type": "cells", "name": "c", "file": "cells.txt"},
      {"type": "rake", "name": "r", "start": [0, 9, 0], "end": [1, 9, 0], "count": 2, "size": 0.1}
    ]})");
  viewer::ViewerScene v = load_for_viewer(path);
  ASSERT_EQ(v.objects.seeds.size(), 12u);  // 8 + 2 + 2
  v.save(v, v.save_path);
  io::Scene s = io::load_scene(v.save_path);
  ASSERT_EQ(s.seeds.size(), 3u);
  EXPECT_EQ(s.seeds[0].kind, io::SceneSeed::Kind::grid);
  EXPECT_EQ(s.seeds[1].kind, io::SceneSeed::Kind::cells);
  EXPECT_EQ(s.seeds[2].kind, io::SceneSeed::Kind::rake);
  EXPECT_TRUE(s.seeds[2].rake_count);

  // One grid bubble moved: the grid is written bubble by bubble, the others stay as they were.
  viewer::ViewerScene edited = v;
  for (Vec3& p : edited.objects.seeds[3].cell.corners) p += Vec3(0, 0, 0.5);
  v.save(edited, v.save_path);
  s = io::load_scene(v.save_path);
  ASSERT_EQ(s.seeds.size(), 10u);  // 8 boxes, the cells seed, the rake
  EXPECT_EQ(s.seeds[0].kind, io::SceneSeed::Kind::box);
  EXPECT_EQ(s.seeds[3].name, "g[1,1,0]");
  EXPECT_EQ(s.seeds[8].kind, io::SceneSeed::Kind::cells);
  EXPECT_EQ(s.seeds[9].kind, io::SceneSeed::Kind::rake);
}

}  // namespace
}  // namespace bubbles::apps
