// The surface section's finishing and smoothing keys (docs/scenes.md, "surface"): read back with
// the values written, written back by save_scene, defaults those of geometry::SurfaceOptions, and
// an out-of-range value named by its key path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/exceptions.h"
#include "io/scene.h"
#include "io/scene_writer.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

class SceneSurfaceSmoothing : public bubbles::testing::TempDirTest {
 protected:
  Scene load(const std::string& text) {
    const std::filesystem::path p = dir_ / "scene.json";
    std::ofstream(p) << text;
    return load_scene(p);
  }
};

TEST_F(SceneSurfaceSmoothing, KeysAreReadAndWrittenBack) {
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "surface": {"finishing_pairs": 7, "finishing_lambda": 0.4, "finishing_mu": -0.45,
                "normalised_frame": false, "radial_iterations": 12,
                "radial_threshold_deg": 15.5, "radial_volume_weight": 0.2,
                "radial_volume_weight_hard": 0.3, "radial_volume_floor": 0.7,
                "radial_volume_weight_floor": 0.05, "refinish_rounds": 2,
                "refinish_threshold_deg": 12.5}})");
  EXPECT_EQ(s.surface.finishing_pairs, 7);
  EXPECT_EQ(s.surface.finishing_lambda, 0.4);
  EXPECT_EQ(s.surface.finishing_mu, -0.45);
  EXPECT_FALSE(s.surface.normalised_frame);
  EXPECT_EQ(s.surface.radial_iterations, 12);
  EXPECT_EQ(s.surface.radial_threshold_deg, 15.5);
  EXPECT_EQ(s.surface.radial_volume_weight, 0.2);
  EXPECT_EQ(s.surface.radial_volume_weight_hard, 0.3);
  EXPECT_EQ(s.surface.radial_volume_floor, 0.7);
  EXPECT_EQ(s.surface.radial_volume_weight_floor, 0.05);
  EXPECT_EQ(s.surface.refinish_rounds, 2);
  EXPECT_EQ(s.surface.refinish_threshold_deg, 12.5);

  const std::filesystem::path again = dir_ / "again.json";
  save_scene(s, again);
  const Scene t = load_scene(again);
  EXPECT_EQ(t.surface.finishing_pairs, 7);
  EXPECT_EQ(t.surface.finishing_lambda, 0.4);
  EXPECT_EQ(t.surface.finishing_mu, -0.45);
  EXPECT_FALSE(t.surface.normalised_frame);
  EXPECT_EQ(t.surface.radial_iterations, 12);
  EXPECT_EQ(t.surface.radial_threshold_deg, 15.5);
  EXPECT_EQ(t.surface.radial_volume_weight, 0.2);
  EXPECT_EQ(t.surface.radial_volume_weight_hard, 0.3);
  EXPECT_EQ(t.surface.radial_volume_floor, 0.7);
  EXPECT_EQ(t.surface.radial_volume_weight_floor, 0.05);
  EXPECT_EQ(t.surface.refinish_rounds, 2);
  EXPECT_EQ(t.surface.refinish_threshold_deg, 12.5);
}

TEST_F(SceneSurfaceSmoothing, DefaultsAreTheLibrarys) {
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform"}})");
  const geometry::SurfaceOptions d;
  EXPECT_EQ(s.surface.finishing_pairs, d.finishing_pairs);
  EXPECT_EQ(s.surface.finishing_lambda, d.finishing_lambda);
  EXPECT_EQ(s.surface.finishing_mu, d.finishing_mu);
  EXPECT_EQ(s.surface.normalised_frame, d.normalised_frame);
  EXPECT_EQ(s.surface.radial_iterations, d.radial_iterations);
  EXPECT_EQ(s.surface.radial_threshold_deg, d.radial_threshold_deg);
  EXPECT_EQ(s.surface.radial_volume_weight, d.radial_volume_weight);
  EXPECT_EQ(s.surface.radial_volume_weight_hard, d.radial_volume_weight_hard);
  EXPECT_EQ(s.surface.radial_volume_floor, d.radial_volume_floor);
  EXPECT_EQ(s.surface.radial_volume_weight_floor, d.radial_volume_weight_floor);
  EXPECT_EQ(s.surface.refinish_rounds, d.refinish_rounds);
  EXPECT_EQ(s.surface.refinish_threshold_deg, d.refinish_threshold_deg);
}

TEST_F(SceneSurfaceSmoothing, OutOfRangeValuesNameTheirKey) {
  const struct {
    const char* surface;
    const char* key;
  } cases[] = {{R"("finishing_pairs": -1)", "surface.finishing_pairs"},
               {R"("finishing_lambda": 1.5)", "surface.finishing_lambda"},
               {R"("finishing_mu": -0.2)", "surface.finishing_mu"},
               {R"("radial_iterations": -3)", "surface.radial_iterations"},
               {R"("radial_threshold_deg": 90)", "surface.radial_threshold_deg"},
               {R"("radial_volume_weight": -1)", "surface.radial_volume_weight"},
               {R"("radial_volume_weight_hard": -1)", "surface.radial_volume_weight_hard"},
               {R"("radial_volume_floor": 1)", "surface.radial_volume_floor"},
               {R"("radial_volume_floor": -0.5)", "surface.radial_volume_floor"},
               {R"("radial_volume_weight_floor": -1)", "surface.radial_volume_weight_floor"},
               {R"("refinish_rounds": 101)", "surface.refinish_rounds"},
               {R"("refinish_threshold_deg": 180)", "surface.refinish_threshold_deg"},
               {R"("refinish_threshold_deg": "high")", "surface.refinish_threshold_deg"},
               {R"("normalised_frame": 3)", "surface.normalised_frame"}};
  for (const auto& c : cases) {
    const std::string text = std::string(R"({"field": {"type": "analytic", "name": "uniform"},
      "surface": {)") + c.surface +
                             "}}";
    try {
      load(text);
      ADD_FAILURE() << "no error for " << c.surface;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace bubbles::io
