#pragma once
// The `bubbles render` and `bubbles view` commands. The CLI passes the words after the command
// name and a loader that turns the scene argument into a ViewerScene (io/scene); the viewer
// parses its own options so that both commands share them.
//
//   bubbles render SCENE [--step N] [--out frame.png] | [--frames DIR [--steps N]]
//                  [--size WxH] [--camera az,el[,dist]] [--target x,y,z] [display options]
//   bubbles view SCENE [--size WxH] [--step N] [--camera az,el[,dist]] [--script "..."]
//                [--script-file PATH] [--save PATH] [display options]
//   display options: --scalar volume|relative_volume|speed  --array NAME
//                    --colour-map viridis|coolwarm|grey
//                    --range lo,hi  --depth D  --fairing none|umbrella|curvature-weighted
//                    --adaptive  --uniform
//                    --texture  --framed  --streamlines  --ribbons  --tubes  --spline
//                    --no-obstacles  --no-walls  --no-domain  --no-colour-bar  --unlit
//                    --samples S  --opacity A  --frame bubbles|step|domain
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "viewer/renderer.h"
#include "viewer/scene.h"

namespace bubbles::viewer {

/// What the default camera frames (--frame): every cell of every recorded step of the run (the
/// default, so the camera stays put over --frames), only the drawn step's cells, or the domain
/// with the obstacles and walls as well as the cells (what is drawn of them: --no-domain, ...
/// leave them out of the fit too).
enum class Framing { bubbles, step, domain };
/// "bubbles", "step" or "domain"; InvalidInput otherwise.
Framing parse_framing(const std::string& name);

/// Turns the SCENE argument into a scene; throws (InvalidInput / IoError) naming the file.
using SceneFileLoader = std::function<ViewerScene(const std::string& scene_argument)>;

struct CommandOptions {
  std::string scene;  ///< the positional argument
  int step = 0;       ///< render: the step drawn; view: the step shown first
  std::string out = "frame.png";
  std::string frames_dir;  ///< render --frames: every step 0..steps as DIR/frame_00000.png ...
  int steps = -1;          ///< --steps: overrides the scene's run length (-1: the scene's)
  int width = 960, height = 720;
  std::optional<std::array<double, 3>> camera;  ///< az, el, dist (dist <= 0: fitted)
  std::optional<std::array<double, 3>> target;  ///< render --target: the point looked at (fitted)
  std::string scene_file;  ///< --scene: for a run output, the scene whose walls, obstacles, domain
                           ///< and colour settings are drawn (it is not simulated)
  std::string video;       ///< render --video FILE: the --frames also as a video through ffmpeg
  int fps = 10;            ///< --fps
  int samples = 4;
  Framing framing = Framing::bubbles;  ///< --frame
  std::string script;                  ///< view: scripted input (see window.h)
  std::string save_path;  ///< view --save: where the window's Save writes (empty: the loader's)
  RenderOptions render;
  // Display overrides, applied over the scene's own settings when set.
  std::optional<ColourScalar> scalar;
  /// --array NAME: colour each vertex by this point array (FrameOptions::colour_array): of the
  /// scene's field, or for a run's output the array its PLYs carry per vertex. Not with --scalar.
  std::optional<std::string> array;
  std::optional<std::string> colour_map;
  std::optional<std::array<double, 2>> range;
  std::optional<int> depth;
  std::optional<geometry::FairingOperator> fairing;
  /// --adaptive / --uniform: adaptive subdivision on / off (SurfaceOptions::adaptive, its other
  /// settings the scene's); without either the scene's own setting stays.
  std::optional<bool> adaptive;
  bool streamlines = false, ribbons = false, tubes = false;
  bool range_per_step = false;  ///< --range-per-step (FrameOptions::range_per_step)
  bool spline = false;          ///< --spline: draw the spline bubble (SurfaceKind::spline)
};

/// Parses the words after `render` / `view` (command is "render" or "view", for messages).
/// Throws InvalidInput naming the option for an unknown option, a missing or malformed value.
CommandOptions parse_command_options(const std::string& command,
                                     const std::vector<std::string>& args);
/// The options text of `bubbles render --help` / `bubbles view --help`.
const char* render_usage();
const char* view_usage();

/// The bounds of the domain, obstacles and walls that `render` draws (each only when drawn).
Box drawn_surroundings(const RenderOptions& render, const ViewerScene& scene, const Mesh* walls);
/// The render camera: frame_box of `fit` for the --size aspect from --camera's angles (default
/// 30, 20), at --camera's distance when given, looking at --target when given; its near and far
/// planes hold `drawn`.
Camera command_camera(const CommandOptions& options, const Box& fit, const Box& drawn);

/// Applies the display overrides of `options` (and --save) to `scene`: --scalar colours by that
/// scalar (no point array), --array by that point array.
void apply_overrides(const CommandOptions& options, ViewerScene& scene);

/// `bubbles render`: runs the scene headless and writes one PNG (--out) or one per step
/// (--frames). The camera is fitted to the domain, the obstacles and every cell of the run up to
/// the last step drawn, so that it stays put over --frames; with --frames and no --range the
/// colour range is fixed over the whole run too. Prints one line per file written. Returns 0.
int run_render(const CommandOptions& options, const SceneFileLoader& load);
int run_render(const std::vector<std::string>& args, const SceneFileLoader& load);

/// `bubbles render RUN_DIR`: the steps a `bubbles run` wrote (viewer/run_output.h), read back,
/// not re-simulated; --step names a written step (an error naming the last one when past the
/// end), --frames writes one PNG per written step. --scene draws that scene's walls, obstacles
/// and domain and takes its colour settings. The vertices are coloured by output_colour_array's
/// point array when there is one. Called by run_render when is_run_output(scene).
int run_render_output(const CommandOptions& options, const SceneFileLoader& load);

/// The point array a run's output is drawn coloured by: --array; none with --scalar; with
/// --scene (`have_scene`) the scene's colour.array (scene_array); else the array the run
/// coloured by (RunOutput::colour_array). Empty: the bubbles' scalar.
std::string output_colour_array(const CommandOptions& options, bool have_scene,
                                const std::string& scene_array, const RunOutput& run);

/// The path of `program` on PATH (an executable regular file), or "" when there is none.
std::string find_program(const std::string& program);
/// Encodes DIR/frame_00000.png, ... as `video` with ffmpeg (`fps` frames a second, yuv420p,
/// the size padded to even): runs it without a shell. Throws Error when ffmpeg is not on PATH
/// (naming the Debian package) or fails (its exit status).
void write_video(const std::string& frames_dir, const std::string& video, int fps);

/// `bubbles view`: the interactive window (window.h). Returns 0 on a normal close, 2 when the
/// script failed (its message on stderr).
int run_view(const CommandOptions& options, const SceneFileLoader& load);
int run_view(const std::vector<std::string>& args, const SceneFileLoader& load);

}  // namespace bubbles::viewer
