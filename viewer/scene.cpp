#include "viewer/scene.h"

#include "geometry/exceptions.h"

namespace bubbles::viewer {

std::unique_ptr<flow::Simulation> make_simulation(const ViewerScene& scene) {
  if (!scene.field) throw InvalidInput("scene '" + scene.name + "' has no field");
  auto sim = std::make_unique<flow::Simulation>(scene.field, scene.simulation);
  for (const auto& obstacle : scene.obstacles) sim->add_obstacle(obstacle);
  for (const SeedSpec& seed : scene.seeds) sim->add_seed(seed.cell, seed.name);
  return sim;
}

Box domain_box(const ViewerScene& scene) {
  Box box;
  const flow::Bounds b = scene.domain  ? *scene.domain
                         : scene.field ? scene.field->bounds()
                                       : flow::Bounds{};
  if (b.lo.allFinite() && b.hi.allFinite()) {
    box.add(b.lo);
    box.add(b.hi);
  }
  return box;
}

Run::Run(const ViewerScene& scene) : sim_(make_simulation(scene)) {
  snapshots_.push_back(take_snapshot(*sim_));
}

void Run::advance_to(int step) {
  while (steps_done() < step) {
    sim_->step();
    snapshots_.push_back(take_snapshot(*sim_));
  }
}

}  // namespace bubbles::viewer
