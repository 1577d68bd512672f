#include "viewer/commands.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "flow/colour.h"
#include "geometry/exceptions.h"
#include "viewer/headless.h"
#include "viewer/run_output.h"
#include "viewer/window.h"

namespace bubbles::viewer {
namespace {

namespace fs = std::filesystem;

std::vector<double> numbers(const std::string& option, const std::string& text, char sep,
                            std::size_t lo, std::size_t hi) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    const std::string word = text.substr(start, end == std::string::npos ? end : end - start);
    char* stop = nullptr;
    const double v = std::strtod(word.c_str(), &stop);
    if (word.empty() || *stop != '\0' || !std::isfinite(v)) {
      throw InvalidInput("--" + option + " '" + text + "': '" + word + "' is not a number");
    }
    out.push_back(v);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (out.size() < lo || out.size() > hi) {
    throw InvalidInput("--" + option + " '" + text + "': expected " + std::to_string(lo) +
                       (lo == hi ? "" : " to " + std::to_string(hi)) + " values separated by '" +
                       sep + "'");
  }
  return out;
}

int integer(const std::string& option, const std::string& text, int lo, int hi) {
  const auto v = numbers(option, text, ',', 1, 1)[0];
  if (v != std::floor(v) || v < lo || v > hi) {
    throw InvalidInput("--" + option + " '" + text + "' must be an integer in " +
                       std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<int>(v);
}

// What the camera is fitted to (Framing), and what the near and far planes must hold.
Box fit_bounds(const CommandOptions& o, const ViewerScene& scene, const flow::Recording& recording,
               int step, const Mesh* walls) {
  Box box;
  if (o.framing == Framing::step) {
    for (const flow::RecordedBubble& b : recording.step(step))
      for (const Vec3& c : b.cell.corners) box.add(c);
  } else {
    box = recording_bounds(recording);
  }
  if (o.framing == Framing::domain || box.empty()) {
    box.add(drawn_surroundings(o.render, scene, walls));
  }
  return box;
}

}  // namespace

Box drawn_surroundings(const RenderOptions& render, const ViewerScene& scene, const Mesh* walls) {
  Box box;
  if (render.domain) box.add(domain_box(scene));
  if (render.obstacles) {
    for (const auto& obstacle : scene.objects.obstacles) {
      box.add(obstacle->bounds().lo);
      box.add(obstacle->bounds().hi);
    }
  }
  if (render.walls && walls) {
    for (const MeshVertex& v : walls->vertices)
      box.add(Vec3(v.position[0], v.position[1], v.position[2]));
  }
  return box;
}

Camera command_camera(const CommandOptions& o, const Box& fit, const Box& drawn) {
  const double aspect = double(o.width) / o.height;
  Camera c =
      o.camera ? frame_box(fit, aspect, (*o.camera)[0], (*o.camera)[1]) : frame_box(fit, aspect);
  if (o.camera && (*o.camera)[2] > 0) c.distance = (*o.camera)[2];
  if (o.target) c.target = Vec3((*o.target)[0], (*o.target)[1], (*o.target)[2]);
  hold_in_depth(c, drawn);
  return c;
}

Framing parse_framing(const std::string& name) {
  if (name == "bubbles") return Framing::bubbles;
  if (name == "step") return Framing::step;
  if (name == "domain") return Framing::domain;
  throw InvalidInput("--frame '" + name + "' is not bubbles, step or domain");
}

namespace {

// --array on a scene: the field must have that point array (the scene's own colour.array was
// checked when it was built, io::select_point_arrays).
void check_colour_array(const CommandOptions& o, const ViewerScene& scene) {
  if (!o.array) return;
  const flow::PointArrays* arrays = scene.display.point_arrays.get();
  if (arrays == nullptr || arrays->find(*o.array) == arrays->size()) {
    throw InvalidInput("--array '" + *o.array + "': the field of '" + o.scene +
                       "' has no such point array (" +
                       (arrays ? "its point arrays: " + arrays->names_text()
                               : std::string("it has none: only a gridded field read from a "
                                             "file has them")) +
                       ")");
  }
}

}  // namespace

std::string output_colour_array(const CommandOptions& o, bool have_scene,
                                const std::string& scene_array, const RunOutput& run) {
  if (o.array) return *o.array;
  if (o.scalar) return "";
  return have_scene ? scene_array : run.colour_array;
}

const char* render_usage() {
  return "usage: bubbles render SCENE [--step N] [--out frame.png] [--size WxH]\n"
         "                      [--camera az,el[,dist]] [display options]\n"
         "       bubbles render SCENE --frames DIR [--steps N] [...]\n"
         "  --step N           the step drawn (default 0)\n"
         "  --out FILE         the PNG written (default frame.png)\n"
         "  --frames DIR       every step 0..steps as DIR/frame_00000.png, ...\n"
         "  --steps N          run length for --frames (default: the scene's)\n"
         "  --video FILE       with --frames: also FILE (.mp4, .webm, ...) through ffmpeg\n"
         "  --fps N            video frames a second (default 10)\n"
         "       bubbles render RUN_DIR [--step N | --frames DIR] [--scene SCENE] [...]\n"
         "  RUN_DIR            a `bubbles run` output directory (or its bubbles.pvd): its\n"
         "                     written steps are drawn, not simulated again; --step names a\n"
         "                     written step; --scene draws that scene's walls, obstacles, domain\n"
         "  --size WxH         image size (default 960x720)\n"
         "  --camera az,el[,d] azimuth and elevation in degrees about +z, distance (fitted)\n"
         "  --target x,y,z     the point the camera looks at (default: the fitted centre)\n"
         "display options:\n"
         "  --scalar volume|relative_volume|speed   colour scalar (default: the scene's)\n"
         "  --array NAME       colour each vertex by this point array of the field's dataset\n"
         "                     (default: the scene's colour.array); for RUN_DIR a point array\n"
         "                     its PLYs hold per vertex (default: the one the run coloured by)\n"
         "  --colour-map viridis|coolwarm|grey      --range lo,hi (default: automatic)\n"
         "  --range-per-step   the automatic range of each step's bubbles (default: one range\n"
         "                     for the whole run; traces always have their own)\n"
         "  --depth D  --fairing none|umbrella|curvature-weighted\n"
         "  --adaptive  --uniform   adaptive subdivision where the surface bends, or uniform\n"
         "                     depth only (default: the scene's surface.adaptive)\n"
         "  --texture  --framed  --streamlines  --ribbons  --tubes\n"
         "  --spline   the bicubic B-spline bubble through the corners instead (Fig. 1)\n"
         "  --no-obstacles  --no-walls  --no-domain  --no-colour-bar  --no-axes  --unlit\n"
         "  --samples 0|1|2|4|8  multisampling (default 4)\n"
         "  --opacity A        obstacles and grid walls drawn with opacity A in (0, 1]\n"
         "                     (default 1)\n"
         "  --frame bubbles|step|domain   what the camera frames: every cell of the run\n"
         "                     (default), the drawn step's cells, or also the domain, obstacles\n"
         "                     and walls that are drawn\n";
}

const char* view_usage() {
  return "usage: bubbles view SCENE [--size WxH] [--step N] [--camera az,el[,dist]]\n"
         "       bubbles view RUN_DIR [--scene SCENE] [...]   a run's written steps, not re-run\n"
         "                    [--script \"wait 5; key n; screenshot a.png\"]\n"
         "                    [--script-file PATH] [--save PATH] [display options as for render]\n"
         "  --save PATH        where \"save scene\" writes (default: SCENE-edited.json beside it)\n"
         "mouse: left drag orbit, right drag pan, wheel zoom, click pick\n"
         "keys: n/b step, p play, home start, r reset camera, t texture, f framed,\n"
         "      o obstacles, l streamlines, c colour scalar, +/- depth, s screenshot, q quit\n";
}

CommandOptions parse_command_options(const std::string& command,
                                     const std::vector<std::string>& args) {
  CommandOptions o;
  const bool view = command == "view";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      if (!o.scene.empty()) {
        throw InvalidInput(command + ": unexpected argument '" + a + "' (the scene is '" + o.scene +
                           "')");
      }
      o.scene = a;
      continue;
    }
    const std::string name = a.substr(2);
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InvalidInput(command + ": option " + a + " needs a value");
      return args[++i];
    };
    if (name == "step") {
      o.step = integer(name, value(), 0, 100000000);
    } else if (name == "out" && !view) {
      o.out = value();
    } else if (name == "frames" && !view) {
      o.frames_dir = value();
    } else if (name == "steps") {
      o.steps = integer(name, value(), 0, 100000000);
    } else if (name == "size") {
      const auto v = numbers(name, value(), 'x', 2, 2);
      for (double d : v) {
        if (d != std::floor(d) || d < 1 || d > 16384) {
          throw InvalidInput("--size: width and height must be integers in 1..16384");
        }
      }
      o.width = static_cast<int>(v[0]);
      o.height = static_cast<int>(v[1]);
    } else if (name == "camera") {
      const auto v = numbers(name, value(), ',', 2, 3);
      o.camera = std::array<double, 3>{v[0], v[1], v.size() > 2 ? v[2] : 0.0};
    } else if (name == "target" && !view) {
      const auto v = numbers(name, value(), ',', 3, 3);
      o.target = std::array<double, 3>{v[0], v[1], v[2]};
    } else if (name == "samples") {
      o.samples = integer(name, value(), 0, 8);
    } else if (name == "script" && view) {
      o.script = value();
    } else if (name == "save" && view) {
      o.save_path = value();
    } else if (name == "script-file" && view) {
      const std::string path = value();
      std::FILE* f = std::fopen(path.c_str(), "rb");
      if (!f) throw IoError("--script-file: cannot read '" + path + "'");
      char buf[4096];
      for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) o.script.append(buf, n);
      std::fclose(f);
    } else if (name == "scalar") {
      o.scalar = parse_colour_scalar(value());
    } else if (name == "array") {
      o.array = value();
      if (o.array->empty()) throw InvalidInput("--array needs a point array's name");
    } else if (name == "colour-map" || name == "color-map") {
      o.colour_map = value();
      flow::colour_map(0.0, *o.colour_map);
    } else if (name == "range") {
      const auto v = numbers(name, value(), ',', 2, 2);
      if (!(v[1] > v[0])) throw InvalidInput("--range: hi must exceed lo");
      o.range = std::array<double, 2>{v[0], v[1]};
    } else if (name == "depth") {
      o.depth = integer(name, value(), 0, geometry::kMaxDepth);
    } else if (name == "fairing") {
      o.fairing = geometry::parse_fairing_operator(value());
    } else if (name == "adaptive" || name == "uniform") {
      if (o.adaptive && *o.adaptive != (name == "adaptive")) {
        throw InvalidInput("--adaptive and --uniform: give one of them");
      }
      o.adaptive = name == "adaptive";
    } else if (name == "texture") {
      o.render.texture = true;
    } else if (name == "framed") {
      o.render.framed = true;
    } else if (name == "streamlines") {
      o.streamlines = true;
    } else if (name == "ribbons") {
      o.ribbons = true;
    } else if (name == "tubes") {
      o.tubes = true;
    } else if (name == "spline") {
      o.spline = true;
    } else if (name == "no-obstacles") {
      o.render.obstacles = false;
    } else if (name == "scene") {
      o.scene_file = value();
    } else if (name == "video" && !view) {
      o.video = value();
    } else if (name == "fps" && !view) {
      o.fps = integer(name, value(), 1, 240);
    } else if (name == "range-per-step") {
      o.range_per_step = true;
    } else if (name == "no-axes") {
      o.render.axes = false;
    } else if (name == "no-walls") {
      o.render.walls = false;
    } else if (name == "opacity") {
      const double a = numbers(name, value(), ',', 1, 1)[0];
      if (!(a > 0 && a <= 1)) throw InvalidInput("--opacity must be in (0, 1]");
      o.render.surroundings_opacity = a;
    } else if (name == "frame") {
      o.framing = parse_framing(value());
    } else if (name == "no-domain") {
      o.render.domain = false;
    } else if (name == "no-colour-bar" || name == "no-color-bar") {
      o.render.colour_bar = false;
    } else if (name == "unlit") {
      o.render.lighting = false;
    } else {
      throw InvalidInput(command + ": unknown option '" + a + "' (see bubbles " + command +
                         " --help)");
    }
  }
  if (o.scene.empty()) throw InvalidInput(command + ": no scene given");
  if (o.scalar && o.array)
    throw InvalidInput("--scalar and --array both choose the colour: give one of them");
  if (o.samples == 3 || o.samples == 5 || o.samples == 6 || o.samples == 7) {
    throw InvalidInput("--samples " + std::to_string(o.samples) + " is not 0, 1, 2, 4 or 8");
  }
  return o;
}

