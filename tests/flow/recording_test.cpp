// flow::Recording: every step's live bubbles stored once and read back as they were; histories
// derived from it agree with a twin simulation stepped alongside; renumbering; scene objects.
#include "flow/recording.h"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <memory>

#include "flow/analytic.h"
#include "flow/scene_objects.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"
#include "geometry/obstacle_shapes.h"

namespace bubbles::flow {
namespace {

HexCell box(const Vec3& centre, double size) {
  BoxSeed b;
  b.centre = centre;
  b.size = Vec3::Constant(size);
  return seed_box(b);
}

// Erosion and splits at a sphere in potential flow: bubbles are born and end during the run.
SceneObjects sphere_scene() {
  SceneObjects s;
  s.field = std::shared_ptr<const VectorField>(
      make_analytic_field("potential_sphere", {{"radius", 1.0}}));
  geometry::ShapeMesh m = geometry::icosphere(Vec3::Zero(), 1.0, 3);
  s.obstacles.push_back(std::make_shared<const geometry::Obstacle>("sphere", std::move(m.positions),
                                                                   std::move(m.triangles)));
  s.simulation.dt = 0.05;
  int k = 0;
  for (double y : {-0.6, 0.0, 0.45})
    for (double z : {-0.3, 0.2}) {
      const std::string name = "s" + std::to_string(k++);
      s.seeds.push_back({"seeds[" + std::to_string(k - 1) + "]", name, box(Vec3(-3, y, z), 0.5)});
    }
  return s;
}

TEST(Recording, EveryStepReadsBackAsTheSimulationWasThen) {
  const SceneObjects scene = sphere_scene();
  std::unique_ptr<Simulation> sim = make_simulation(scene);
  std::unique_ptr<Simulation> twin = make_simulation(scene);
  Recording rec;
  rec.record(*sim);
  // What the twin looked like at every step, kept by hand as the oracle.
  std::vector<std::map<std::int64_t, Bubble>> seen(1);
  for (const std::int64_t id : twin->alive()) seen[0][id] = twin->bubbles()[id];
  const int steps = 120;
  for (int k = 1; k <= steps; ++k) {
    sim->step();
    rec.record(*sim);
    twin->step();
    seen.emplace_back();
    for (const std::int64_t id : twin->alive()) seen[k][id] = twin->bubbles()[id];
  }
  int splits = 0;
  for (const Event& e : sim->events()) splits += e.kind == EventKind::split;
  ASSERT_GT(splits, 0) << "the scene must make bubbles be born and end";
  ASSERT_EQ(rec.size(), steps + 1);
  std::size_t total = 0;
  for (int k = 0; k <= steps; ++k) {
    const RecordedStep at = rec.step(k);
    EXPECT_EQ(rec.step_index(k), k);
    EXPECT_DOUBLE_EQ(rec.time(k), k * 0.05);
    ASSERT_EQ(at.size(), seen[k].size()) << "step " << k;
    total += at.size();
    auto it = seen[k].begin();
    for (std::size_t i = 0; i < at.size(); ++i, ++it) {
      const RecordedBubble& r = at[i];
      const Bubble& b = it->second;
      EXPECT_EQ(r.id, b.id);
      if (i > 0) {
        EXPECT_LT(at[i - 1].id, r.id);
      }
      EXPECT_EQ(r.parent, b.parent);
      EXPECT_EQ(r.birth_step, b.birth_step);
      EXPECT_EQ(r.erosions, b.erosions);
      EXPECT_EQ(r.cell.corners, b.cell.corners) << "step " << k << " bubble " << r.id;
      EXPECT_EQ(r.volume, b.volume);
      EXPECT_EQ(r.relative_volume(), b.relative_volume());
      // Bitwise (a corner in invalid data has speed NaN).
      EXPECT_EQ(std::memcmp(r.corner_speed.data(), b.corner_speed.data(), sizeof(r.corner_speed)),
                0);
      EXPECT_EQ(rec.find(k, r.id), &r);
    }
  }
  EXPECT_EQ(rec.bubble_count(), total);  // stored once: one entry per live bubble per step
  EXPECT_EQ(rec.find(0, 1000000), nullptr);

  // A bubble's history is its recorded steps, birth to end, in order.
  for (const Bubble& b : sim->bubbles()) {
    const BubbleHistory h = rec.history(b.id);
    const int end = b.alive() ? steps : b.end_step - 1;
    ASSERT_EQ(static_cast<int>(h.corners_per_step.size()), end - b.birth_step + 1) << b.id;
    for (int k = b.birth_step, i = 0; k <= end; ++k, ++i) {
      EXPECT_EQ(h.corners_per_step[i], seen[k].at(b.id).cell.corners);
      EXPECT_DOUBLE_EQ(h.time[i], k * 0.05);
      EXPECT_EQ(h.relative_volume[i], seen[k].at(b.id).relative_volume());
    }
    const BubbleHistory cut = rec.history(b.id, b.birth_step);
    EXPECT_EQ(cut.corners_per_step.size(), 1u);
  }
}

TEST(Recording, ErodedBubblesCountTheirErosions) {
  // Uniform flow through the sphere without split: bubbles that graze it erode.
  SceneObjects scene = sphere_scene();
  scene.field = std::shared_ptr<const VectorField>(make_analytic_field("uniform", {}));
  scene.simulation.split = false;
  scene.seeds.clear();
  for (double y : {-1.05, 0.95})
    for (double z : {-0.2, 0.25}) scene.seeds.push_back({"", "s", box(Vec3(-3, y, z), 0.5)});
  std::unique_ptr<Simulation> sim = make_simulation(scene);
  Recording rec;
  rec.record(*sim);
  for (int k = 0; k < 140; ++k) {
    sim->step();
    rec.record(*sim);
  }
  std::map<std::int64_t, int> erodes;
  for (const Event& e : sim->events()) erodes[e.bubble] += e.kind == EventKind::erode;
  int eroded = 0;
  for (const Bubble& b : sim->bubbles()) {
    EXPECT_EQ(b.erosions, erodes[b.id]) << b.id;
    eroded += b.erosions > 0;
  }
  EXPECT_GT(eroded, 0);
  // Per step: the count never falls, and at the last step it is the bubble's total.
  for (int k = 1; k < rec.size(); ++k) {
    for (const RecordedBubble& r : rec.step(k)) {
      if (const RecordedBubble* before = rec.find(k - 1, r.id)) {
        EXPECT_GE(r.erosions, before->erosions);
      }
    }
  }
  for (const RecordedBubble& r : rec.step(rec.size() - 1))
    EXPECT_EQ(r.erosions, sim->bubbles()[r.id].erosions);
}

TEST(Recording, RenumberMapsIdsAndParentsAndKeepsEachStepSorted) {
  const SceneObjects scene = sphere_scene();
  std::unique_ptr<Simulation> sim = make_simulation(scene);
  Recording rec;
  rec.record(*sim);
  for (int k = 0; k < 100; ++k) {
    sim->step();
    rec.record(*sim);
  }
  const std::int64_t n = static_cast<std::int64_t>(sim->bubbles().size());
  std::vector<std::int64_t> reversed(n);
  for (std::int64_t i = 0; i < n; ++i) reversed[i] = 10 * (n - 1 - i);
  Recording mapped = rec;
  mapped.renumber(reversed);
  for (int k = 0; k < rec.size(); ++k) {
    const RecordedStep a = rec.step(k), b = mapped.step(k);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (i > 0) {
        EXPECT_LT(b[i - 1].id, b[i].id);
      }
      const RecordedBubble& same = a[a.size() - 1 - i];  // the order reverses
      EXPECT_EQ(b[i].id, reversed[same.id]);
      EXPECT_EQ(b[i].parent, same.parent < 0 ? -1 : reversed[same.parent]);
      EXPECT_EQ(b[i].cell.corners, same.cell.corners);
    }
  }
  // A map that misses an id changes nothing and says which id.
  Recording kept = rec;
  std::vector<std::int64_t> short_map(reversed.begin(), reversed.end() - 1);
  EXPECT_THROW(kept.renumber(short_map), InvalidInput);
  EXPECT_EQ(kept.step(rec.size() - 1)[0].id, rec.step(rec.size() - 1)[0].id);
}

TEST(Recording, RejectsAStepRecordedTwiceAndAStepOutOfRange) {
  const SceneObjects scene = sphere_scene();
  std::unique_ptr<Simulation> sim = make_simulation(scene);
  Recording rec;
  rec.record(*sim);
  EXPECT_THROW(rec.record(*sim), InvalidInput);
  EXPECT_THROW(rec.step(1), InvalidInput);
  EXPECT_THROW(rec.step(-1), InvalidInput);
  EXPECT_TRUE(rec.history(12345).corners_per_step.empty());
}

TEST(SceneObjects, MakeSimulationAddsTheSeedsInOrderAndNamesTheBadOne) {
  SceneObjects scene = sphere_scene();
  std::unique_ptr<Simulation> sim = make_simulation(scene);
  ASSERT_EQ(sim->bubbles().size(), scene.seeds.size());
  for (std::size_t i = 0; i < scene.seeds.size(); ++i) {
    EXPECT_EQ(sim->bubbles()[i].name, scene.seeds[i].name);
    EXPECT_EQ(sim->bubbles()[i].cell.corners, scene.seeds[i].cell.corners);
  }
  EXPECT_EQ(sim->obstacles().size(), 1u);

  scene.source = "flow.json";
  scene.seeds[3].cell = box(Vec3::Zero(), 0.5);  // inside the sphere
  try {
    make_simulation(scene);
    FAIL() << "a seed inside the obstacle was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scene 'flow.json': seeds[3]: ", 0), 0u) << e.what();
  }
  scene.simulation.dt = -1;
  try {
    make_simulation(scene);
    FAIL() << "dt -1 was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scene 'flow.json': options: ", 0), 0u) << e.what();
  }
  scene.field = nullptr;
  EXPECT_THROW(make_simulation(scene), InvalidInput);
}

}  // namespace
}  // namespace bubbles::flow
