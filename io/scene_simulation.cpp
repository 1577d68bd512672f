// make_simulation() lives apart from the scene reader so that programs which only read and
// build scenes do not pull in flow::Simulation.
#include "io/scene.h"
#include "io/scene_error.h"

namespace bubbles::io {

std::unique_ptr<flow::Simulation> make_simulation(const SceneObjects& objects) {
  using scene_detail::with_key;
  const std::string file = objects.source.string();
  std::unique_ptr<flow::Simulation> sim;
  with_key(file, "options",
           [&] { sim = std::make_unique<flow::Simulation>(objects.field, objects.simulation); });
  for (const auto& obstacle : objects.obstacles) sim->add_obstacle(obstacle);
  for (const SceneSeedCell& seed : objects.seeds)
    with_key(file, seed.key, [&] { sim->add_seed(seed.cell, seed.name); });
  return sim;
}

}  // namespace bubbles::io
