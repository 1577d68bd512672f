// The seeds that make many bubbles (docs/scenes.md, seeds): a grid filling a box, a rake given as
// a count and one size, and a file of cells. Each is parsed and built, its first and last bubble
// checked against exact positions, names and keys; each bad value gives its exact message; a
// cells file's messages name the file and the line and never quote its text.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flow/scalars.h"
#include "geometry/exceptions.h"
#include "io/scene.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

class SceneSeedsTest : public bubbles::testing::TempDirTest {
 protected:
  std::string scene_path() const { return (dir_ / "scene.json").string(); }
  // A scene in a uniform field with `seeds` (JSON array text) and `extra` top-level keys.
  std::string scene(const std::string& seeds, const std::string& extra = "") {
    return write("scene.json", R"({"field": {"type": "analytic", "name": "uniform"}, "seeds": )" +
                                   seeds + extra + "}");
  }
  // The message of the InvalidInput that loading (and with `build`, building) throws.
  std::string error(const std::string& seeds, bool build = false, const std::string& extra = "") {
    const std::string path = scene(seeds, extra);
    try {
      const Scene s = load_scene(path);
      if (build) build_scene(s);
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::string prefix() const { return "scene '" + scene_path() + "': "; }
};

void expect_corner(const Vec3& p, double x, double y, double z) {
  EXPECT_DOUBLE_EQ(p.x(), x);
  EXPECT_DOUBLE_EQ(p.y(), y);
  EXPECT_DOUBLE_EQ(p.z(), z);
}

TEST_F(SceneSeedsTest, GridFillsItsBoxWithNxNyNzBubbles) {
  const Scene s = load_scene(scene(R"([{"type": "grid", "name": "g",
      "box": {"centre": [1, 2, 3], "size": [2, 4, 6]}, "counts": [2, 2, 3], "fill": 0.5}])"));
  ASSERT_EQ(s.seeds.size(), 1u);
  EXPECT_EQ(s.seeds[0].kind, SceneSeed::Kind::grid);
  EXPECT_EQ(s.seeds[0].counts, (std::array<int, 3>{2, 2, 3}));
  EXPECT_EQ(s.seeds[0].fill, 0.5);
  EXPECT_EQ(seed_cell_count(s.seeds[0]), 12u);

  const SceneObjects o = build_scene(s);
  ASSERT_EQ(o.seeds.size(), 12u);
  // Tiles of 1 x 2 x 2, bubbles of half that: the first centred at (0.5, 1, 1), i fastest.
  EXPECT_EQ(o.seeds[0].name, "g[0,0,0]");
  EXPECT_EQ(o.seeds[0].key, "seeds[0].cells[0,0,0]");
  expect_corner(o.seeds[0].cell.corners[0], 0.25, 0.5, 0.5);
  expect_corner(o.seeds[0].cell.corners[6], 0.75, 1.5, 1.5);
  EXPECT_EQ(o.seeds[1].name, "g[1,0,0]");
  expect_corner(o.seeds[1].cell.corners[0], 1.25, 0.5, 0.5);
  EXPECT_EQ(o.seeds[11].name, "g[1,1,2]");
  EXPECT_EQ(o.seeds[11].key, "seeds[0].cells[1,1,2]");
  expect_corner(o.seeds[11].cell.corners[6], 1.75, 3.5, 5.5);
  for (const auto& seed : o.seeds) EXPECT_NEAR(flow::volume(seed.cell), 0.5, 1e-12) << seed.name;
}

TEST_F(SceneSeedsTest, GridDefaultsOneCountForAllAxesAndAnOrientedBox) {
  const Scene s = load_scene(scene(R"([{"type": "grid",
      "box": {"centre": [0, 0, 0], "size": 4, "orientation": {"axis": [0, 0, 1], "degrees": 90}},
      "counts": 4}])"));
  EXPECT_EQ(s.seeds[0].counts, (std::array<int, 3>{4, 4, 4}));
  EXPECT_EQ(s.seeds[0].fill, 0.8);
  const SceneObjects o = build_scene(s);
  ASSERT_EQ(o.seeds.size(), 64u);
  EXPECT_EQ(o.seeds[0].name, "seeds[0][0,0,0]");
  // The box's x axis is the world's y: bubble (1, 0, 0) is one tile along +y from (0, 0, 0).
  Vec3 c0 = Vec3::Zero(), c1 = Vec3::Zero();
  for (int c = 0; c < 8; ++c)
    c0 += o.seeds[0].cell.corners[c] / 8, c1 += o.seeds[1].cell.corners[c] / 8;
  EXPECT_NEAR(c0.x(), 1.5, 1e-12);
  EXPECT_NEAR(c0.y(), -1.5, 1e-12);
  EXPECT_NEAR(c0.z(), -1.5, 1e-12);
  EXPECT_NEAR((c1 - c0 - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(flow::volume(o.seeds[63].cell), 0.8 * 0.8 * 0.8, 1e-12);
}

TEST_F(SceneSeedsTest, RakeWithACountAndOneSize) {
  const Scene s = load_scene(scene(R"([{"type": "rake", "name": "r", "start": [0, 0, 0],
      "end": [0, 3, 0], "count": 3, "size": 0.2}])"));
  EXPECT_EQ(s.seeds[0].sizes, (std::vector<double>{0.2, 0.2, 0.2}));
  EXPECT_TRUE(s.seeds[0].rake_count);
  const SceneObjects o = build_scene(s);
  ASSERT_EQ(o.seeds.size(), 3u);
  EXPECT_EQ(o.seeds[2].name, "r[2]");
  EXPECT_EQ(o.seeds[2].key, "seeds[0].sizes[2]");
  expect_corner(o.seeds[0].cell.corners[0], -0.1, -0.1, -0.1);
  expect_corner(o.seeds[1].cell.corners[0], -0.1, 1.4, -0.1);
  expect_corner(o.seeds[2].cell.corners[6], 0.1, 3.1, 0.1);
}

TEST_F(SceneSeedsTest, CellsFileOneCellALine) {
  write("seeds.txt",
        "# two unit cubes\n"
        "0 0 0  1 0 0  1 1 0  0 1 0  0 0 1  1 0 1  1 1 1  0 1 1\n"
        "\n"
        "2,0,0, 3,0,0, 3,1,0, 2,1,0, 2,0,1, 3,0,1, 3,1,1, 2,1,1  # the second\n");
  const Scene s = load_scene(scene(R"([{"type": "cells", "name": "c", "file": "seeds.txt"}])"));
  ASSERT_EQ(s.seeds[0].cells.size(), 2u);
  EXPECT_EQ(s.seeds[0].lines, (std::vector<int>{2, 4}));
  EXPECT_EQ(s.seeds[0].file, dir_ / "seeds.txt");
  const SceneObjects o = build_scene(s);
  ASSERT_EQ(o.seeds.size(), 2u);
  EXPECT_EQ(o.seeds[1].name, "c[1]");
  EXPECT_EQ(o.seeds[1].key, "seeds[0].cells[1]");
  expect_corner(o.seeds[1].cell.corners[0], 2, 0, 0);
  expect_corner(o.seeds[1].cell.corners[6], 3, 1, 1);
}

TEST_F(SceneSeedsTest, RakeFormsExactlyOne) {
  EXPECT_EQ(
      error(R"([{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0], "sizes": [1],
      "count": 2, "size": 1}])"),
      prefix() + "seeds[0]: give either 'sizes' (one per cube) or 'count' and 'size', not both");
  EXPECT_EQ(error(R"([{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0]}])"),
            prefix() +
                "seeds[0].sizes: missing key (give 'sizes', one cube edge length per cube, or "
                "'count' and 'size')");
  EXPECT_EQ(error(R"([{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0], "count": 2}])"),
            prefix() +
                "seeds[0].size: missing key (a rake with 'count' needs 'size', the cube edge "
                "length)");
  EXPECT_EQ(error(R"([{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0], "size": 2}])"),
            prefix() +
                "seeds[0].count: missing key (a rake with 'size' needs 'count', the number of "
                "cubes)");
  EXPECT_EQ(
      error(R"([{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0], "count": 0, "size": 1}])"),
      prefix() + "seeds[0].count: out of range: must be in 1..1000000, got 0");
  EXPECT_EQ(
      error(R"([{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0], "count": 2, "size": 0}])"),
      prefix() + "seeds[0].size: out of range: must be > 0, got 0");
}

