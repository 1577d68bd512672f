// Tests of io/scene_writer: load -> save -> load gives the same Scene, field by field, for scenes
// that cover every section and every field and seed type (and for the repository's own scenes);
// saving into another directory rewrites relative paths so that they name the same files; a scene
// that would not load is not written; seed_from_cell writes boxes as boxes, other cells exactly.
#include "io/scene_writer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flow/analytic.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

const std::string kSource = BUBBLES_SOURCE_DIR;

void expect_same_surface(const SceneSurface& a, const SceneSurface& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.file, b.file);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.translate, b.translate);
  EXPECT_EQ(a.options.reorient, b.options.reorient);
  EXPECT_EQ(a.options.check_self_intersection, b.options.check_self_intersection);
  if (!a.file.empty()) return;  // the shape is not read for a mesh file
  EXPECT_EQ(a.shape.kind, b.shape.kind);
  EXPECT_EQ(a.shape.centre, b.shape.centre);
  EXPECT_EQ(a.shape.radius, b.shape.radius);
  EXPECT_EQ(a.shape.subdivisions, b.shape.subdivisions);
  EXPECT_EQ(a.shape.size, b.shape.size);
  // Normalised again on load: the same unit vector to rounding.
  EXPECT_LE((a.shape.axis - b.shape.axis).norm(), 1e-15);
  EXPECT_EQ(a.shape.length, b.shape.length);
  EXPECT_EQ(a.shape.segments, b.shape.segments);
}

