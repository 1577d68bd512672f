#include "viewer/scene.h"

#include "flow/grid_walls.h"
#include "flow/multiblock_field.h"

namespace bubbles::viewer {

Box domain_box(const ViewerScene& scene) {
  Box box;
  const auto& field = scene.objects.field;
  const flow::Bounds b = scene.domain ? *scene.domain : field ? field->bounds() : flow::Bounds{};
  if (b.lo.allFinite() && b.hi.allFinite()) {
    box.add(b.lo);
    box.add(b.hi);
  }
  return box;
}

std::shared_ptr<const Mesh> wall_mesh(const ViewerScene& scene) {
  const flow::VectorField* field = scene.objects.field.get();
  flow::WallMesh walls;
  if (const auto* grid = dynamic_cast<const flow::GridField*>(field)) {
    walls = flow::extract_wall_mesh(*grid);  // boundary walls and IBLANK hole walls
  } else if (const auto* blocks = dynamic_cast<const flow::MultiBlockField*>(field)) {
    walls = flow::extract_wall_mesh(*blocks);
  } else {
    return nullptr;
  }
  if (walls.triangles.empty()) return nullptr;
  return std::make_shared<const Mesh>(flat_mesh(walls.positions, walls.triangles, kWallColour));
}

Run::Run(const ViewerScene& scene) : sim_(flow::make_simulation(scene.objects)) {
  recording_.record(*sim_);
}

void Run::advance_to(int step) {
  while (steps_done() < step) {
    sim_->step();
    recording_.record(*sim_);
  }
}

}  // namespace bubbles::viewer
