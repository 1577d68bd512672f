#include "apps/view_scene.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "io/scene_writer.h"

namespace bubbles::apps {
namespace {

bool same(const flow::SeedCell& a, const flow::SeedCell& b) {
  return a.name == b.name && a.cell.corners == b.cell.corners;
}

// How many cells an original seed builds (io::build_scene: a rake, grid or cells seed several).
std::size_t cell_count(const io::SceneSeed& s) {
  return io::seed_cell_count(s);
}

// Puts `value` first in `list` (once).
template <class T>
void put_first(std::vector<T>& list, const T& value) {
  list.erase(std::remove(list.begin(), list.end(), value), list.end());
  list.insert(list.begin(), value);
}

}  // namespace

std::filesystem::path default_save_path(const std::filesystem::path& scene_file) {
  return scene_file.parent_path() / (scene_file.stem().string() + "-edited.json");
}

io::Scene edited_scene(const io::Scene& original, const std::vector<flow::SeedCell>& original_seeds,
                       const viewer::ViewerScene& edited) {
  io::Scene s = original;

  // Seeds: the original entries found unchanged (in order) are kept, the rest written out.
  std::vector<std::size_t> first(original.seeds.size() + 1, 0);  // into original_seeds
  for (std::size_t i = 0; i < original.seeds.size(); ++i)
    first[i + 1] = first[i] + cell_count(original.seeds[i]);
  const bool built = first.back() == original_seeds.size();
  const auto matches = [&](std::size_t i, std::size_t at) {
    if (!built || at + (first[i + 1] - first[i]) > edited.objects.seeds.size()) return false;
    for (std::size_t c = first[i]; c < first[i + 1]; ++c)
      if (!same(original_seeds[c], edited.objects.seeds[at + c - first[i]])) return false;
    return true;
  };
  s.seeds.clear();
  std::size_t next = 0;  // the first original seed not yet used
  for (std::size_t at = 0; at < edited.objects.seeds.size();) {
    std::size_t found = original.seeds.size();
    for (std::size_t i = next; i < original.seeds.size() && found == original.seeds.size(); ++i)
      if (matches(i, at)) found = i;
    if (found < original.seeds.size()) {
      s.seeds.push_back(original.seeds[found]);
      at += cell_count(original.seeds[found]);
      next = found + 1;
    } else {
      const flow::SeedCell& v = edited.objects.seeds[at++];
      s.seeds.push_back(io::seed_from_cell(v.name, v.cell));
    }
  }
  for (std::size_t i = 0; i < s.seeds.size(); ++i)
    s.seeds[i].key = "seeds[" + std::to_string(i) + "]";

  s.steps = edited.objects.steps;
  s.simulation = edited.objects.simulation;
  s.surface = edited.objects.surface;
  s.surface.observer = nullptr;

  const viewer::FrameOptions& d = edited.display;
  s.colour.scalar = d.scalar;
  s.colour.array = d.colour_array;  // a point array colours instead of the scalar, or none
  s.colour.map = d.colour_map;
  s.colour.auto_range = std::isnan(d.scalar_min) || std::isnan(d.scalar_max);
  if (!s.colour.auto_range) {
    s.colour.range_min = d.scalar_min;
    s.colour.range_max = d.scalar_max;
  }
  s.colour.checker = edited.texture;

  // Traces shown in the viewer are asked for in the file; those not shown keep the scene's (the
  // viewer starts with them off whatever the scene says).
  io::SceneOutput& out = s.output;
  if (d.streamlines && out.streamlines.empty())
    for (int c = 0; c < 8; ++c) out.streamlines.push_back(c);
  if (d.ribbons && d.ribbon_edge >= 0 && d.ribbon_edge < 12) {
    const auto& e = geometry::kHexEdges[static_cast<std::size_t>(d.ribbon_edge)];
    const std::array<int, 2> edge{e[0], e[1]};
    out.ribbons.erase(std::remove_if(out.ribbons.begin(), out.ribbons.end(),
                                     [&](const std::array<int, 2>& r) {
                                       return r == edge || (r[0] == edge[1] && r[1] == edge[0]);
                                     }),
                      out.ribbons.end());
    out.ribbons.insert(out.ribbons.begin(), edge);
  }
  if (d.tubes && d.tube_face >= 0 && d.tube_face < 6) put_first(out.tubes, d.tube_face);
  return s;
}

viewer::ViewerScene make_viewer_scene(const io::Scene& scene) {
  viewer::ViewerScene v;
  v.name = scene.source.stem().string();
  v.objects = io::build_scene(scene);
  // colour.array: build_scene has checked that the field has it (io::select_point_arrays, the
  // error `bubbles run` gives); the frames sample it at the drawn vertices.
  v.display.colour_array = scene.colour.array;
  v.display.point_arrays = v.objects.point_arrays;
  v.display.scalar = scene.colour.scalar;
  v.display.colour_map = scene.colour.map;
  if (!scene.colour.auto_range) {
    v.display.scalar_min = scene.colour.range_min;
    v.display.scalar_max = scene.colour.range_max;
  }
  v.texture = scene.colour.checker;
  if (!scene.output.ribbons.empty()) {
    for (int e = 0; e < 12; ++e) {
      const auto& he = geometry::kHexEdges[e];
      const auto& r = scene.output.ribbons.front();
      if ((he[0] == r[0] && he[1] == r[1]) || (he[0] == r[1] && he[1] == r[0]))
        v.display.ribbon_edge = e;
    }
  }
  if (!scene.output.tubes.empty()) v.display.tube_face = scene.output.tubes.front();

  // The hook owns the loaded scene and the seeds it built, to tell edited seeds from kept ones.
  auto original = std::make_shared<const io::Scene>(scene);
  auto built = std::make_shared<const std::vector<flow::SeedCell>>(v.objects.seeds);
  v.save = [original, built](const viewer::ViewerScene& edited, const std::string& path) {
    io::save_scene(edited_scene(*original, *built, edited), path);
  };
  v.save_path = default_save_path(scene.source).string();
  return v;
}

viewer::ViewerScene load_for_viewer(const std::string& path) {
  return make_viewer_scene(io::load_scene(path));
}

}  // namespace bubbles::apps
