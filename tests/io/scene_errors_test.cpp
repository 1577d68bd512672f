// Tests of io/scene's errors, one test per class: each message names the scene file and the key
// path (missing key, wrong type, unknown key with a suggestion, value out of range, file not
// found, syntax error with line and column).
#include <gtest/gtest.h>

#include <string>

#include "geometry/exceptions.h"
#include "io/scene.h"
#include "tests/io/scene_test_support.h"

namespace bubbles::io {
namespace {

using scene_test::kMinimal;
using scene_test::kSource;
using scene_test::SceneTest;

// ---- Errors: one test per class ----------------------------------------------------------------

TEST_F(SceneTest, MissingKey) {
  expect_error<InvalidInput>(R"({"seeds": []})", {"field", "missing key"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "box", "centre": [0, 0, 0], "size": 1},
                {"type": "box", "centre": [0, 0, 0], "size": 1},
                {"type": "box", "centre": [0, 0, 0]}]})",
                             {"seeds[2].size", "missing key"});
  expect_error<InvalidInput>(R"({"field": {"name": "uniform"}})", {"field.type", "missing key"});
}

TEST_F(SceneTest, WrongType) {
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "rake", "start": [0, 0, 0], "end": [1, 0, 0], "sizes": [0.1, "big"]}]})",
                             {"seeds[0].sizes[1]", "expected a number", "string \"big\""});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "integration": {"steps": 2.5}})",
                             {"integration.steps", "expected an integer"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": {"type": "box"}})",
                             {"seeds", "expected an array"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "lifecycle": {"break": "yes"}})",
                             {"lifecycle.break", "expected true, false or an object"});
}

TEST_F(SceneTest, UnknownKeyIsAnErrorWithASuggestion) {
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "box", "centre": [0, 0, 0], "sise": 1}]})",
                             {"seeds[0].sise", "unknown key", "did you mean 'size'?"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "rankine",
      "parameters": {"core_radus": 1}}})",
                             {"field.parameters.core_radus", "did you mean 'core_radius'?"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "rankne"}})",
                             {"field.name", "did you mean 'rankine'?"});
  // A key of another field type is unknown here, and far from every known key: no suggestion.
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform",
      "grid": "x.bin"}})",
                             {"field.grid", "unknown key for a field of type analytic",
                              "known keys: type, name and parameters"});
  // A key given twice.
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{}, {"type": "box", "size": 1, "size": 2}]})",
                             {"seeds[1].size", "duplicate key"});
}

TEST_F(SceneTest, ValueOutOfRange) {
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "box", "centre": [0, 0, 0], "size": [1, -1, 1]}]})",
                             {"seeds[0].size[1]", "out of range", "> 0", "-1"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "surface": {"depth": 9}})",
                             {"surface.depth", "out of range", "0..6"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "rankine",
      "parameters": {"core_radius": 0}}})",
                             {"field.parameters.core_radius", "out of range"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "output": {"traces": {"ribbons": [[0, 2]]}}})",
                             {"output.traces.ribbons[0]", "not the ends of a hex edge"});
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "box", "centre": [0, 0, 0], "size": 1,
                 "orientation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}]})",
                             {"seeds[0].orientation", "reflection"});
  // Found when building: a grid cell beyond the grid, a seed outside the field's domain.
  const std::string data = kSource + "/data/real/";
  expect_error<InvalidInput>(R"({"field": {"type": "plot3d", "grid": ")" + data +
                                 R"(bluntfinxyz.bin", "solution": ")" + data +
                                 R"(bluntfinq.bin"}, "seeds": [{"type": "grid_cell",
      "i": 1, "j": 1, "k": 1}, {"type": "grid_cell", "i": 39, "j": 0, "k": 0}]})",
                             {"seeds[1]", "39"}, /*build=*/true);
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "potential_sphere"},
      "seeds": [{"type": "box", "centre": [3, 0, 0], "size": 0.5},
                {"type": "box", "name": "in", "centre": [0, 0, 0], "size": 0.5}]})",
                             {"seeds[1]", "seed 'in'", "inside an obstacle"}, /*build=*/true);
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "obstacles": [{"shape": "sphere", "centre": [0, 0, 0], "radius": 1, "name": "ball"}],
      "seeds": [{"type": "rake", "start": [-5, 0, 0], "end": [0, 0, 0], "sizes": [0.1, 0.1]}]})",
                             {"seeds[0].sizes[1]", "inside obstacle 'ball'"}, /*build=*/true);
  expect_error<InvalidInput>(R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "grid_cell", "i": 0, "j": 0, "k": 0}]})",
                             {"seeds[0]", "needs a curvilinear grid field"}, /*build=*/true);
}

TEST_F(SceneTest, FileNotFound) {
  expect_error<IoError>(R"({"field": {"type": "analytic", "name": "uniform"},
      "obstacles": [{"shape": "box", "centre": [0, 0, 0], "size": 1}, {"mesh": "nowhere.stl"}]})",
                        {"obstacles[1].mesh", "file not found", (dir_ / "nowhere.stl").string()});
  expect_error<IoError>(R"({"field": {"type": "vtk", "file": "data/missing.vtk"}})",
                        {"field.file", "file not found", "missing.vtk"});
  // The scene file itself.
  const std::string missing = (dir_ / "absent.json").string();
  try {
    load_scene(missing);
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("scene '" + missing + "': file not found"),
              std::string::npos)
        << e.what();
  }
  // A file that exists but is no mesh: the reader's error, with the key in front.
  write("bad.off", "this is not a mesh\n");
  expect_error<IoError>(R"({"field": {"type": "analytic", "name": "uniform"},
      "obstacles": [{"mesh": "bad.off"}]})",
                        {"obstacles[0]: ", "bad.off"}, /*build=*/true);
}

TEST_F(SceneTest, SyntaxErrorNamesLineAndColumn) {
  expect_error<IoError>("{\n  \"field\": {\"type\": \"analytic\",\n    \"name\": \"uniform\",,\n}}",
                        {"JSON syntax error at line 3, column 23"});
  expect_error<IoError>("", {"JSON syntax error at line 1"});
}

// ---- Simulation --------------------------------------------------------------------------------

}  // namespace
}  // namespace bubbles::io
