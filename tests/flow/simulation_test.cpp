// The population and its life cycle (flow/simulation.h), checked against exact properties:
// bitwise determinism across thread counts, volume conservation in divergence-free flow, no
// corner ever inside an obstacle (exact CGAL test), split children clear of the obstacle, breaks
// exactly at the thresholds with volume-exact halves, retirement at an open boundary.
#include "flow/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/recording.h"
#include "flow/scalars.h"
#include "flow/seeds.h"
#include "geometry/exceptions.h"
#include "geometry/obstacle_shapes.h"

namespace bubbles::flow {
namespace {

std::shared_ptr<const VectorField> analytic(const std::string& name,
                                            const std::map<std::string, double>& p = {}) {
  return std::shared_ptr<const VectorField>(make_analytic_field(name, p));
}

HexCell box(const Vec3& centre, double size) {
  BoxSeed b;
  b.centre = centre;
  b.size = Vec3::Constant(size);
  return seed_box(b);
}

std::shared_ptr<const geometry::Obstacle> sphere_obstacle(const Vec3& c, double r, int sub = 3) {
  geometry::ShapeMesh m = geometry::icosphere(c, r, sub);
  return std::make_shared<const geometry::Obstacle>("sphere", std::move(m.positions),
                                                    std::move(m.triangles));
}

int count(const Simulation& sim, EventKind k) {
  int n = 0;
  for (const Event& e : sim.events()) n += e.kind == k ? 1 : 0;
  return n;
}

// `steps` steps of `sim`, each recorded (the seeds first).
Recording run_recorded(Simulation& sim, int steps) {
  Recording r;
  r.record(sim);
  for (int k = 0; k < steps; ++k) {
    sim.step();
    r.record(sim);
  }
  return r;
}

// A scene with everything happening: erosion and split at a sphere in potential flow.
Simulation sphere_scene(int threads, bool split) {
  SimulationOptions o;
  o.dt = 0.05;
  o.threads = threads;
  o.split = split;
  Simulation sim(analytic("potential_sphere", {{"radius", 1.0}}), o);
  sim.add_obstacle(sphere_obstacle(Vec3::Zero(), 1.0));
  int k = 0;
  for (double y : {-0.6, 0.0, 0.45})
    for (double z : {-0.3, 0.2}) sim.add_seed(box(Vec3(-3, y, z), 0.5), "s" + std::to_string(k++));
  return sim;
}

TEST(Simulation, ResultsAreBitIdenticalForAnyThreadCount) {
  Simulation a = sphere_scene(1, true);
  Simulation b = sphere_scene(2, true);
  Simulation c = sphere_scene(3, true);
  for (int s = 0; s < 120; ++s) {
    a.step();
    b.step();
    c.step();
  }
  ASSERT_GT(count(a, EventKind::erode) + count(a, EventKind::split), 0);
  for (const Simulation* o : {&b, &c}) {
    ASSERT_EQ(a.bubbles().size(), o->bubbles().size());
    ASSERT_EQ(a.events().size(), o->events().size());
    for (std::size_t i = 0; i < a.bubbles().size(); ++i) {
      const Bubble& x = a.bubbles()[i];
      const Bubble& y = o->bubbles()[i];
      EXPECT_EQ(x.parent, y.parent);
      EXPECT_EQ(x.end_step, y.end_step);
      for (int k = 0; k < 8; ++k) EXPECT_EQ(x.cell.corners[k], y.cell.corners[k]);
      EXPECT_EQ(x.volume, y.volume);
    }
    for (std::size_t i = 0; i < a.events().size(); ++i) {
      EXPECT_EQ(a.events()[i].kind, o->events()[i].kind);
      EXPECT_EQ(a.events()[i].bubble, o->events()[i].bubble);
      EXPECT_EQ(a.events()[i].place, o->events()[i].place);
    }
  }
}

TEST(Simulation, NoCornerIsEverInsideTheSphereAndTheBubblesPassIt) {
  // A uniform stream that knows nothing of the sphere: only the life cycle keeps the corners
  // out (potential flow would carry them around it by itself). Off-axis seeds overlap the
  // sphere's silhouette by 0.15 to 0.35 of their size.
  for (const bool split : {false, true}) {
    SimulationOptions o;
    o.dt = 0.05;
    o.split = split;
    Simulation sim(analytic("uniform"), o);
    sim.add_obstacle(sphere_obstacle(Vec3::Zero(), 1.0));
    const auto& obstacle = *sim.obstacles()[0];
    int k = 0;
    for (double y : {-1.05, 0.95})
      for (double z : {-0.2, 0.25})
        sim.add_seed(box(Vec3(-3, y, z), 0.5), "s" + std::to_string(k++));
    for (int s = 0; s < 140; ++s) {
      sim.step();
      for (const std::int64_t id : sim.alive())
        for (const Vec3& p : sim.bubbles()[id].cell.corners)
          ASSERT_FALSE(obstacle.inside(p)) << "step " << s << " bubble " << id;
    }
    EXPECT_GT(count(sim, split ? EventKind::split : EventKind::erode), 0) << "split " << split;
    if (!split) {
      EXPECT_EQ(count(sim, EventKind::split), 0);
    }
    // 140 steps of 0.05 at speed 1 carry a free bubble from x = -3 to x = 4: every survivor has
    // slid past the sphere, and some survive.
    ASSERT_FALSE(sim.alive().empty()) << "split " << split;
    for (const std::int64_t id : sim.alive()) {
      Vec3 c = Vec3::Zero();
      for (const Vec3& p : sim.bubbles()[id].cell.corners) c += p / 8;
      EXPECT_GT(c.x(), 1.0) << "bubble " << id << " did not pass the sphere";
    }
  }
}

TEST(Simulation, PotentialFlowCarriesBubblesAroundTheSphere) {
  // Bubbles squashed at the stagnation point split repeatedly and a few small pieces end there
  // (measured: 6 pieces, 120 splits); 30% of the seeded volume goes round (docs/lifecycle.md).
  Simulation sim = sphere_scene(0, true);
  const double v0 = sim.total_volume();
  sim.run(160);
  EXPECT_GT(count(sim, EventKind::split), 6);
  EXPECT_LT(count(sim, EventKind::extinguish), 20);
  EXPECT_GT(sim.total_volume(), 0.25 * v0);  // measured 0.30: splits and trims cost volume
  for (const std::int64_t id : sim.alive())
    for (const Vec3& p : sim.bubbles()[id].cell.corners) EXPECT_GT(p.norm(), 1.0);
}

TEST(Simulation, SplitChildrenClearTheObstacleAndLineageIsConsistent) {
  Simulation sim = sphere_scene(0, true);
  const Recording rec = run_recorded(sim, 120);
  const auto& obstacle = *sim.obstacles()[0];
  int splits = 0;
  for (const Event& e : sim.events()) {
    if (e.kind != EventKind::split && e.kind != EventKind::break_) continue;
    ++splits;
    const Bubble& parent = sim.bubbles()[e.bubble];
    EXPECT_EQ(parent.end_step, e.step);
    EXPECT_EQ(parent.end_reason, EndReason::split);
    for (const std::int64_t c : e.children) {
      if (c < 0) continue;
      const Bubble& child = sim.bubbles()[c];
      EXPECT_EQ(child.parent, e.bubble);
      EXPECT_EQ(child.birth_step, e.step);
      // The child's first recorded cell is the split's output: clear of the obstacle.
      const BubbleHistory h = rec.history(c);
      ASSERT_FALSE(h.corners_per_step.empty());
      EXPECT_FALSE(obstacle.intersects_hex(h.corners_per_step[0])) << "child " << c;
    }
  }
  EXPECT_GT(splits, 0);
}

TEST(Simulation, DivergenceFreeFlowConservesVolume) {
  // Rigid rotation is linear: the advected corners are the exact flow map up to RK4's error, so
  // the volume is kept to that error. ABC is not: the straight-edged cell of the advected corners
  // departs from the true material volume by O(size^2) (tests/flow/integrate_test.cpp states
  // 2.5 size^2 at t = 2).
  SimulationOptions o;
  o.dt = 0.01;
  Simulation rot(analytic("rotation"), o);
  rot.add_seed(box(Vec3(0.7, 0.2, 0.1), 0.3), "r");
  const double r0 = rot.total_volume();
  rot.run(628);  // one turn
  EXPECT_NEAR(rot.total_volume() / r0, 1.0, 1e-9);

  Simulation abc(analytic("abc"), o);
  abc.add_seed(box(Vec3(0.5, 1, -0.5), 0.05), "a");
  abc.add_seed(box(Vec3(1.3, -0.4, 0.7), 0.05), "b");
  abc.run(200);
  ASSERT_EQ(abc.alive().size(), 2u);
  for (const std::int64_t id : abc.alive())
    EXPECT_NEAR(abc.bubbles()[id].relative_volume(), 1.0, 2.5 * 0.05 * 0.05);
}

TEST(Simulation, BreaksExactlyWhenTheThresholdsAreCrossedAndHalvesSumToTheParent) {
  SimulationOptions o;
  o.dt = 0.05;
  o.break_enabled = true;
  o.break_options.max_aspect_ratio = 3;
  o.break_options.min_size = 0.3;
  Simulation sim(analytic("vortical", {{"stretch", 0.6}, {"shear", 0.3}}), o);
  sim.add_seed(box(Vec3(1.0, 0, 0), 0.25), "v");
  const Recording rec = run_recorded(sim, 80);  // the chain doubles every ~10 steps from ~40
  ASSERT_GT(count(sim, EventKind::break_), 0);
  for (const Event& e : sim.events()) {
    if (e.kind != EventKind::break_) continue;
    const Bubble& p = sim.bubbles()[e.bubble];
    // The parent's cell at the break is the one that crossed both thresholds...
    EXPECT_TRUE(should_break(p.cell, o.break_options));
    // ... and one step earlier it had not (else it would have broken then).
    // (A child is not tested in the step that made it, so this holds from its second step.)
    const BubbleHistory h = rec.history(e.bubble);
    if (!h.corners_per_step.empty() && e.step - 1 > p.birth_step) {
      HexCell before;
      before.corners = h.corners_per_step.back();
      EXPECT_FALSE(should_break(before, o.break_options));
    }
    // The children as born (their first history entry), not as they are now.
    const double vp = volume(p.cell);
    double vc = 0;
    for (const std::int64_t c : e.children) {
      HexCell born;
      born.corners = rec.history(c).corners_per_step.front();
      vc += volume(born);
      // V/V0 is continuous across the break.
      EXPECT_NEAR(rec.history(c).relative_volume.front(), vp / p.initial_volume, 1e-12);
    }
    EXPECT_NEAR(vc / vp, 1.0, 1e-12);
  }
  // Without break: the same flow, one bubble.
  o.break_enabled = false;
  Simulation none(analytic("vortical", {{"stretch", 0.6}, {"shear", 0.3}}), o);
  none.add_seed(box(Vec3(1.0, 0, 0), 0.25), "v");
  none.run(80);
  EXPECT_EQ(count(none, EventKind::break_), 0);
  EXPECT_EQ(none.alive().size(), 1u);
}

TEST(Simulation, LeavingThroughAnOpenBoundaryRetiresNotErodes) {
  // A uniform grid on [0, 2]^3 with v = (1, 0, 0).
  const GridDims dims{5, 5, 5};
  std::vector<Vec3> v(125, Vec3(1, 0, 0));
  auto grid = std::make_shared<UniformGridField>(dims, Vec3::Zero(), Vec3::Constant(0.5), v);
  SimulationOptions o;
  o.dt = 0.1;
  Simulation sim(grid, o);
  const std::int64_t id = sim.add_seed(box(Vec3(1.0, 1.0, 1.0), 0.4), "edge");
  sim.run(12);
  // The front face (x = 1.2) crosses x = 2 during step 9 (1.2 + 0.9 = 2.1).
  const Bubble& b = sim.bubbles()[id];
  EXPECT_EQ(b.end_reason, EndReason::left_domain);
  EXPECT_EQ(b.end_step, 8 + 1);
  EXPECT_EQ(count(sim, EventKind::leave), 1);
  EXPECT_EQ(count(sim, EventKind::erode), 0);
  EXPECT_TRUE(sim.alive().empty());
}

TEST(Simulation, ABubbleJumpingWhollyIntoAnObstacleIsExtinguished) {
  SimulationOptions o;
  o.dt = 1.0;
  o.method = Method::euler;
  Simulation sim(
      analytic("uniform", {{"velocity_x", 1.0}, {"velocity_y", 0.0}, {"velocity_z", 0.0}}), o);
  geometry::ShapeMesh m = geometry::box_mesh(Vec3(0, -5, -5), Vec3(10, 5, 5));
  sim.add_obstacle(std::make_shared<const geometry::Obstacle>("wall", std::move(m.positions),
                                                              std::move(m.triangles)));
  sim.add_seed(box(Vec3(-0.5, 0, 0), 0.2), "jumper");
  sim.step();
  EXPECT_TRUE(sim.alive().empty());
  EXPECT_EQ(sim.bubbles()[0].end_reason, EndReason::extinguished);
  EXPECT_EQ(count(sim, EventKind::extinguish), 1);
}

TEST(Simulation, SeedsInsideAnObstacleOrOutsideTheDomainAreErrorsNamingThem) {
  Simulation sim(analytic("potential_sphere"), {});
  sim.add_obstacle(sphere_obstacle(Vec3::Zero(), 1.0));
  try {
    sim.add_seed(box(Vec3(0.5, 0, 0), 0.4), "seeds[3]");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("seeds[3]"), std::string::npos) << e.what();
  }
  SimulationOptions bad;
  bad.dt = -1;
  EXPECT_THROW(Simulation(analytic("uniform"), bad), InvalidInput);
}

TEST(Simulation, SurfacesOfAllLiveBubblesAreBuilt) {
  Simulation sim = sphere_scene(2, true);
  sim.run(40);
  std::vector<geometry::Surface> surfaces;
  geometry::SurfaceOptions so;
  so.depth = 2;
  sim.build_surfaces(so, surfaces);
  ASSERT_EQ(surfaces.size(), sim.alive().size());
  for (const auto& s : surfaces) EXPECT_EQ(s.positions.size(), 48u * 16 / 2 + 2);
}

}  // namespace
}  // namespace bubbles::flow

