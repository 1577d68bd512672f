// Tests of io/scene: every section read back with the values written, the documented defaults,
// relative path resolution, and built objects checked against exact values (box volume, rake
// count, grid cell corners of the blunt fin). The errors are in scene_errors_test.cpp.
#include "io/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/scalars.h"
#include "geometry/exceptions.h"
#include "geometry/obstacle_shapes.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "tests/io/scene_test_support.h"

namespace bubbles::io {
namespace {

using scene_test::kMinimal;
using scene_test::kSource;
using scene_test::SceneTest;
namespace fs = std::filesystem;

TEST_F(SceneTest, DefaultsAreTheDocumentedOnes) {
  const Scene s = load(kMinimal);
  EXPECT_EQ(s.source, dir_ / "scene.json");
  EXPECT_EQ(s.directory, fs::absolute(dir_).lexically_normal());
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.field.kind, SceneField::Kind::analytic);
  EXPECT_EQ(s.field.name, "uniform");
  EXPECT_TRUE(s.field.parameters.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.seeds.empty());
  EXPECT_EQ(s.steps, 100);
  const flow::SimulationOptions defaults;
  EXPECT_EQ(s.simulation.method, flow::Method::rk4);
  EXPECT_EQ(s.simulation.dt, defaults.dt);
  EXPECT_TRUE(s.simulation.erode);
  EXPECT_EQ(s.simulation.erode_options.clearance, defaults.erode_options.clearance);
  EXPECT_EQ(s.simulation.erode_options.max_iterations, defaults.erode_options.max_iterations);
  EXPECT_TRUE(s.simulation.split);
  EXPECT_EQ(s.simulation.split_options.clearance, defaults.split_options.clearance);
  EXPECT_EQ(s.simulation.split_options.min_child_fraction,
            defaults.split_options.min_child_fraction);
  EXPECT_FALSE(s.simulation.break_enabled);
  EXPECT_EQ(s.simulation.break_options.min_size, 0);
  EXPECT_EQ(s.simulation.break_options.max_aspect_ratio, 4);
  EXPECT_EQ(s.simulation.max_bubbles, 100000);
  EXPECT_EQ(s.simulation.threads, 0);
  const geometry::SurfaceOptions surface;
  EXPECT_EQ(s.surface.depth, 2);
  EXPECT_TRUE(s.surface.adaptive.enabled);  // adaptive subdivision is the default
  EXPECT_EQ(s.surface.fairing, geometry::FairingOperator::curvature_weighted);
  EXPECT_EQ(s.surface.iterations_per_level, surface.iterations_per_level);
  EXPECT_EQ(s.surface.final_iterations, surface.final_iterations);
  EXPECT_EQ(s.surface.lambda, surface.lambda);
  EXPECT_EQ(s.surface.hibernate_face_centres, surface.hibernate_face_centres);
  EXPECT_EQ(s.surface.hard_rule, geometry::HardRule::reflex_hex_edges);
  EXPECT_EQ(s.surface.containment_margin, surface.containment_margin);
  EXPECT_EQ(s.colour.scalar, ColourScalar::relative_volume);
  EXPECT_EQ(s.colour.map, "viridis");
  EXPECT_TRUE(s.colour.auto_range);
  EXPECT_FALSE(s.colour.checker);
  EXPECT_TRUE(s.output.ply);
  EXPECT_FALSE(s.output.off);
  EXPECT_TRUE(s.output.vtp);
  EXPECT_TRUE(s.output.ply_binary);
  EXPECT_EQ(s.output.every, 1);
  EXPECT_FALSE(s.output.traces());
}

TEST_F(SceneTest, AnalyticFieldAndTopLevel) {
  const Scene s = load(R"({
    // comments are allowed
    "description": "a vortex",
    "field": {"type": "analytic", "name": "rankine",
              "parameters": {"core_radius": 0.5, "circulation": 3}},
    "threads": 3
  })");
  EXPECT_EQ(s.description, "a vortex");
  EXPECT_EQ(s.field.name, "rankine");
  ASSERT_EQ(s.field.parameters.size(), 2u);
  EXPECT_EQ(s.field.parameters.at("core_radius"), 0.5);
  EXPECT_EQ(s.field.parameters.at("circulation"), 3);
  EXPECT_EQ(s.simulation.threads, 3);

