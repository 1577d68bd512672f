#include "viewer/scene.h"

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
