// io::SeriesWriter: a step whose bubble files cannot all be written leaves none of them and is
// not listed in the .pvd; the steps before it stay complete and listed.
#include "io/series_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "geometry/exceptions.h"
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

}  // namespace
}  // namespace bubbles::io