  // The built field uses them: v_theta at the core radius is G / (2 pi R).
  const SceneObjects o = build_scene(s);
  const auto& f = dynamic_cast<const flow::AnalyticVectorField&>(*o.field);
  Vec3 v;
  ASSERT_EQ(f.velocity(Vec3(0.5, 0, 0), v), flow::Validity::valid);
  EXPECT_NEAR(v.y(), 3 / (2 * M_PI * 0.5), 1e-14);
  EXPECT_NEAR(v.x(), 0, 1e-15);
}

TEST_F(SceneTest, VtkAndPlot3dFields) {
  const std::string data = kSource + "/data/real/";
  const Scene v = load(R"({"field": {"type": "vtk", "file": ")" + data +
                       R"(carotid.vtk.gz", "vectors": "vectors"}})");
  EXPECT_EQ(v.field.kind, SceneField::Kind::vtk);
  EXPECT_EQ(v.field.file, fs::path(data + "carotid.vtk.gz").lexically_normal());
  EXPECT_EQ(v.field.vectors, "vectors");

  const Scene p = load(R"({"field": {"type": "plot3d", "grid": ")" + data +
                       R"(bluntfinxyz.bin", "solution": ")" + data +
                       R"(bluntfinq.bin", "byte_order": "big", "precision": "float32",
      "record_markers": false, "multi_block": "auto", "iblank": false, "bad_density": "blank"}})");
  EXPECT_EQ(p.field.kind, SceneField::Kind::plot3d);
  EXPECT_EQ(p.field.grid.filename(), "bluntfinxyz.bin");
  EXPECT_EQ(p.field.solution.filename(), "bluntfinq.bin");
  EXPECT_EQ(p.field.plot3d.byte_order, Plot3dOptions::ByteOrder::big_endian);
  EXPECT_EQ(p.field.plot3d.precision, Plot3dOptions::Precision::float32);
  EXPECT_EQ(p.field.plot3d.record_markers, Plot3dOptions::Choice::no);
  EXPECT_EQ(p.field.plot3d.multi_block, Plot3dOptions::Choice::automatic);
  EXPECT_EQ(p.field.plot3d.iblank, Plot3dOptions::Choice::no);
  EXPECT_EQ(p.field.plot3d.bad_density, Plot3dOptions::BadDensity::blank);
}

TEST_F(SceneTest, PanelFlowFieldAroundAShapeIsAlsoAnObstacle) {
  const Scene s = load(R"({"field": {"type": "panel_flow", "shape": "sphere", "centre": [0, 0, 0],
      "radius": 1, "subdivisions": 1, "free_stream": [2, 0, 0], "name": "ball",
      "max_panels": 100, "far_field_factor": "infinity"}})");
  EXPECT_EQ(s.field.kind, SceneField::Kind::panel_flow);
  EXPECT_EQ(s.field.body.shape.kind, SceneShape::Kind::sphere);
  EXPECT_EQ(s.field.body.shape.subdivisions, 1);
  EXPECT_EQ(s.field.body_name, "ball");
  EXPECT_EQ(s.field.free_stream, Vec3(2, 0, 0));
  EXPECT_EQ(s.field.panel.max_panels, 100);
  EXPECT_TRUE(std::isinf(s.field.panel.far_field_factor));
  EXPECT_TRUE(s.field.add_as_obstacle);

  const SceneObjects o = build_scene(s);
  const auto& panel = dynamic_cast<const flow::PanelPotentialFlow&>(*o.field);
  EXPECT_EQ(panel.panel_count(), 80u);  // 20 * 4^1
  ASSERT_EQ(o.obstacles.size(), 1u);
  EXPECT_EQ(o.obstacles[0].get(), &panel.obstacle());
  EXPECT_EQ(o.obstacles[0]->name(), "ball");
  // Far upstream the flow is the free stream (the sphere's effect decays as r^-3).
  Vec3 v;
  flow::Validity valid;
  const Vec3 far(-200, 0, 0);
  o.field->sample(&far, 1, &v, &valid);
  EXPECT_NEAR(v.x(), 2, 1e-5);

  const Scene t = load(R"({"field": {"type": "panel_flow", "shape": "box", "centre": [0, 0, 0],
      "size": 1, "add_as_obstacle": false}})");
  EXPECT_TRUE(build_scene(t).obstacles.empty());
}

