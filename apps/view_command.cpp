// `bubbles render` and `bubbles view`: the viewer (viewer/commands.h) on a scene file, loaded
// with io/scene.h. The viewer parses its own options; apps/view_scene.h maps a scene to what the
// viewer shows and its Save back to a scene file.
#include <cstdio>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/view_scene.h"
#include "viewer/commands.h"

namespace bubbles::apps {
namespace {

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