TEST_F(SceneSeedsTest, GridBadValues) {
  const std::string box = R"("box": {"centre": [0, 0, 0], "size": 1})";
  EXPECT_EQ(error(R"([{"type": "grid", "counts": 2}])"),
            prefix() +
                "seeds[0].box: missing key (the box the grid fills: 'centre', 'size', "
                "'orientation')");
  EXPECT_EQ(error(R"([{"type": "grid", )" + box + "}]"),
            prefix() + "seeds[0].counts: missing key (bubbles along the box's axes: [nx, ny, nz])");
  EXPECT_EQ(error(R"([{"type": "grid", )" + box + R"(, "counts": [2, 0, 2]}])"),
            prefix() + "seeds[0].counts[1]: out of range: must be >= 1, got 0");
  EXPECT_EQ(error(R"([{"type": "grid", )" + box + R"(, "counts": [2, 2]}])"),
            prefix() +
                "seeds[0].counts: expected 3 integers [nx, ny, nz] >= 1, or one for all three, "
                "got array [2,2]");
  EXPECT_EQ(error(R"([{"type": "grid", )" + box + R"(, "counts": [1000, 1000, 2]}])"),
            prefix() +
                "seeds[0].counts: out of range: must be at most 1000000 bubbles in all (nx ny "
                "nz), got 2000000");
  EXPECT_EQ(error(R"([{"type": "grid", )" + box + R"(, "counts": 2, "fill": 1.5}])"),
            prefix() + "seeds[0].fill: out of range: must be in (0, 1], got 1.5");
  EXPECT_EQ(error(R"([{"type": "grid", )" + box + R"(, "counts": 2, "fill": 0}])"),
            prefix() + "seeds[0].fill: out of range: must be in (0, 1], got 0");
  EXPECT_EQ(error(R"([{"type": "grid", "box": {"centre": [0, 0, 0], "size": [1, -1, 1]},
      "counts": 2}])"),
            prefix() + "seeds[0].box.size[1]: out of range: must be > 0, got -1");
  const std::string typo = error(R"([{"type": "grid", "box": {"centre": [0, 0, 0], "sise": 1},
      "counts": 2}])");
  EXPECT_NE(typo.find(prefix() + "seeds[0].box"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean 'size'?"), std::string::npos) << typo;
}

TEST_F(SceneSeedsTest, CellsFileErrorsNameTheLineAndNeverQuoteTheFile) {
  const std::string file = (dir_ / "seeds.txt").string();
  const std::string seeds = R"([{"type": "cells", "file": "seeds.txt"}])";
  write("seeds.txt", "# a comment\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n1 2 3\n");
  EXPECT_EQ(error(seeds), prefix() + "seeds[0].file: cells file '" + file +
                              "', line 3: expected 24 numbers (8 corners x y z in VTK hexahedron "
                              "order), found 3");
  write("seeds.txt", "0 0 0 1 hunter2secret 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n");
  const std::string secret = error(seeds);
  EXPECT_EQ(secret, prefix() + "seeds[0].file: cells file '" + file +
                        "', line 1: number 5 (a 13-character token) is not a number");
  EXPECT_EQ(secret.find("hunter2"), std::string::npos);
  write("seeds.txt", "# only comments\n\n");
  EXPECT_EQ(error(seeds), prefix() + "seeds[0].file: cells file '" + file +
                              "': no cells (expected one cell of 24 numbers (8 corners x y z in "
                              "VTK hexahedron order) a line)");
  EXPECT_EQ(error(R"([{"type": "cells"}])"),
            prefix() +
                "seeds[0].file: missing key (a text file of 24 numbers (8 corners x y z in VTK "
                "hexahedron order) a line)");

  // Built: a cell inside an obstacle names its key, the file and the line.
  write("seeds.txt",
        "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
        "# the second is in the ball\n"
        "4.9 -0.1 -0.1 5.1 -0.1 -0.1 5.1 0.1 -0.1 4.9 0.1 -0.1 "
        "4.9 -0.1 0.1 5.1 -0.1 0.1 5.1 0.1 0.1 4.9 0.1 0.1\n");
  const std::string built = error(seeds, true, R"(, "obstacles": [{"shape": "sphere",
      "name": "ball", "centre": [5, 0, 0], "radius": 1}])");
  EXPECT_EQ(built.rfind(prefix() + "seeds[0].cells[1]: cells file '" + file +
                            "', line 3: seed 'seeds[0][1]': corner 0 at (4.9",
                        0),
            0u)
      << built;
  EXPECT_NE(built.find("is inside obstacle 'ball'"), std::string::npos) << built;
}

}  // namespace
}  // namespace bubbles::io
