// `bubbles render RUN_DIR`: a run's written steps drawn again without re-simulating, and frames
// made into a video through ffmpeg (viewer/commands.h).
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <tuple>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "viewer/commands.h"
#include "viewer/headless.h"
#include "viewer/run_output.h"

extern char** environ;

namespace bubbles::viewer {
namespace {

namespace fs = std::filesystem;

// Per written step: what the camera and the colour range need, so that the meshes are read
// again when drawn instead of all held at once.
struct StepSummary {
  Box bounds;
  double lo = INFINITY, hi = -INFINITY;
};

}  // namespace

int run_render_output(const CommandOptions& o, const SceneFileLoader& load) {
  const RunOutput run = open_run_output(o.scene);
  ViewerScene scene;
  const bool have_scene = !o.scene_file.empty();
  if (have_scene) scene = load(o.scene_file);
  if (o.spline || o.streamlines || o.ribbons || o.tubes || o.render.framed || o.depth || o.fairing)
    throw InvalidInput(
        "a run's output holds the bubbles' surfaces only: --spline, traces, "
        "--framed, --depth and --fairing need the scene (render the scene file)");
  // The point array the vertices are coloured by, chosen before the overrides clear the scene's.
  scene.display.colour_array = output_colour_array(o, have_scene, scene.display.colour_array, run);
  scene.display.point_arrays = nullptr;
  apply_overrides(o, scene);
  const std::string& array = scene.display.colour_array;
  const bool frames = !o.frames_dir.empty();
  const std::size_t shown = frames ? 0 : run.index_of(o.step);

  std::vector<StepSummary> summary(run.steps.size());
  Box all;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const OutputBubbles b = read_output_bubbles(run.steps[i].ply, array);
    for (const Vec3& p : b.positions) summary[i].bounds.add(p);
    std::tie(summary[i].lo, summary[i].hi) = output_values(b, scene.display);
    all.add(summary[i].bounds);
    lo = std::min(lo, summary[i].lo);
    hi = std::max(hi, summary[i].hi);
  }
  const std::shared_ptr<const Mesh> walls = have_scene ? wall_mesh(scene) : nullptr;
  const Box domain = have_scene ? domain_box(scene) : Box();
  Box drawn = all;
  drawn.add(drawn_surroundings(o.render, scene, walls.get()));
  const auto camera_for = [&](std::size_t i) {
    Box fit = o.framing == Framing::step ? summary[i].bounds : all;
    if (o.framing == Framing::domain || fit.empty())
      fit.add(drawn_surroundings(o.render, scene, walls.get()));
    return command_camera(o, fit, drawn);
  };
  const Camera camera = camera_for(shown);

  RenderOptions render = o.render;
  render.texture = false;  // the files carry no texture charts
  HeadlessRenderer renderer(o.width, o.height, o.samples);
  Frame frame;
  const auto draw = [&](std::size_t i, const std::string& path) {
    const OutputBubbles b = read_output_bubbles(run.steps[i].ply, array);
    const flow::ColourRange range =
        scene.display.range_per_step
            ? output_colour_range(summary[i].lo, summary[i].hi, scene.display)
            : output_colour_range(lo, hi, scene.display);
    output_frame(run.steps[i], b, scene.display, range, domain, scene.objects.obstacles, frame);
    frame.walls = walls;
    write_png(path,
              renderer.render(frame, o.framing == Framing::step ? camera_for(i) : camera, render));
    std::cout << "wrote " << path << " (" << o.width << "x" << o.height << ", step "
              << run.steps[i].step << " of the run in " << run.directory << ", "
              << frame.drawn_bubbles.size() << " bubbles)\n";
  };
  if (!frames) {
    draw(shown, o.out);
    return 0;
  }
  std::error_code ec;
  fs::create_directories(o.frames_dir, ec);
  if (!fs::is_directory(o.frames_dir)) {
    throw IoError("--frames: cannot create directory '" + o.frames_dir + "'");
  }
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", i);
    draw(i, (fs::path(o.frames_dir) / name).string());
  }
  if (!o.video.empty()) write_video(o.frames_dir, o.video, o.fps);
  return 0;
}

std::string find_program(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? end : end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (end == std::string::npos) return "";
    start = end + 1;
  }
}

void write_video(const std::string& frames_dir, const std::string& video, int fps) {
  const std::string ffmpeg = find_program("ffmpeg");
  if (ffmpeg.empty())
    throw Error("--video: ffmpeg is not on PATH (install the Debian package ffmpeg)");
  const std::string pattern = (fs::path(frames_dir) / "frame_%05d.png").string();
  std::vector<std::string> args = {ffmpeg,       "-y",
                                   "-loglevel",  "error",
                                   "-framerate", std::to_string(fps),
                                   "-i",         pattern,
                                   "-vf",        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-pix_fmt",   "yuv420p",
                                   video};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw Error("--video: cannot start '" + ffmpeg + "'");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("--video: lost ffmpeg (waitpid failed)");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("--video: ffmpeg failed (exit status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ") writing '" +
                video + "'");
  }
  std::cout << "wrote " << video << " (" << fps << " frames a second)\n";
}

}  // namespace bubbles::viewer
