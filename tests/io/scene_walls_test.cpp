// A gridded field's "walls" in a scene (docs/scenes.md): sides named as walls, the speed rule's
// fraction and whether the walls are an obstacle of the simulation; written back by save_scene;
// a bad side or key is an error naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "flow/grid_field.h"
#include "flow/scene_objects.h"
#include "geometry/exceptions.h"
#include "io/scene.h"
#include "io/scene_writer.h"
#include "tests/support/io_test_files.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(BUBBLES_SOURCE_DIR) + "/data/real/";

class SceneWallsTest : public bubbles::testing::TempDirTest {
 protected:
  std::string write(const std::string& text) {
    const fs::path p = dir_ / "scene.json";
    std::ofstream(p) << text;
    return p.string();
  }
  std::string fin(const std::string& walls) {
    return R"({"field": {"type": "plot3d", "grid": ")" + kData + R"(bluntfinxyz.bin", "solution": ")" +
           kData + R"(bluntfinq.bin")" + (walls.empty() ? "" : ", \"walls\": " + walls) + "}}";
  }
};

TEST_F(SceneWallsTest, SidesFractionAndObstacleReachTheFieldAndTheSimulation) {
  // The default: the fin and the plate, found from the data, are walls and an obstacle.
  {
    const Scene s = load_scene(write(fin("")));
    EXPECT_TRUE(s.field.walls_are_obstacles);
    const auto sim = flow::make_simulation(build_scene(s));
    ASSERT_EQ(sim->obstacles().size(), 1u);
    EXPECT_EQ(sim->obstacles()[0]->name(), "walls");
  }
  // The speed rule off, the symmetry plane (i-) named: that side only; not an obstacle.
  const Scene s =
      load_scene(write(fin(R"({"sides": ["i-"], "speed_fraction": 0, "blanked": false,
                               "obstacle": false})")));
  EXPECT_TRUE(s.field.walls.wall_sides[static_cast<std::size_t>(flow::GridSide::i_min)]);
  EXPECT_EQ(s.field.walls.wall_speed_fraction, 0.0);
  EXPECT_TRUE(flow::WallOptions{}.blanked_walls);
  EXPECT_FALSE(s.field.walls.blanked_walls);
  EXPECT_FALSE(s.field.walls_are_obstacles);
  const flow::SceneObjects objects = build_scene(s);
  const auto& grid = dynamic_cast<const flow::GridField&>(*objects.field);
  for (int side = 0; side < 6; ++side) {
    const auto g = static_cast<flow::GridSide>(side);
    const auto n = grid.boundary_cells(g);
    EXPECT_EQ(grid.wall_face_count(g), g == flow::GridSide::i_min ? std::size_t(n[0] * n[1]) : 0u)
        << flow::to_string(g);
  }
  EXPECT_TRUE(flow::make_simulation(objects)->obstacles().empty());
  // Written back and read again: the same walls.
  const fs::path saved = dir_ / "saved.json";
  save_scene(s, saved);
  const Scene t = load_scene(saved);
  EXPECT_EQ(t.field.walls.wall_sides, s.field.walls.wall_sides);
  EXPECT_EQ(t.field.walls.wall_speed_fraction, 0.0);
  EXPECT_FALSE(t.field.walls.blanked_walls);
  EXPECT_FALSE(t.field.walls_are_obstacles);
}

TEST_F(SceneWallsTest, ABadSideOrKeyNamesTheKey) {
  auto error = [&](const std::string& walls) {
    const std::string path = write(fin(walls));
    return bubbles::testing::error_message<InvalidInput>([&] { load_scene(path); });
  };
  const std::string side = error(R"({"sides": ["i-", "x+"]})");
  EXPECT_NE(side.find("field.walls.sides[1]"), std::string::npos) << side;
  EXPECT_NE(side.find("i-"), std::string::npos) << side;
  const std::string key = error(R"({"side": ["i-"]})");
  EXPECT_NE(key.find("field.walls"), std::string::npos) << key;
  EXPECT_NE(key.find("side"), std::string::npos) << key;
  const std::string fraction = error(R"({"speed_fraction": -1})");
  EXPECT_NE(fraction.find("field.walls.speed_fraction"), std::string::npos) << fraction;
  const std::string sides = error(R"({"sides": "i-"})");
  EXPECT_NE(sides.find("expected an array of sides"), std::string::npos) << sides;
}

}  // namespace
}  // namespace bubbles::io