void apply_overrides(const CommandOptions& o, ViewerScene& scene) {
  if (o.scalar) {
    scene.display.scalar = *o.scalar;
    scene.display.colour_array.clear();
  }
  if (o.array) scene.display.colour_array = *o.array;
  if (o.colour_map) scene.display.colour_map = *o.colour_map;
  if (o.range) {
    scene.display.scalar_min = (*o.range)[0];
    scene.display.scalar_max = (*o.range)[1];
  }
  if (o.depth) scene.objects.surface.depth = *o.depth;
  if (o.fairing) scene.objects.surface.fairing = *o.fairing;
  if (o.adaptive) scene.objects.surface.adaptive.enabled = *o.adaptive;
  scene.display.streamlines = scene.display.streamlines || o.streamlines;
  scene.display.ribbons = scene.display.ribbons || o.ribbons;
  scene.display.tubes = scene.display.tubes || o.tubes;
  if (o.range_per_step) scene.display.range_per_step = true;
  if (o.spline) scene.display.surface_kind = SurfaceKind::spline;
  if (o.steps >= 0) scene.objects.steps = o.steps;
  if (!o.save_path.empty()) scene.save_path = o.save_path;
}

int run_render(const CommandOptions& o, const SceneFileLoader& load) {
  if (!o.video.empty() && o.frames_dir.empty())
    throw InvalidInput("--video needs --frames DIR (the frames it is made of)");
  if (!o.video.empty() && find_program("ffmpeg").empty())
    throw Error("--video: ffmpeg is not on PATH (install the Debian package ffmpeg)");
  if (is_run_output(o.scene)) return run_render_output(o, load);
  if (!o.scene_file.empty())
    throw InvalidInput("--scene is for a run's output directory; '" + o.scene + "' is a scene");
  ViewerScene scene = load(o.scene);
  apply_overrides(o, scene);
  check_colour_array(o, scene);
  const bool frames = !o.frames_dir.empty();
  if (!frames && o.step > scene.objects.steps) {
    throw InvalidInput("--step " + std::to_string(o.step) + " is beyond the run's last step " +
                       std::to_string(scene.objects.steps) +
                       " (the scene's integration.steps; --steps N runs longer)");
  }
  const int last = frames ? scene.objects.steps : o.step;
  Run run(scene);
  run.advance_to(last);
  const std::shared_ptr<const Mesh> walls = wall_mesh(scene);
  Box drawn = recording_bounds(run.recording());
  drawn.add(drawn_surroundings(o.render, scene, walls.get()));
  // One camera for the whole run, except that --frame step refits it to each step drawn.
  const auto camera_for = [&](int step) {
    return command_camera(o, fit_bounds(o, scene, run.recording(), step, walls.get()), drawn);
  };
  const Camera camera = camera_for(frames ? 0 : o.step);
  FrameOptions display = scene.display;
  RenderOptions render = o.render;
  render.texture = render.texture || scene.texture;
  HeadlessRenderer renderer(o.width, o.height, o.samples);
  FrameBuilder builder;
  Frame frame;
  const Box domain = domain_box(scene);
  const auto draw = [&](int step, const std::string& path) {
    builder.build(run.recording(), step, scene.objects.obstacles, domain, scene.objects.surface,
                  display, frame);
    frame.walls = walls;
    write_png(path, renderer.render(frame, o.framing == Framing::step ? camera_for(step) : camera,
                                    render));
    std::cout << "wrote " << path << " (" << o.width << "x" << o.height << ", step " << step << ", "
              << frame.drawn_bubbles.size() << " bubbles"
              << (frame.surface_kind == SurfaceKind::spline
                      ? ", spline: " + std::to_string(frame.vertices_outside) +
                            " vertices outside their cell"
                      : std::string())
              << ")\n";
  };
  if (!frames) {
    draw(o.step, o.out);
    return 0;
  }
  std::error_code ec;
  fs::create_directories(o.frames_dir, ec);
  if (!fs::is_directory(o.frames_dir)) {
    throw IoError("--frames: cannot create directory '" + o.frames_dir + "'");
  }
  for (int s = 0; s <= last; ++s) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", s);
    draw(s, (fs::path(o.frames_dir) / name).string());
  }
  if (!o.video.empty()) write_video(o.frames_dir, o.video, o.fps);
  return 0;
}

