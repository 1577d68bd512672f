// io::SeriesWriter: a step whose bubble files cannot all be written leaves none of them and is
// not listed in the .pvd; the steps before it stay complete and listed.
#include "io/series_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "geometry/exceptions.h"
#include "geometry/float_margin.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "io/mesh_io.h"
#include "io/run_directory.h"
#include "io/scene.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

class SeriesWriterTest : public bubbles::testing::TempDirTest {};

const char* kScene = R"({
  "field": {"type": "analytic", "name": "rotation"},
  "seeds": [{"type": "box", "name": "a", "centre": [1, 0, 0], "size": [0.3, 0.3, 0.3]}],
  "integration": {"dt": 0.05, "steps": 4},
  "output": {"formats": ["ply", "off", "vtp"]}
})";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_F(SeriesWriterTest, AStepThatFailsHalfwayLeavesNoFileOfItsOwn) {
  const Scene scene = parse_scene(kScene, "s.json", dir_);
  const SceneObjects objects = build_scene(scene);
  std::unique_ptr<flow::Simulation> sim = make_simulation(objects);
  const fs::path out = dir_ / "out";
  RunDirectory run(out);
  SeriesWriter writer(run, scene, scene.steps);
  writer.write_step(*sim);  // step 0: complete
  const int digits = step_digits(scene.steps);
  for (const char* ext : {"ply", "off", "vtp"})
    EXPECT_TRUE(fs::exists(out / step_file_name("bubbles", 0, ext, digits))) << ext;

  // Step 1's .vtp cannot be renamed into place (a directory holds its name): the PLY and OFF
  // written before it must go too.
  sim->step();
  const fs::path blocker = out / step_file_name("bubbles", 1, "vtp", digits);
  fs::create_directory(blocker);
  fs::create_directory(blocker / "child");  // not empty, so that rename() cannot replace it
  EXPECT_THROW(writer.write_step(*sim), IoError);
  EXPECT_FALSE(fs::exists(out / step_file_name("bubbles", 1, "ply", digits)));
  EXPECT_FALSE(fs::exists(out / step_file_name("bubbles", 1, "off", digits)));
  EXPECT_TRUE(fs::is_directory(blocker));  // not ours: left alone
  const std::string pvd = slurp(out / "bubbles.pvd");
  EXPECT_NE(pvd.find(step_file_name("bubbles", 0, "vtp", digits)), std::string::npos);
  EXPECT_EQ(pvd.find(step_file_name("bubbles", 1, "vtp", digits)), std::string::npos) << pvd;
  for (const char* ext : {"ply", "off", "vtp"})
    EXPECT_TRUE(fs::exists(out / step_file_name("bubbles", 0, ext, digits))) << ext;
  // No temporary is left either.
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find("bubbles-tmp"), std::string::npos) << e.path();
}

// A uniform-flow scene with one box seed of size 1 at `centre`, written as float32.
std::string float32_scene(double centre) {
  return R"({
  "field": {"type": "analytic", "name": "uniform"},
  "seeds": [{"type": "box", "name": "far", "centre": [)" +
         std::to_string(centre) + R"(, 0, 0], "size": [1, 0.8, 0.6]}],
  "integration": {"dt": 0.05, "steps": 2},
  "output": {"formats": ["ply", "vtp"], "precision": "float32"}
})";
}

TEST_F(SeriesWriterTest, Float32FilesHoldBubblesThatStillVerifyAsContained) {
  const Scene scene = parse_scene(float32_scene(1e5), "f.json", dir_);
  ASSERT_EQ(scene.output.precision, PositionPrecision::float32);
  const SceneObjects objects = build_scene(scene);
  std::unique_ptr<flow::Simulation> sim = make_simulation(objects);
  const fs::path out = dir_ / "out";
  RunDirectory run(out);
  SeriesWriter writer(run, scene, scene.steps);
  writer.write_step(*sim);
  const int digits = step_digits(scene.steps);
  const fs::path ply = out / step_file_name("bubbles", 0, "ply", digits);
  const std::string text = slurp(ply);
  EXPECT_NE(text.find("property float x"), std::string::npos);
  EXPECT_NE(slurp(out / step_file_name("bubbles", 0, "vtp", digits)).find("type=\"Float32\""),
            std::string::npos);
  const geometry::HexCell& cell = sim->bubbles()[0].cell;
  const auto& tris = geometry::surface_topology(scene.surface.depth).finest().triangles;
  const MeshData back = read_mesh(ply.string());
  ASSERT_EQ(back.positions.size(), static_cast<std::size_t>(geometry::vertex_count(2)));
  EXPECT_TRUE(geometry::verify_surface(back.positions, tris, cell).valid());
  // What makes the test meaningful: the default margin, rounded the same way, is not contained.
  const geometry::Surface plain = geometry::make_surface(cell, scene.surface);
  EXPECT_GT(geometry::float32_margin(cell, plain.kernel_point), scene.surface.containment_margin);
  EXPECT_FALSE(
      geometry::verify_surface(as_written(plain.positions, PositionPrecision::float32), tris, cell)
          .valid());
}

TEST_F(SeriesWriterTest, ABubbleFloat32CannotHoldStopsTheStepNamingIt) {
  const Scene scene = parse_scene(float32_scene(1e8), "f.json", dir_);
  const SceneObjects objects = build_scene(scene);
  std::unique_ptr<flow::Simulation> sim = make_simulation(objects);
  const fs::path out = dir_ / "out";
  RunDirectory run(out);
  SeriesWriter writer(run, scene, scene.steps);
  try {
    writer.write_step(*sim);
    FAIL() << "a cell at 1e8 was written as float32";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step 0: bubble 0 (\"far\") is too small or too far from the origin for "
                     "float32"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("output.precision"), std::string::npos) << m;
  }
  const int digits = step_digits(scene.steps);
  EXPECT_FALSE(fs::exists(out / step_file_name("bubbles", 0, "ply", digits)));
  EXPECT_FALSE(fs::exists(out / step_file_name("bubbles", 0, "vtp", digits)));
}

}  // namespace
}  // namespace bubbles::io