TEST_F(SceneTest, ObstaclesFromFilesAndShapes) {
  write_box("meshes/unit.off", Vec3::Zero(), Vec3::Ones());
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "obstacles": [
      {"mesh": "meshes/unit.off", "scale": 2, "translate": [10, 0, 0], "reorient": true,
       "check_self_intersection": false},
      {"shape": "sphere", "centre": [0, 5, 0], "radius": 0.5, "subdivisions": 2, "name": "ball"},
      {"shape": "box", "centre": [0, 0, 5], "size": [1, 2, 3]},
      {"shape": "cylinder", "centre": [5, 5, 5], "axis": [0, 0, 2], "length": 2, "radius": 0.25,
       "segments": 12}
    ]})");
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].key, "obstacles[0]");
  EXPECT_EQ(s.obstacles[0].name, "unit");  // the file's stem
  EXPECT_EQ(s.obstacles[0].surface.file, dir_ / "meshes/unit.off");
  EXPECT_EQ(s.obstacles[0].surface.scale, 2);
  EXPECT_EQ(s.obstacles[0].surface.translate, Vec3(10, 0, 0));
  EXPECT_TRUE(s.obstacles[0].surface.options.reorient);
  EXPECT_FALSE(s.obstacles[0].surface.options.check_self_intersection);
  EXPECT_EQ(s.obstacles[1].name, "ball");
  EXPECT_EQ(s.obstacles[1].surface.shape.radius, 0.5);
  EXPECT_EQ(s.obstacles[2].name, "box");  // the shape's kind
  EXPECT_EQ(s.obstacles[2].surface.shape.size, Vec3(1, 2, 3));
  EXPECT_EQ(s.obstacles[3].surface.shape.axis, Vec3(0, 0, 1));  // normalised
  EXPECT_EQ(s.obstacles[3].surface.shape.segments, 12);

  const SceneObjects o = build_scene(s);
  ASSERT_EQ(o.obstacles.size(), 4u);
  EXPECT_NEAR(o.obstacles[0]->volume(), 8, 1e-12);  // scaled by 2
  EXPECT_EQ(o.obstacles[0]->bounds().lo, Vec3(10, 0, 0));
  EXPECT_EQ(o.obstacles[0]->bounds().hi, Vec3(12, 2, 2));
  // Inscribed icosphere: below the sphere's volume, above the inner sphere's.
  const double r = 0.5, v_ball = o.obstacles[1]->volume();
  EXPECT_LT(v_ball, 4.0 / 3 * M_PI * r * r * r);
  EXPECT_GT(v_ball, 0.9 * 4.0 / 3 * M_PI * r * r * r);
  EXPECT_NEAR(o.obstacles[2]->volume(), 6, 1e-12);
  EXPECT_EQ(o.obstacles[2]->bounds().lo, Vec3(-0.5, -1, 3.5));
  // The 12-gon prism: (12/2) r^2 sin(2 pi / 12) * length.
  EXPECT_NEAR(o.obstacles[3]->volume(), 6 * 0.0625 * std::sin(2 * M_PI / 12) * 2, 1e-12);
  EXPECT_NEAR(o.obstacles[3]->bounds().lo.z(), 4, 1e-12);
  EXPECT_NEAR(o.obstacles[3]->bounds().hi.z(), 6, 1e-12);
}

