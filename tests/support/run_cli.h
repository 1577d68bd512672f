#pragma once
// Runs the `bubbles` executable (BUBBLES_EXE, defined by tests/CMakeLists.txt) with a shell
// argument string, capturing its exit status and its stdout and stderr together.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace bubbles::testing {

struct CliResult {
  int code = -1;    ///< exit status, -1 when it did not exit normally
  std::string out;  ///< stdout and stderr together
};

inline CliResult run_cli(const std::string& args) {
  const std::string cmd = std::string(BUBBLES_EXE) + " " + args + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace bubbles::testing
