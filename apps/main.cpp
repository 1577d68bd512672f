// bubbles: command-line front end. Subcommands: surface, verify, fairing-study, run, render,
// view; `bubbles help [COMMAND]` and `bubbles --version`.
// Exit codes: 0 success, 1 bad input (message names the argument or file), 2 the result failed
// verification or the run failed.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "apps/commands.h"
#include "geometry/exceptions.h"

namespace {

const char* kUsage =
    "usage: bubbles <command> [options]\n"
    "\n"
    "commands:\n"
    "  surface        build a bubble surface of one cell, print metrics and verdict, export it\n"
    "  verify         exact containment / self-intersection report of a mesh against a cell\n"
    "  fairing-study  compare fairing operators over many random cells (CSV + Markdown)\n"
    "  run            simulate a scene file; write PLY/OFF, VTK .vtp + .pvd, summary, events\n"
    "  render         render steps of a scene to PNG without a display (EGL)\n"
    "  view           open a scene in the interactive viewer (playback, seeding, events)\n"
    "\n"
    "  help [COMMAND] this text, or the options of COMMAND\n"
    "\n"
    "`bubbles <command> --help` describes each command's options; `bubbles --version` prints\n"
    "the version.\n";

int dispatch(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 1 : 0;
  }
  if (!std::strcmp(argv[1], "--version") || !std::strcmp(argv[1], "version")) {
    std::printf("bubbles %s\n", BUBBLES_VERSION);
    return 0;
  }
  if (!std::strcmp(argv[1], "help")) {
    if (argc < 3) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    // `bubbles help COMMAND` is `bubbles COMMAND --help`.
    char help_flag[] = "--help";
    char* forwarded[] = {argv[0], argv[2], help_flag, nullptr};
    return dispatch(3, forwarded);
  }
  const std::string cmd = argv[1];
  bubbles::apps::Args args;
  try {
    if (cmd == "render") return bubbles::apps::run_render_command(argc - 2, argv + 2);
    if (cmd == "view") return bubbles::apps::run_view_command(argc - 2, argv + 2);
    args = bubbles::apps::Args::parse(argc - 2, argv + 2);
    if (cmd == "surface") return bubbles::apps::run_surface(args);
    if (cmd == "verify") return bubbles::apps::run_verify(args);
    if (cmd == "fairing-study") return bubbles::apps::run_fairing_study(args);
    if (cmd == "run") return bubbles::apps::run_run(args);
    std::cerr << "bubbles: unknown command '" << cmd << "'\n\n" << kUsage;
    return 1;
  } catch (const bubbles::InvalidInput& e) {
    std::cerr << "bubbles " << cmd << ": error: " << e.what() << "\n";
    return 1;
  } catch (const bubbles::IoError& e) {
    std::cerr << "bubbles " << cmd << ": error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bubbles " << cmd << ": failure: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return dispatch(argc, argv);
}