namespace bubbles::flow {
namespace {

// A point vortex that claims to be valid everywhere: v = (-y, x) / r^2, NaN on the axis.
class PointVortex final : public VectorField {
 public:
  void sample(const Vec3* p, std::size_t n, Vec3* v, Validity* s, std::int64_t*) const override {
    for (std::size_t i = 0; i < n; ++i) {
      const double r2 = p[i].x() * p[i].x() + p[i].y() * p[i].y();
      v[i] = Vec3(-p[i].y() / r2, p[i].x() / r2, 0);
      s[i] = Validity::valid;
    }
  }
  std::string describe() const override { return "point vortex"; }
};

void expect_all_finite(const Simulation& sim, const char* what) {
  for (const Bubble& b : sim.bubbles())
    for (const Vec3& p : b.cell.corners) ASSERT_TRUE(p.allFinite()) << what << " bubble " << b.id;
  std::vector<geometry::Surface> surfaces;
  sim.build_surfaces(geometry::SurfaceOptions{}, surfaces);
  for (const auto& s : surfaces)
    for (const Vec3& p : s.positions) ASSERT_TRUE(p.allFinite()) << what;
}

TEST(SimulationGuards, NoNaNEntersABubbleAtWallsStagnationPointsOrSingularCores) {
  // A singular core: one corner exactly on the axis gets NaN velocity "valid" data.
  {
    Simulation sim(std::make_shared<PointVortex>(), {});
    HexCell c = box(Vec3(0.2, 0.2, 0), 0.4);  // corner 0 at (0, 0, -0.2): on the axis
    ASSERT_EQ(c.corners[0].head<2>().norm(), 0.0);
    // check_seed samples the (NaN) speed but only checks validity, which the field claims.
    sim.add_seed(c, "core");
    sim.add_seed(box(Vec3(1.0, 0, 0), 0.2), "near");
    sim.run(50);
    expect_all_finite(sim, "point vortex");
    EXPECT_EQ(sim.bubbles()[0].end_reason, EndReason::collapsed);
    EXPECT_EQ(sim.bubbles()[0].end_step, 1);
  }
  // The stagnation point of the sphere, head on, and a wall the bubble is pushed into.
  {
    SimulationOptions o;
    o.dt = 0.05;
    Simulation sim(analytic("potential_sphere"), o);
    sim.add_seed(box(Vec3(-2, 0, 0), 0.3), "head-on");
    sim.add_obstacle(sphere_obstacle(Vec3::Zero(), 1.0));
    sim.run(200);
    expect_all_finite(sim, "stagnation");
  }
  {
    const GridDims dims{5, 5, 5};
    std::vector<Vec3> v(125, Vec3(1, 0, 0));
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 5; ++j) v[4 + 5 * (j + 5 * k)].setZero();  // the i+ side: a wall
    auto grid = std::make_shared<UniformGridField>(dims, Vec3::Zero(), Vec3::Constant(0.5), v);
    SimulationOptions o;
    o.dt = 0.1;
    Simulation sim(grid, o);
    sim.add_seed(box(Vec3(1.0, 1.0, 1.0), 0.4), "into the wall");
    sim.run(60);
    expect_all_finite(sim, "wall");
  }
}

TEST(Simulation, APartitionedPopulationCappedByItsTotalMakesTheWholesBubbles) {
  // Four seeds in one simulation, and the same seeds split over two simulations that count
  // max_bubbles against their summed population (Simulation::step(population)): the same
  // cells, bit for bit, also when the cap is reached and stops the breaking.
  SimulationOptions o;
  o.dt = 0.05;
  o.break_enabled = true;
  o.break_options.max_aspect_ratio = 3;
  o.break_options.min_size = 0.2;
  o.max_bubbles = 10;
  const auto field = analytic("vortical", {{"stretch", 0.6}, {"shear", 0.3}});
  const std::vector<HexCell> seeds = {box(Vec3(1.0, 0, 0), 0.25), box(Vec3(-1.0, 0.2, 0), 0.25),
                                      box(Vec3(0, 1.0, 0.1), 0.25), box(Vec3(0.3, -1, 0), 0.25)};
  Simulation whole(field, o), a(field, o), b(field, o);
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    whole.add_seed(seeds[i], "s" + std::to_string(i));
    (i % 2 ? b : a).add_seed(seeds[i], "s" + std::to_string(i));
  }
  o.max_bubbles = 1000000;
  Simulation uncapped(field, o);
  for (std::size_t i = 0; i < seeds.size(); ++i) uncapped.add_seed(seeds[i], "s");
  const auto cells = [](const std::vector<const Simulation*>& sims) {
    std::vector<std::array<double, 24>> out;
    for (const Simulation* sim : sims)
      for (const std::int64_t id : sim->alive()) {
        std::array<double, 24> c;
        for (int k = 0; k < 8; ++k)
          for (int x = 0; x < 3; ++x) c[3 * k + x] = sim->bubbles()[id].cell.corners[k][x];
        out.push_back(c);
      }
    std::sort(out.begin(), out.end());
    return out;
  };
  for (int k = 0; k < 90; ++k) {
    const auto population = static_cast<std::int64_t>(a.alive().size() + b.alive().size());
    whole.step();
    a.step(population);
    b.step(population);
    uncapped.step();
    ASSERT_EQ(cells({&a, &b}), cells({&whole})) << "step " << k + 1;
  }
  EXPECT_GE(whole.alive().size(), 10u);
  EXPECT_LE(whole.alive().size(), 20u);  // one last round of breaks after the cap is reached
  EXPECT_GT(uncapped.alive().size(), whole.alive().size()) << "the cap must have been reached";
  // A population smaller than the part itself is refused.
  EXPECT_THROW(a.step(0), InvalidInput);
}

}  // namespace
}  // namespace bubbles::flow