TEST_F(SceneTest, SeedsOfEveryKind) {
  write("cells/concave.txt", "# a comment\n0 0 0  1 0 0  1 1 0  0 1 0\n0 0 1 1 0 1 1 1 1 0 1 1\n");
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "seeds": [
      {"type": "box", "centre": [1, 2, 3], "size": [0.1, 0.2, 0.3],
       "orientation": {"axis": [0, 0, 1], "degrees": 90}},
      {"type": "box", "name": "tilted", "centre": [0, 0, 0], "size": 0.5,
       "orientation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]]},
      {"type": "rake", "name": "line", "start": [0, 0, 0], "end": [0, 3, 0],
       "sizes": [0.1, 0.2, 0.3, 0.4]},
      {"type": "cell", "file": "cells/concave.txt", "scale": 2, "translate": [1, 0, 0]},
      {"type": "cell", "preset": "concave"},
      {"type": "cell", "corners": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]]}
    ]})");
  ASSERT_EQ(s.seeds.size(), 6u);
  EXPECT_EQ(s.seeds[0].kind, SceneSeed::Kind::box);
  EXPECT_EQ(s.seeds[0].name, "seeds[0]");  // default name: the key
  EXPECT_EQ(s.seeds[0].box.centre, Vec3(1, 2, 3));
  EXPECT_EQ(s.seeds[0].box.size, Vec3(0.1, 0.2, 0.3));
  EXPECT_NEAR((s.seeds[0].box.orientation * Vec3(1, 0, 0) - Vec3(0, 1, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(s.seeds[1].name, "tilted");
  EXPECT_EQ(s.seeds[1].box.size, Vec3::Constant(0.5));
  EXPECT_EQ(s.seeds[1].box.orientation(0, 1), -1);  // given row by row
  EXPECT_EQ(s.seeds[2].kind, SceneSeed::Kind::rake);
  EXPECT_EQ(s.seeds[2].sizes, (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(s.seeds[3].kind, SceneSeed::Kind::cell);
  EXPECT_EQ(s.seeds[3].cell.corners[6], Vec3(3, 2, 2));  // 2 * (1, 1, 1) + (1, 0, 0)
  EXPECT_EQ(s.seeds[4].cell.corners[0], geometry::preset_cell("concave").corners[0]);
  EXPECT_EQ(s.seeds[5].cell.corners[6], Vec3(1, 1, 1));

  const SceneObjects o = build_scene(s);
  // 2 boxes + 4 rake cubes + 3 cells.
  ASSERT_EQ(o.seeds.size(), 9u);
  EXPECT_NEAR(flow::volume(o.seeds[0].cell), 0.1 * 0.2 * 0.3, 1e-15);
  // The box's own x axis (corner 0 -> 1) is turned onto y.
  const Vec3 e = o.seeds[0].cell.corners[1] - o.seeds[0].cell.corners[0];
  EXPECT_NEAR((e - Vec3(0, 0.1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(flow::volume(o.seeds[1].cell), 0.125, 1e-15);
  for (int k = 0; k < 4; ++k) {
    const SceneSeedCell& c = o.seeds[2 + static_cast<std::size_t>(k)];
    EXPECT_EQ(c.name, "line[" + std::to_string(k) + "]");
    EXPECT_EQ(c.key, "seeds[2].sizes[" + std::to_string(k) + "]");
    const double a = 0.1 * (k + 1);
    EXPECT_NEAR(flow::volume(c.cell), a * a * a, 1e-15);
    Vec3 centre = Vec3::Zero();
    for (const Vec3& p : c.cell.corners) centre += p / 8;
    EXPECT_NEAR((centre - Vec3(0, k, 0)).norm(), 0, 1e-15);  // evenly spaced, ends included
  }
  EXPECT_NEAR(flow::volume(o.seeds[6].cell), 8, 1e-12);
}

TEST_F(SceneTest, IntegrationSurfaceLifecycle) {
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "integration": {"method": "euler", "dt": 0.25, "steps": 7},
    "surface": {"depth": 3, "fairing": "umbrella", "iterations_per_level": 4,
                "final_iterations": 5, "lambda": 0.3, "hibernate_face_centres": false,
                "hard_rule": "concave_skeleton", "containment_margin": 0.001},
    "lifecycle": {"erode": {"clearance": 0.01, "max_iterations": 3},
                  "split": false,
                  "break": {"min_size": 0.5, "max_aspect_ratio": 2.5},
                  "max_bubbles": 64}
  })");
  EXPECT_EQ(s.simulation.method, flow::Method::euler);
  EXPECT_EQ(s.simulation.dt, 0.25);
  EXPECT_EQ(s.steps, 7);
  EXPECT_EQ(s.surface.depth, 3);
  EXPECT_EQ(s.surface.fairing, geometry::FairingOperator::umbrella);
  EXPECT_EQ(s.surface.iterations_per_level, 4);
  EXPECT_EQ(s.surface.final_iterations, 5);
  EXPECT_EQ(s.surface.lambda, 0.3);
  EXPECT_FALSE(s.surface.hibernate_face_centres);
  EXPECT_EQ(s.surface.hard_rule, geometry::HardRule::concave_skeleton);
  EXPECT_EQ(s.surface.containment_margin, 0.001);
  EXPECT_TRUE(s.simulation.erode);
  EXPECT_EQ(s.simulation.erode_options.clearance, 0.01);
  EXPECT_EQ(s.simulation.erode_options.max_iterations, 3);
  EXPECT_FALSE(s.simulation.split);
  EXPECT_TRUE(s.simulation.break_enabled);  // an object of options switches it on
  EXPECT_EQ(s.simulation.break_options.min_size, 0.5);
  EXPECT_EQ(s.simulation.break_options.max_aspect_ratio, 2.5);
  EXPECT_EQ(s.simulation.max_bubbles, 64);
  // "adaptive": false asks for uniform depth; true or an object of options for adaptive
  // subdivision, which at depth 0 (no refinement there) is an error naming the key.
  const std::string field = R"({"field": {"type": "analytic", "name": "uniform"}, )";
  EXPECT_FALSE(load(field + R"("surface": {"adaptive": false}})").surface.adaptive.enabled);
  EXPECT_TRUE(load(field + R"("surface": {"adaptive": true}})").surface.adaptive.enabled);
  EXPECT_EQ(load(field + R"("surface": {"adaptive": {"rounds": 2}}})").surface.adaptive.rounds, 2);
  EXPECT_TRUE(load(field + R"("surface": {"depth": 0}})").surface.adaptive.enabled);
  EXPECT_THROW(load(field + R"("surface": {"depth": 0, "adaptive": true}})"), InvalidInput);

  const Scene t = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "surface": {"fairing": "none"},
    "lifecycle": {"erode": false, "split": {"enabled": true, "clearance": 0.5,
                  "min_child_fraction": 0.1}, "break": {"enabled": false, "min_size": 1}}})");
  EXPECT_EQ(t.surface.fairing, geometry::FairingOperator::none);
  EXPECT_FALSE(t.simulation.erode);
  EXPECT_TRUE(t.simulation.split);
  EXPECT_EQ(t.simulation.split_options.clearance, 0.5);
  EXPECT_EQ(t.simulation.split_options.min_child_fraction, 0.1);
  EXPECT_FALSE(t.simulation.break_enabled);
  EXPECT_EQ(t.simulation.break_options.min_size, 1);

  const SceneObjects o = build_scene(s);
  EXPECT_EQ(o.steps, 7);
  EXPECT_EQ(o.simulation.dt, 0.25);
  EXPECT_EQ(o.simulation.max_bubbles, 64);
  EXPECT_EQ(o.surface.depth, 3);
}

TEST_F(SceneTest, ColourAndOutput) {
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "colour": {"scalar": "speed", "map": "coolwarm", "range": [0.5, 2], "checker": true},
    "output": {"formats": ["off", "ply"], "every": 5, "ply_binary": false,
               "traces": {"streamlines": [0, 1, 2, 3], "ribbons": [[0, 1], [2, 1]],
                          "tubes": [4]}}})");
  EXPECT_EQ(s.colour.scalar, ColourScalar::speed);
  EXPECT_EQ(s.colour.map, "coolwarm");
  EXPECT_FALSE(s.colour.auto_range);
  EXPECT_EQ(s.colour.range_min, 0.5);
  EXPECT_EQ(s.colour.range_max, 2);
  EXPECT_TRUE(s.colour.checker);
  EXPECT_TRUE(s.output.ply);
  EXPECT_TRUE(s.output.off);
  EXPECT_FALSE(s.output.vtp);
  EXPECT_EQ(s.output.every, 5);
  EXPECT_FALSE(s.output.ply_binary);
  EXPECT_EQ(s.output.streamlines, (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(s.output.ribbons.size(), 2u);
  EXPECT_EQ(s.output.ribbons[1], (std::array<int, 2>{2, 1}));
  EXPECT_EQ(s.output.tubes, (std::vector<int>{4}));

  const Scene t = load(R"({"field": {"type": "analytic", "name": "uniform"},
    "colour": {"scalar": "volume", "map": "gray", "range": "auto"},
    "output": {"formats": [], "traces": {"streamlines": true}}})");
  EXPECT_EQ(t.colour.scalar, ColourScalar::volume);
  EXPECT_EQ(t.colour.map, "grey");
  EXPECT_TRUE(t.colour.auto_range);
  EXPECT_FALSE(t.output.ply || t.output.off || t.output.vtp);
  EXPECT_EQ(t.output.streamlines.size(), 8u);
}

TEST_F(SceneTest, RelativePathsResolveAgainstTheSceneFile) {
  // The scene lives in sub/; its mesh is one level up and its cell file beside it.
  write_box("up.off", Vec3::Zero(), Vec3::Ones());
  write("sub/cell.txt", "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1");
  const std::string path = write("sub/scene.json", R"({
    "field": {"type": "analytic", "name": "uniform"},
    "obstacles": [{"mesh": "../up.off"}],
    "seeds": [{"type": "cell", "file": "cell.txt", "translate": [5, 0, 0]}]})");
  // Load through a relative path from another working directory: the scene's folder counts,
  // not the process's.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  Scene s;
  try {
    s = load_scene("sub/scene.json");
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
  fs::current_path(cwd);
  EXPECT_EQ(s.obstacles[0].surface.file, fs::absolute(dir_ / "up.off").lexically_normal());
  EXPECT_EQ(s.directory, fs::absolute(dir_ / "sub").lexically_normal());
  EXPECT_EQ(s.seeds[0].cell.corners[0], Vec3(5, 0, 0));
  // And an absolute path is kept as it is.
  const std::string abs = (dir_ / "up.off").string();
  const Scene t = load_scene(write("sub/abs.json", R"({"field": {"type": "analytic",
      "name": "uniform"}, "obstacles": [{"mesh": ")" + abs +
                                                       R"("}]})"));
  EXPECT_EQ(t.obstacles[0].surface.file, fs::path(abs).lexically_normal());
  (void)path;
}

TEST_F(SceneTest, DocumentedExampleLoadsAndBuilds) {
  // The first JSON block of docs/scenes.md.
  std::ifstream in(kSource + "/docs/scenes.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const std::size_t begin = text.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const Scene s = load(text.substr(begin + 8, end - begin - 8));
  EXPECT_EQ(s.field.name, "vortical");
  EXPECT_TRUE(s.simulation.break_enabled);
  EXPECT_EQ(s.output.every, 10);
  const SceneObjects o = build_scene(s);
  EXPECT_EQ(o.obstacles.size(), 1u);
  EXPECT_EQ(o.seeds.size(), 4u);  // a box and a rake of 3
}

TEST_F(SceneTest, MakeSimulationAddsObstaclesAndSeeds) {
  const Scene s = load(R"({"field": {"type": "analytic", "name": "uniform",
      "parameters": {"velocity_x": 2}},
    "obstacles": [{"shape": "box", "centre": [10, 0, 0], "size": 1, "name": "wall"}],
    "seeds": [{"type": "box", "name": "a", "centre": [0, 0, 0], "size": 0.5},
              {"type": "rake", "start": [0, 2, 0], "end": [0, 4, 0], "sizes": [0.1, 0.2]}],
    "integration": {"method": "rk2", "dt": 0.125, "steps": 3}, "threads": 1})");
  const SceneObjects o = build_scene(s);
  const std::unique_ptr<flow::Simulation> sim = make_simulation(o);
  EXPECT_EQ(sim->options().method, flow::Method::rk2);
  EXPECT_EQ(sim->options().dt, 0.125);
  ASSERT_EQ(sim->obstacles().size(), 1u);
  EXPECT_EQ(sim->obstacles()[0]->name(), "wall");
  ASSERT_EQ(sim->bubbles().size(), 3u);
  EXPECT_EQ(sim->bubbles()[0].name, "a");
  EXPECT_EQ(sim->bubbles()[1].name, "seeds[1][0]");
  EXPECT_EQ(sim->bubbles()[2].name, "seeds[1][1]");
  // A uniform flow moves every corner by steps * dt * v, exactly (dyadic numbers).
  sim->run(o.steps);
  for (std::size_t b = 0; b < 3; ++b)
    for (int c = 0; c < 8; ++c)
      EXPECT_EQ(sim->bubbles()[b].cell.corners[static_cast<std::size_t>(c)],
                o.seeds[b].cell.corners[static_cast<std::size_t>(c)] + Vec3(0.75, 0, 0));
}