// Every value of the Scene except where it was read from (source, directory).
void expect_same(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.description, b.description);
  const SceneField &f = a.field, &g = b.field;
  EXPECT_EQ(f.kind, g.kind);
  switch (f.kind) {
    case SceneField::Kind::analytic: {
      EXPECT_EQ(f.name, g.name);
      // The writer fills in the defaults: the effective parameters are the same.
      for (const flow::FieldParameter& d : flow::analytic_field_defaults(f.name)) {
        const auto value = [&](const SceneField& x) {
          const auto it = x.parameters.find(d.name);
          return it == x.parameters.end() ? d.value : it->second;
        };
        EXPECT_EQ(value(f), value(g)) << d.name;
      }
      for (const auto& [name, v] : g.parameters) EXPECT_TRUE(std::isfinite(v)) << name;
      break;
    }
    case SceneField::Kind::vtk:
      EXPECT_EQ(f.file, g.file);
      EXPECT_EQ(f.vectors, g.vectors);
      break;
    case SceneField::Kind::plot3d:
      EXPECT_EQ(f.grid, g.grid);
      EXPECT_EQ(f.solution, g.solution);
      EXPECT_EQ(f.plot3d.byte_order, g.plot3d.byte_order);
      EXPECT_EQ(f.plot3d.precision, g.plot3d.precision);
      EXPECT_EQ(f.plot3d.record_markers, g.plot3d.record_markers);
      EXPECT_EQ(f.plot3d.multi_block, g.plot3d.multi_block);
      EXPECT_EQ(f.plot3d.iblank, g.plot3d.iblank);
      EXPECT_EQ(f.plot3d.bad_density, g.plot3d.bad_density);
      break;
    case SceneField::Kind::panel_flow:
      expect_same_surface(f.body, g.body, "field body");
      EXPECT_EQ(f.body_name, g.body_name);
      EXPECT_EQ(f.free_stream, g.free_stream);
      EXPECT_EQ(f.panel.max_panels, g.panel.max_panels);
      EXPECT_EQ(f.panel.far_field_factor, g.panel.far_field_factor);
      EXPECT_EQ(f.add_as_obstacle, g.add_as_obstacle);
      break;
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].key, b.obstacles[i].key);
    EXPECT_EQ(a.obstacles[i].name, b.obstacles[i].name);
    expect_same_surface(a.obstacles[i].surface, b.obstacles[i].surface, a.obstacles[i].key);
  }
  ASSERT_EQ(a.seeds.size(), b.seeds.size());
  for (std::size_t i = 0; i < a.seeds.size(); ++i) {
    const SceneSeed &s = a.seeds[i], &t = b.seeds[i];
    SCOPED_TRACE(s.key);
    EXPECT_EQ(s.kind, t.kind);
    EXPECT_EQ(s.key, t.key);
    EXPECT_EQ(s.name, t.name);
    switch (s.kind) {
      case SceneSeed::Kind::box:
        EXPECT_EQ(s.box.centre, t.box.centre);
        EXPECT_EQ(s.box.size, t.box.size);
        EXPECT_EQ(s.box.orientation, t.box.orientation);
        break;
      case SceneSeed::Kind::grid_cell:
        EXPECT_EQ(s.index, t.index);
        break;
      case SceneSeed::Kind::rake:
        EXPECT_EQ(s.start, t.start);
        EXPECT_EQ(s.end, t.end);
        EXPECT_EQ(s.sizes, t.sizes);
        EXPECT_EQ(s.rake_count, t.rake_count);
        break;
      case SceneSeed::Kind::cell:
        for (int c = 0; c < 8; ++c) EXPECT_EQ(s.cell.corners[c], t.cell.corners[c]) << c;
        break;
      case SceneSeed::Kind::grid:
        EXPECT_EQ(s.box.centre, t.box.centre);
        EXPECT_EQ(s.box.size, t.box.size);
        EXPECT_EQ(s.box.orientation, t.box.orientation);
        EXPECT_EQ(s.counts, t.counts);
        EXPECT_EQ(s.fill, t.fill);
        break;
      case SceneSeed::Kind::cells:
        EXPECT_EQ(s.file, t.file);
        EXPECT_EQ(s.lines, t.lines);
        ASSERT_EQ(s.cells.size(), t.cells.size());
        for (std::size_t k = 0; k < s.cells.size(); ++k)
          EXPECT_EQ(s.cells[k].corners, t.cells[k].corners) << k;
        break;
    }
  }
  EXPECT_EQ(a.steps, b.steps);
  const flow::SimulationOptions &p = a.simulation, &q = b.simulation;
  EXPECT_EQ(p.method, q.method);
  EXPECT_EQ(p.dt, q.dt);
  EXPECT_EQ(p.erode, q.erode);
  EXPECT_EQ(p.erode_options.clearance, q.erode_options.clearance);
  EXPECT_EQ(p.erode_options.max_iterations, q.erode_options.max_iterations);
  EXPECT_EQ(p.split, q.split);
  EXPECT_EQ(p.split_options.clearance, q.split_options.clearance);
  EXPECT_EQ(p.split_options.min_child_fraction, q.split_options.min_child_fraction);
  EXPECT_EQ(p.break_enabled, q.break_enabled);
  EXPECT_EQ(p.break_options.min_size, q.break_options.min_size);
  EXPECT_EQ(p.break_options.max_aspect_ratio, q.break_options.max_aspect_ratio);
  EXPECT_EQ(p.max_bubbles, q.max_bubbles);
  EXPECT_EQ(p.threads, q.threads);
  const geometry::SurfaceOptions &u = a.surface, &w = b.surface;
  EXPECT_EQ(u.depth, w.depth);
  EXPECT_EQ(u.fairing, w.fairing);
  EXPECT_EQ(u.iterations_per_level, w.iterations_per_level);
  EXPECT_EQ(u.final_iterations, w.final_iterations);
  EXPECT_EQ(u.lambda, w.lambda);
  EXPECT_EQ(u.hibernate_face_centres, w.hibernate_face_centres);
  EXPECT_EQ(u.hard_rule, w.hard_rule);
  EXPECT_EQ(u.containment_margin, w.containment_margin);
  EXPECT_EQ(a.colour.scalar, b.colour.scalar);
  EXPECT_EQ(a.colour.map, b.colour.map);
  EXPECT_EQ(a.colour.auto_range, b.colour.auto_range);
  EXPECT_EQ(a.colour.range_min, b.colour.range_min);
  EXPECT_EQ(a.colour.range_max, b.colour.range_max);
  EXPECT_EQ(a.colour.checker, b.colour.checker);
  EXPECT_EQ(a.output.ply, b.output.ply);
  EXPECT_EQ(a.output.off, b.output.off);
  EXPECT_EQ(a.output.vtp, b.output.vtp);
  EXPECT_EQ(a.output.ply_binary, b.output.ply_binary);
  EXPECT_EQ(a.output.every, b.output.every);
  EXPECT_EQ(a.output.streamlines, b.output.streamlines);
  EXPECT_EQ(a.output.ribbons, b.output.ribbons);
  EXPECT_EQ(a.output.tubes, b.output.tubes);
  EXPECT_EQ(a.output.spline_reference, b.output.spline_reference);
}

