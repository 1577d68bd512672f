#pragma once
// From a scene file (io/scene.h) to what the viewer shows (viewer/scene.h), and back: the
// viewer's "Save" writes the edited seeds and options into a copy of the loaded scene
// (io/scene_writer.h). Used by `bubbles render` and `bubbles view` (apps/view_command.cpp).
#include <filesystem>
#include <string>
#include <vector>

#include "io/scene.h"
#include "viewer/scene.h"

namespace bubbles::apps {

/// Where the viewer's Save writes unless `bubbles view --save PATH` says otherwise:
/// "<stem>-edited.json" beside the scene file.
std::filesystem::path default_save_path(const std::filesystem::path& scene_file);

/// The viewer's scene for a loaded scene: builds its objects (io::build_scene, which throws
/// InvalidInput "scene '<file>': colour.array: ..." for a point array the field lacks, as
/// `bubbles run` does), maps the colour settings (scalar, colour.array with the field's point
/// arrays, map, range, checker -> ViewerScene::texture), the first ribbon edge and tube
/// face (traces are drawn from the viewer's recording of the run). Its `save` hook writes
/// edited_scene(scene, <its seeds as built>, <the scene it is given>) with io::save_scene (so a
/// value the reader would reject is not saved: InvalidInput) and `save_path` is
/// default_save_path(scene.source). The hook keeps its own copy of `scene`.
viewer::ViewerScene make_viewer_scene(const io::Scene& scene);

/// load_scene + make_viewer_scene: the loader of `bubbles render` and `bubbles view`.
viewer::ViewerScene load_for_viewer(const std::string& path);

/// `original` with what the viewer can edit taken from `edited`: the run length; the simulation
/// options (method, dt, life cycle, break thresholds, threads); the surface options (depth,
/// fairing); the colour scalar or point array, map and range (NaN bounds: "auto") and the checker
/// texture; and the traces switched on in the viewer (streamlines: all 8 corners unless the scene
/// names some; ribbons, tubes: the viewer's edge and face first; traces switched off keep the
/// scene's). Seeds: `original_seeds` are the cells the original's seeds build, in order (a rake
/// builds one per size); each original seed whose cells come next, unchanged (names and corners),
/// in edited.objects.seeds is kept as written (a rake stays a rake), and every other seed of the
/// viewer is written explicitly (io::seed_from_cell: a box, or a cell's 8 corners). Keys are
/// renumbered.
io::Scene edited_scene(const io::Scene& original, const std::vector<flow::SeedCell>& original_seeds,
                       const viewer::ViewerScene& edited);

}  // namespace bubbles::apps
