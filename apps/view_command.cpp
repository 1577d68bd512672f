// `bubbles render` and `bubbles view`: the viewer (viewer/commands.h) on a scene file, loaded
// with io/scene.h. The viewer parses its own options; this file only maps a scene to what the
// viewer shows.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "io/scene.h"
#include "viewer/commands.h"
#include "viewer/scene.h"

namespace bubbles::apps {
namespace {

viewer::ViewerScene load_for_viewer(const std::string& path) {
  const io::Scene scene = io::load_scene(path);
  io::SceneObjects o = io::build_scene(scene);
  viewer::ViewerScene v;
  v.name = scene.source.stem().string();
  v.field = o.field;
  v.obstacles = o.obstacles;
  v.simulation = o.simulation;
  // Traces are drawn from the recorded corner paths.
  v.simulation.record_history = true;
  v.steps = o.steps;
  v.surface = o.surface;
  for (const io::SceneSeedCell& s : o.seeds) v.seeds.push_back({s.name, s.cell});
  v.display.scalar = static_cast<viewer::ColourScalar>(scene.colour.scalar);
  v.display.colour_map = scene.colour.map;
  if (!scene.colour.auto_range) {
    v.display.scalar_min = scene.colour.range_min;
    v.display.scalar_max = scene.colour.range_max;
  }
  if (!scene.output.ribbons.empty()) {
    for (int e = 0; e < 12; ++e) {
      const auto& he = geometry::kHexEdges[e];
      const auto& r = scene.output.ribbons.front();
      if ((he[0] == r[0] && he[1] == r[1]) || (he[0] == r[1] && he[1] == r[0]))
        v.display.ribbon_edge = e;
    }
  }
  if (!scene.output.tubes.empty()) v.display.tube_face = scene.output.tubes.front();
  return v;
}

std::vector<std::string> words(int argc, char** argv) {
  std::vector<std::string> w;
  for (int i = 0; i < argc; ++i) w.emplace_back(argv[i]);
  return w;
}

bool wants_help(const std::vector<std::string>& w) {
  for (const std::string& s : w)
    if (s == "--help" || s == "-h") return true;
  return false;
}

}  // namespace

int run_render_command(int argc, char** argv) {
  const std::vector<std::string> w = words(argc, argv);
  if (wants_help(w)) {
    std::fputs(viewer::render_usage(), stdout);
    return 0;
  }
  return viewer::run_render(w, load_for_viewer);
}

int run_view_command(int argc, char** argv) {
  const std::vector<std::string> w = words(argc, argv);
  if (wants_help(w)) {
    std::fputs(viewer::view_usage(), stdout);
    return 0;
  }
  return viewer::run_view(w, load_for_viewer);
}

}  // namespace bubbles::apps