class SceneWriterTest : public bubbles::testing::TempDirTest {
 protected:
  // load -> save (to `saved`) -> load, compared; also the second save is the same text.
  void round_trip(const std::string& text, const std::string& saved = "saved/scene.json") {
    const Scene a = load_scene(write("scene.json", text));
    const fs::path out = dir_ / saved;
    fs::create_directories(out.parent_path());
    save_scene(a, out);
    const Scene b = load_scene(out);
    expect_same(a, b);
    EXPECT_EQ(to_json(a, out.parent_path()), to_json(b, out.parent_path()));
  }
};

TEST_F(SceneWriterTest, EverySectionWithAnalyticFieldShapesAndEverySeedType) {
  write("cells/c.txt", "# a cell\n0 0 0  1 0 0  1 1 0  0 1 0  0 0 1  1 0 1  0.8 0.8 0.8  0 1 1\n");
  write("meshes/box.off", "not read at load");
  round_trip(R"({
    "description": "all \"sections\", with a \\ and a \u00e9",
    "field": {"type": "analytic", "name": "rankine", "parameters": {"core_radius": 0.5}},
    "obstacles": [
      {"shape": "sphere", "name": "ball", "centre": [0, 0, 3], "radius": 0.5, "subdivisions": 2},
      {"shape": "box", "centre": [1, 2, 3], "size": [0.1, 0.2, 0.3]},
      {"shape": "cylinder", "centre": [0, 1, 0], "radius": 0.25, "axis": [1, 2, 3],
       "length": 2, "segments": 12},
      {"mesh": "meshes/box.off", "scale": 0.1, "translate": [0.5, -0.25, 1e-3],
       "reorient": true, "check_self_intersection": false}
    ],
    "seeds": [
      {"type": "box", "name": "main", "centre": [1.5, 0, 0], "size": [0.4, 0.4, 0.2],
       "orientation": {"axis": [0, 1, 1], "degrees": 30}},
      {"type": "box", "centre": [0.1, 0.2, 0.3], "size": 0.3},
      {"type": "grid_cell", "i": 3, "j": 4, "k": 5},
      {"type": "rake", "name": "line", "start": [-2, 0, 0], "end": [-1, 0, 0.1],
       "sizes": [0.1, 0.2, 0.3]},
      {"type": "cell", "name": "inline", "corners": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],
                                                     [0,0,1],[1,0,1],[1,1,1],[0,1,1.5]]},
      {"type": "cell", "file": "cells/c.txt", "scale": 0.3, "translate": [1, 1, 1]},
      {"type": "cell", "preset": "random", "random_seed": 7}
    ],
    "integration": {"method": "rk2", "dt": 0.015, "steps": 37},
    "surface": {"depth": 3, "fairing": "umbrella", "iterations_per_level": 4,
                "final_iterations": 2, "lambda": 0.3, "hibernate_face_centres": false,
                "hard_rule": "concave_skeleton", "containment_margin": 1e-5},
    "lifecycle": {"erode": {"clearance": 0.002, "max_iterations": 3},
                  "split": {"enabled": false, "clearance": 0.03, "min_child_fraction": 0.05},
                  "break": {"min_size": 0.3, "max_aspect_ratio": 4.5}, "max_bubbles": 2000},
    "colour": {"scalar": "speed", "map": "gray", "range": [0.1, 0.7], "checker": true},
    "output": {"formats": ["off", "vtp"], "every": 10, "ply_binary": false,
               "traces": {"streamlines": [0, 3, 7], "ribbons": [[0, 1], [2, 6]], "tubes": [4, 0]},
               "spline_reference": true},
    "threads": 3
  })");
}

