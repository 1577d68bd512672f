#pragma once
// What the scene tests share (scene_test.cpp, scene_errors_test.cpp): the temp-directory fixture
// that writes scenes and meshes and checks error messages, and the smallest scene.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/obstacle_shapes.h"
#include "io/mesh_io.h"
#include "io/scene.h"
#include "tests/support/temp_dir_test.h"

// A named namespace (not an anonymous one): GoogleTest needs one fixture class across the files.
namespace bubbles::io::scene_test {

namespace fs = std::filesystem;

inline const std::string kSource = BUBBLES_SOURCE_DIR;

class SceneTest : public bubbles::testing::TempDirTest {
 protected:
  // A mesh file of the box [lo, hi].
  std::string write_box(const std::string& name, const Vec3& lo, const Vec3& hi) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    const geometry::ShapeMesh m = geometry::box_mesh(lo, hi);
    ExportOptions options;
    options.normals = false;
    write_mesh(p.string(), m.positions, m.triangles, options);
    return p.string();
  }
  // load_scene of `text` written to scene.json.
  Scene load(const std::string& text) { return load_scene(write("scene.json", text)); }

  // Expects load (or build, with `build`) of `text` to throw E whose message names the scene
  // file and contains every one of `parts`.
  template <class E>
  void expect_error(const std::string& text, const std::vector<std::string>& parts,
                    bool build = false) {
    const std::string path = write("scene.json", text);
    try {
      const Scene s = load_scene(path);
      if (build) build_scene(s);
      ADD_FAILURE() << "no error for " << text;
    } catch (const E& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("scene '" + path + "'"), std::string::npos) << what;
      for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
    }
  }
};

inline const char* kMinimal = R"({"field": {"type": "analytic", "name": "uniform"}})";

}  // namespace bubbles::io::scene_test
