#include "flow/scene_objects.h"

#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

// "scene '<file>': <key>: " for a scene read from a file; "<key>: " for one built in code.
std::string prefix(const SceneObjects& scene, const std::string& key) {
  std::string p;
  if (!scene.source.empty()) p = "scene '" + scene.source.string() + "': ";
  if (!key.empty()) p += key + ": ";
  return p;
}

}  // namespace

std::unique_ptr<Simulation> make_simulation(const SceneObjects& scene) {
  if (!scene.field) throw InvalidInput(prefix(scene, "field") + "the scene has no field");
  std::unique_ptr<Simulation> sim;
  with_prefix(prefix(scene, "options"),
              [&] { sim = std::make_unique<Simulation>(scene.field, scene.simulation); });
  for (const auto& obstacle : scene.obstacles) sim->add_obstacle(obstacle);
  for (const SeedCell& seed : scene.seeds)
    with_prefix(prefix(scene, seed.key), [&] { sim->add_seed(seed.cell, seed.name); });
  return sim;
}

}  // namespace bubbles::flow