TEST_F(SceneWriterTest, GridRakeCountAndCellsSeeds) {
  write("cells/many.txt",
        "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n# gap\n"
        "2 0 0 3 0 0 3 1 0 2 1 0 2 0 1 3 0 1 3 1 1 2 1 1.25\n");
  round_trip(R"({"field": {"type": "analytic", "name": "uniform"}, "seeds": [
      {"type": "grid", "name": "g", "box": {"centre": [1, 2, 3], "size": [1, 2, 0.3],
       "orientation": {"axis": [1, 1, 0], "degrees": 20}}, "counts": [3, 1, 2], "fill": 0.7},
      {"type": "grid", "box": {"centre": [0, 0, 0], "size": 1}, "counts": 4},
      {"type": "rake", "name": "r", "start": [0, 0, 0], "end": [0, 1, 0.1], "count": 5,
       "size": 0.05},
      {"type": "cells", "name": "c", "file": "cells/many.txt"}]})");
  const Scene a = load_scene(dir_ / "saved/scene.json");
  ASSERT_EQ(a.seeds.size(), 4u);
  EXPECT_EQ(a.seeds[0].counts, (std::array<int, 3>{3, 1, 2}));
  EXPECT_EQ(a.seeds[2].sizes.size(), 5u);
  EXPECT_TRUE(a.seeds[2].rake_count);
  EXPECT_EQ(a.seeds[3].cells.size(), 2u);
  // The saved file names the cells file relative to itself and keeps the rake's count form.
  const std::string text = to_json(a, dir_ / "saved");
  EXPECT_NE(text.find(R"("file": "../cells/many.txt")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("count": 5)"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("counts": [3, 1, 2])"), std::string::npos) << text;
}

TEST_F(SceneWriterTest, DefaultsOnlyAndTheOtherSwitches) {
  round_trip(R"({"field": {"type": "analytic", "name": "uniform"}})");
  round_trip(R"({"field": {"type": "analytic", "name": "vortical"},
    "integration": {"method": "euler"}, "surface": {"fairing": "none", "hard_rule": "none"},
    "lifecycle": {"erode": false, "split": true, "break": true},
    "colour": {"scalar": "volume", "map": "coolwarm", "range": "auto"},
    "output": {"formats": [], "traces": {"streamlines": true}}})");
}

TEST_F(SceneWriterTest, VtkPlot3dAndPanelFlowFields) {
  write("data/v.vtk", "x");
  write("data/g.xyz", "x");
  write("data/q.q", "x");
  write("meshes/wing.stl", "x");
  round_trip(R"({"field": {"type": "vtk", "file": "data/v.vtk", "vectors": "velocity"}})");
  round_trip(R"({"field": {"type": "vtk", "file": "data/v.vtk"}})");
  round_trip(R"({"field": {"type": "plot3d", "grid": "data/g.xyz", "solution": "data/q.q",
      "byte_order": "little", "precision": "float64", "record_markers": true,
      "multi_block": false, "iblank": "auto", "bad_density": "blank"}})");
  round_trip(R"({"field": {"type": "plot3d", "grid": "data/g.xyz", "solution": "data/q.q"}})");
  round_trip(R"({"field": {"type": "panel_flow", "mesh": "meshes/wing.stl", "scale": 2,
      "translate": [0, 0, 1], "free_stream": [0, 1, 0], "max_panels": 300,
      "far_field_factor": "infinity", "add_as_obstacle": false}})");
  round_trip(R"({"field": {"type": "panel_flow", "shape": "cylinder", "name": "post",
      "centre": [0, 0, 0], "radius": 0.2, "length": 1, "far_field_factor": 6}})");
}