TEST_F(SceneTest, MakeSimulationNamesTheSeedKey) {
  SceneObjects o = build_scene(load(R"({"field": {"type": "analytic",
      "name": "potential_sphere"}})"));
  o.source = "my.json";
  o.seeds.push_back({"seeds[4]", "inner", flow::seed_box({})});  // a unit cube at the centre
  try {
    make_simulation(o);
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene 'my.json': seeds[4]: seed 'inner'"), std::string::npos) << what;
  }
}

// ---- Real data ---------------------------------------------------------------------------------

TEST_F(SceneTest, BluntFinGridCellSeed) {
  const std::string data = kSource + "/data/real/";
  // The data files by a path relative to the scene, as a bundled scene would give them.
  const std::string rel = fs::relative(data, dir_).string();
  const Scene s = load(R"({"field": {"type": "plot3d", "grid": ")" + rel +
                       R"(/bluntfinxyz.bin", "solution": ")" + rel + R"(/bluntfinq.bin"},
      "seeds": [{"type": "grid_cell", "name": "fin", "i": 20, "j": 10, "k": 8}]})");
  const SceneObjects o = build_scene(s);
  const auto* grid = dynamic_cast<const flow::CurvilinearGridField*>(o.field.get());
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->dims(), (flow::GridDims{40, 32, 32}));
  ASSERT_EQ(o.seeds.size(), 1u);
  EXPECT_EQ(o.seeds[0].name, "fin");
  // The seed's corners are the grid points of cell (20, 10, 8), in some VTK order: every corner
  // is one of the 8 points, each used once, and the cell is positively oriented.
  const StructuredDataset d = read_plot3d(data + "bluntfinxyz.bin");
  const StructuredBlock& b = d.blocks.at(0);
  std::vector<bool> used(8, false);
  for (const Vec3& p : o.seeds[0].cell.corners) {
    int found = -1;
    for (int q = 0; q < 8; ++q)
      if (p == b.point(20 + (q & 1), 10 + ((q >> 1) & 1), 8 + ((q >> 2) & 1))) found = q;
    ASSERT_GE(found, 0) << p.transpose();
    EXPECT_FALSE(used[static_cast<std::size_t>(found)]);
    used[static_cast<std::size_t>(found)] = true;
  }
  EXPECT_GT(flow::volume(o.seeds[0].cell), 0);
}

}  // namespace
}  // namespace bubbles::io
