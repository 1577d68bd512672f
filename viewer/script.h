#pragma once
// Scripted input for the window (`bubbles view --script "..."`), for tests and demos: commands
// separated by ';' or new lines, run one after the other while the window keeps drawing.
//   wait N            let N frames pass
//   key K             press key K: n / right (step forward), b / left (back), p / space (play /
//                     pause), home (step 0), r (reset camera), t (texture), f (framed),
//                     o (obstacles), l (streamlines), c (next colour scalar), + / - (depth),
//                     q / escape (quit)
//   step N            show step N
//   sync              wait until the shown frame answers the last request (computed, uploaded)
//   screenshot PATH   sync, then write the 3D view (without the panels) to PATH as PNG
//   click X Y         pick the bubble under pixel (X, Y)
//   move I DX DY DZ   move seed I by (DX, DY, DZ) and re-run from step 0
//   quit              close the window (also done at the end of the script)
#include <string>
#include <vector>

namespace bubbles::viewer {

struct ScriptCommand {
  std::string verb;  ///< wait, key, step, sync, screenshot, click, move, quit
  std::vector<std::string> args;
  int count = 0;                ///< wait / step / move's seed index
  std::vector<double> numbers;  ///< click: x y; move: dx dy dz
};

/// Parses a script. Throws InvalidInput naming the command (its position and text) when a verb is
/// unknown or its arguments are missing or malformed.
std::vector<ScriptCommand> parse_script(const std::string& text);

}  // namespace bubbles::viewer
