#pragma once
#include <map>
#include <string>
#include <vector>

namespace bubbles::apps {

/// Options of a subcommand: --name value pairs and --flags. Values are checked by the command;
/// an option the command does not know is an error naming it.
class Args {
 public:
  static Args parse(int argc, char** argv);
  bool flag(const std::string& name);
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string str(const std::string& name, const std::string& fallback);
  int integer(const std::string& name, int fallback, int lo, int hi);
  double number(const std::string& name, double fallback, double lo, double hi);
  std::vector<std::string> positional;
  /// Throws InvalidInput naming the first option that no accessor asked for.
  void reject_unknown(const std::string& command) const;

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> flags_;
  std::map<std::string, bool> used_;
};

int run_surface(Args& args);
int run_verify(Args& args);
int run_fairing_study(Args& args);
/// `bubbles run SCENE --out DIR` (apps/run_command.cpp).
int run_run(Args& args);
/// `bubbles render` / `bubbles view` (apps/view_command.cpp): the viewer parses its own
/// options from the words after the command.
int run_render_command(int argc, char** argv);
int run_view_command(int argc, char** argv);

}  // namespace bubbles::apps