TEST_F(SceneWriterTest, TheRepositoryScenesRoundTrip) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/data/scenes")) {
    if (e.path().extension() != ".json") continue;
    Scene a;
    try {
      a = load_scene(e.path());
    } catch (const IoError&) {
      continue;  // its data files are not in this checkout
    }
    SCOPED_TRACE(e.path().string());
    const fs::path out = dir_ / e.path().filename();
    save_scene(a, out);
    expect_same(a, load_scene(out));
    ++n;
  }
  EXPECT_GT(n, 0);
}

TEST_F(SceneWriterTest, RelativePathsAreRewrittenForTheNewDirectory) {
  write("data/v.vtk", "x");
  write("meshes/m.off", "x");
  write("a/more/field.vtk", "x");
  const std::string text = R"({"field": {"type": "vtk", "file": "../data/v.vtk"},
      "obstacles": [{"mesh": "../meshes/m.off"}, {"mesh": "more/../more/field.vtk"}]})";
  const Scene a = load_scene(write("a/scene.json", text));
  const fs::path root = fs::absolute(dir_).lexically_normal();
  ASSERT_EQ(a.field.file, root / "data/v.vtk");

  for (const char* where : {"a/copy.json", "b/c/d/copy.json", "copy.json"}) {
    SCOPED_TRACE(where);
    const fs::path out = dir_ / where;
    fs::create_directories(out.parent_path());
    save_scene(a, out);
    const Scene b = load_scene(out);
    EXPECT_EQ(b.field.file, root / "data/v.vtk");
    ASSERT_EQ(b.obstacles.size(), 2u);
    EXPECT_EQ(b.obstacles[0].surface.file, root / "meshes/m.off");
    EXPECT_EQ(b.obstacles[1].surface.file, root / "a/more/field.vtk");
    EXPECT_EQ(b.obstacles[1].name, "field");
  }
  // The text names them relative to the file (they share the test's directory).
  const std::string saved = to_json(a, root / "b/c/d");
  EXPECT_NE(saved.find("\"../../../data/v.vtk\""), std::string::npos) << saved;
  EXPECT_NE(saved.find("\"../../../a/more/field.vtk\""), std::string::npos) << saved;
  // Without a directory, and from a folder that shares only the root, they are absolute.
  EXPECT_NE(to_json(a).find("\"" + (root / "data/v.vtk").generic_string() + "\""),
            std::string::npos);
  const fs::path elsewhere = fs::path("/") / (std::next(root.begin())->string() + "-other") / "y";
  EXPECT_NE(to_json(a, elsewhere).find("\"" + (root / "data/v.vtk").generic_string() + "\""),
            std::string::npos);
}

