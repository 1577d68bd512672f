#include "viewer/script.h"

#include <cstdlib>
#include <sstream>

#include "geometry/exceptions.h"

namespace bubbles::viewer {
namespace {

bool to_int(const std::string& s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < 0 || v > 1000000000) return false;
  out = static_cast<int>(v);
  return true;
}

bool to_double(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}

}  // namespace

std::vector<ScriptCommand> parse_script(const std::string& text) {
  std::vector<ScriptCommand> out;
  std::string item;
  std::vector<std::string> items;
  for (const char c : text) {
    if (c == ';' || c == '\n') {
      items.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  items.push_back(item);
  for (const std::string& raw : items) {
    std::istringstream in(raw);
    ScriptCommand cmd;
    if (!(in >> cmd.verb)) continue;  // empty command
    for (std::string w; in >> w;) cmd.args.push_back(w);
    const std::string where = "script command " + std::to_string(out.size() + 1) + " '" + raw + "'";
    const auto need = [&](std::size_t n) {
      if (cmd.args.size() != n) {
        throw InvalidInput(where + ": expected " + std::to_string(n) + " argument(s)");
      }
    };
    if (cmd.verb == "wait" || cmd.verb == "step") {
      need(1);
      if (!to_int(cmd.args[0], cmd.count)) {
        throw InvalidInput(where + ": '" + cmd.args[0] + "' is not a non-negative integer");
      }
    } else if (cmd.verb == "key" || cmd.verb == "screenshot") {
      need(1);
    } else if (cmd.verb == "sync" || cmd.verb == "quit") {
      need(0);
    } else if (cmd.verb == "click" || cmd.verb == "move") {
      need(cmd.verb == "click" ? 2 : 4);
      std::size_t first = 0;
      if (cmd.verb == "move") {
        if (!to_int(cmd.args[0], cmd.count)) {
          throw InvalidInput(where + ": seed index '" + cmd.args[0] + "' is not an integer");
        }
        first = 1;
      }
      for (std::size_t i = first; i < cmd.args.size(); ++i) {
        double v = 0;
        if (!to_double(cmd.args[i], v)) {
          throw InvalidInput(where + ": '" + cmd.args[i] + "' is not a number");
        }
        cmd.numbers.push_back(v);
      }
    } else {
      throw InvalidInput(where + ": unknown command '" + cmd.verb +
                         "' (expected wait, key, step, sync, screenshot, click, move or quit)");
    }
    out.push_back(std::move(cmd));
  }
  return out;
}

}  // namespace bubbles::viewer