int run_render(const std::vector<std::string>& args, const SceneFileLoader& load) {
  return run_render(parse_command_options("render", args), load);
}

int run_view(const CommandOptions& o, const SceneFileLoader& load) {
  ViewerScene scene;
  if (is_run_output(o.scene)) {
    // A run's output: its written steps, read once, shown without simulating.
    if (!o.scene_file.empty()) scene = load(o.scene_file);
    auto run = std::make_shared<RunOutput>(open_run_output(o.scene));
    const std::string array =
        output_colour_array(o, !o.scene_file.empty(), scene.display.colour_array, *run);
    auto steps = std::make_shared<std::vector<OutputBubbles>>();
    for (const OutputStep& s : run->steps) steps->push_back(read_output_bubbles(s.ply, array));
    scene.display.colour_array = array;
    scene.display.point_arrays = nullptr;
    scene.name = fs::path(run->directory).filename().string();
    scene.objects.seeds.clear();
    scene.save = nullptr;
    scene.save_path.clear();
    scene.output = std::move(run);
    scene.output_steps = std::move(steps);
  } else {
    if (!o.scene_file.empty())
      throw InvalidInput("--scene is for a run's output directory; '" + o.scene + "' is a scene");
    scene = load(o.scene);
  }
  apply_overrides(o, scene);  // for a run's output, the array chosen above stays
  if (!scene.output) check_colour_array(o, scene);
  if (scene.output) scene.objects.steps = static_cast<int>(scene.output->steps.size()) - 1;
  WindowOptions w;
  w.width = o.width;
  w.height = o.height;
  w.step = o.step;
  w.camera = o.camera;
  w.script = o.script;
  w.render = o.render;
  w.render.texture = w.render.texture || scene.texture;
  w.samples = o.samples;
  return run_window(std::move(scene), w);
}

int run_view(const std::vector<std::string>& args, const SceneFileLoader& load) {
  return run_view(parse_command_options("view", args), load);
}

}  // namespace bubbles::viewer