TEST_F(SceneWriterTest, ASceneThatWouldNotLoadIsNotWritten) {
  Scene s =
      load_scene(write("scene.json", R"({"field": {"type": "analytic", "name": "uniform"}})"));
  s.simulation.dt = -0.5;  // e.g. typed into the viewer
  const fs::path out = dir_ / "bad.json";
  try {
    save_scene(s, out);
    ADD_FAILURE() << "saved a negative dt";
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene '" + out.string() + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("integration.dt"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries(), (std::set<std::string>{"scene.json"}));  // no temporary left
  EXPECT_THROW(save_scene(load_scene(dir_ / "scene.json"), dir_ / "no/such/dir/x.json"), IoError);
}

TEST(SceneWriter, SeedFromCellKeepsBoxesAsBoxesAndOtherCellsExactly) {
  // A rotated box, moved (as the viewer's "centre" edit does): still a box, same corners.
  flow::BoxSeed box;
  box.centre = Vec3(0.3, -1.2, 2.5);
  box.size = Vec3(0.4, 0.1, 0.25);
  box.orientation = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  geometry::HexCell cell = flow::seed_box(box);
  for (Vec3& p : cell.corners) p += Vec3(0.125, 0.5, -1);
  const SceneSeed s = seed_from_cell("moved", cell);
  EXPECT_EQ(s.name, "moved");
  ASSERT_EQ(s.kind, SceneSeed::Kind::box);
  EXPECT_NEAR((s.box.size - box.size).norm(), 0, 1e-15);
  EXPECT_NEAR((s.box.centre - (box.centre + Vec3(0.125, 0.5, -1))).norm(), 0, 1e-15);
  const geometry::HexCell rebuilt = flow::seed_box(s.box);
  for (int c = 0; c < 8; ++c) EXPECT_LE((rebuilt.corners[c] - cell.corners[c]).norm(), 1e-15);

  // Axis-aligned: the identity exactly, so the file has no rounding noise.
  flow::BoxSeed aligned;
  aligned.centre = Vec3(1, 2, 3);
  aligned.size = Vec3(0.5, 0.25, 2);
  const SceneSeed t = seed_from_cell("a", flow::seed_box(aligned));
  ASSERT_EQ(t.kind, SceneSeed::Kind::box);
  EXPECT_EQ(t.box.orientation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(t.box.centre, aligned.centre);
  EXPECT_EQ(t.box.size, aligned.size);

  // Scaled along world axes after a rotation: no longer a box, so the 8 corners as they are.
  geometry::HexCell sheared = flow::seed_box(box);
  for (Vec3& p : sheared.corners) p.x() *= 2;
  const SceneSeed u = seed_from_cell("sheared", sheared);
  ASSERT_EQ(u.kind, SceneSeed::Kind::cell);
  for (int c = 0; c < 8; ++c) EXPECT_EQ(u.cell.corners[c], sheared.corners[c]);
  const SceneSeed v = seed_from_cell("concave", geometry::preset_cell("concave"));
  EXPECT_EQ(v.kind, SceneSeed::Kind::cell);
}

TEST_F(SceneWriterTest, EditedSeedsAreSavedAndLoadBack) {
  Scene s = load_scene(write("scene.json", R"({"field": {"type": "analytic", "name": "uniform"},
      "seeds": [{"type": "box", "name": "b", "centre": [0, 0, 0], "size": 0.5}]})"));
  geometry::HexCell moved = flow::seed_box(s.seeds[0].box);
  for (Vec3& p : moved.corners) p += Vec3(0.25, 0, 0);
  s.seeds[0] = seed_from_cell("b", moved);
  geometry::HexCell odd = geometry::preset_cell("concave");
  s.seeds.push_back(seed_from_cell("odd", odd));
  save_scene(s, dir_ / "edited.json");
  const Scene b = load_scene(dir_ / "edited.json");
  ASSERT_EQ(b.seeds.size(), 2u);
  EXPECT_EQ(b.seeds[0].kind, SceneSeed::Kind::box);
  EXPECT_EQ(b.seeds[0].box.centre, Vec3(0.25, 0, 0));
  EXPECT_EQ(b.seeds[1].kind, SceneSeed::Kind::cell);
  EXPECT_EQ(b.seeds[1].key, "seeds[1]");
  EXPECT_EQ(b.seeds[1].name, "odd");
  for (int c = 0; c < 8; ++c) EXPECT_EQ(b.seeds[1].cell.corners[c], odd.corners[c]);
}

}  // namespace
}  // namespace bubbles::io
