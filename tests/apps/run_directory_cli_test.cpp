// `bubbles run` owns its output directory, tested through the program as a careful user would:
// a second run into a busy directory refuses naming the holder, a rerun removes exactly the
// earlier run's files (also after a different scene), a run stops when no bubble is left, a full
// disk is refused before the run with the sizes, and other user-facing promises of the CLI
// (--version, help, render --step past the end, a FIFO as input).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "tests/support/run_cli.h"

namespace {

namespace fs = std::filesystem;
using bubbles::testing::run_cli;

std::string scene(const std::string& name) {
  return std::string(BUBBLES_SOURCE_DIR) + "/data/scenes/" + name + ".json";
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("bubbles_rundir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::set<std::string> names(const fs::path& d) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d, ec)) out.insert(e.path().filename().string());
  return out;  // empty while the directory does not exist yet
}

int count(const fs::path& d, const std::string& prefix, const std::string& ext) {
  int n = 0;
  for (const auto& f : names(d)) n += f.rfind(prefix, 0) == 0 && fs::path(f).extension() == ext;
  return n;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

pid_t start_long_run(const fs::path& out) {
  const std::string s = scene("fig15-vortical-break");
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) {
      dup2(fileno(null), STDOUT_FILENO);
      dup2(fileno(null), STDERR_FILENO);
    }
    execl(BUBBLES_EXE, BUBBLES_EXE, "run", s.c_str(), "--out", out.c_str(), "--steps", "100000",
          "--every", "5", "--threads", "1", nullptr);
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && count(out, "bubbles_", ".vtp") < 3) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pid;
}

// Kills and reaps a child that a failed assertion would otherwise leave running (it would write
// step files until the disk is full).
struct ChildGuard {
  pid_t pid;
  bool reaped = false;
  ~ChildGuard() {
    if (pid > 0 && !reaped) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

TEST(RunDirectory, ASecondRunIntoABusyDirectoryRefusesNamingTheHolder) {
  const fs::path d = fresh("busy");
  const pid_t first = start_long_run(d / "out");
  ChildGuard guard{first};
  ASSERT_GT(first, 0);
  const auto second =
      run_cli("run " + scene("fig03-textured") + " --out " + (d / "out").string() + " --quiet");
  EXPECT_EQ(second.code, 1) << second.out;
  EXPECT_TRUE(
      contains(second.out, "in use by another bubbles run (pid " + std::to_string(first) + ")"))
      << second.out;
  ASSERT_EQ(kill(first, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, 0), first);
  guard.reaped = true;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGTERM);
  // Once the first has ended (by a signal here), the directory is free again.
  const auto third = run_cli("run " + scene("fig03-textured") + " --out " + (d / "out").string() +
                             " --quiet --steps 20");
  EXPECT_EQ(third.code, 0) << third.out;
  fs::remove_all(d);
}

TEST(RunDirectory, ARerunRemovesExactlyTheEarlierRunsFilesAlsoAfterAnotherScene) {
  const fs::path d = fresh("rerun");
  const fs::path out = d / "out";
  auto r = run_cli("run " + scene("fig10-traces") + " --out " + out.string() +
                   " --quiet --steps 80 --every 10");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(count(out, "bubbles_", ".ply"), 9);
  ASSERT_GT(count(out, "streamlines_", ".vtp"), 0);
  std::ofstream(out / "my_notes.txt") << "a user's file";
  r = run_cli("run " + scene("fig03-textured") + " --out " + out.string() +
              " --quiet --steps 20 --every 10");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(count(out, "bubbles_", ".ply"), 3);
  EXPECT_EQ(count(out, "bubbles_", ".vtp"), 3);
  EXPECT_EQ(count(out, "streamlines_", ".vtp"), 0);  // the other scene's traces are gone
  EXPECT_EQ(count(out, "ribbon_", ".ply"), 0);
  EXPECT_TRUE(fs::exists(out / "my_notes.txt"));
  EXPECT_FALSE(fs::exists(out / "bubbles_00030.ply"));
  // What is left is this run's files (as its manifest lists them), the user's and the bookkeeping.
  std::set<std::string> listed;
  std::ifstream manifest(out / ".bubbles-manifest");
  for (std::string line; std::getline(manifest, line);) {
    if (!line.empty() && line[0] != '#') listed.insert(line);
  }
  for (const auto& f : names(out)) {
    if (f == "my_notes.txt" || f == ".bubbles-manifest" || f == ".bubbles-lock") continue;
    EXPECT_TRUE(listed.count(f)) << f << " is not in the manifest";
  }
}

TEST(RunDirectory, TheRunStopsWhenNoBubbleIsLeft) {
  const fs::path d = fresh("extinct");
  // A uniform stream along +x through a 3x3x3 grid: the bubble leaves through x = 2.
  std::ofstream grid(d / "grid.vtk");
  grid
      << "# vtk DataFile Version 3.0\nuniform\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 3 3\n"
         "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 27\nVECTORS v double\n";
  for (int i = 0; i < 27; ++i) grid << "1 0 0\n";
  grid.close();
  std::ofstream(d / "leave.json") << R"({"field": {"type": "vtk", "file": "grid.vtk"},
             "seeds": [{"type": "box", "name": "b", "centre": [1.5, 1, 1], "size": [0.2, 0.2, 0.2]}],
             "integration": {"method": "rk4", "dt": 0.01, "steps": 5000},
             "output": {"formats": ["vtp"], "every": 1}})";
  const auto r = run_cli("run " + (d / "leave.json").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "no bubble left after step")) << r.out;
  const int written = count(d / "out", "bubbles_", ".vtp");
  EXPECT_GT(written, 30);
  EXPECT_LT(written, 100);  // about 40 steps to leave, not 5000 empty ones
}

TEST(RunDirectory, AUsersFileInTheOutputDirectoryIsNeverReplaced) {
  const fs::path d = fresh("foreign");
  fs::create_directories(d);
  { std::ofstream(d / "summary.csv") << "my own notes\n"; }
  const auto r =
      run_cli("run " + scene("fig03-textured") + " --out " + d.string() + " --quiet --steps 4");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "summary.csv' exists and no earlier bubbles run wrote it")) << r.out;
  std::ifstream in(d / "summary.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "my own notes");
  for (const auto& f : names(d)) {  // nothing of the run but its bookkeeping
    EXPECT_TRUE(f == "summary.csv" || f == ".bubbles-lock" || f == ".bubbles-manifest") << f;
  }
}

TEST(RunDirectory, AFullDiskIsRefusedBeforeTheRunWithTheSizes) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const fs::path d = fresh("full");
  const fs::path mnt = d / "small";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") != 0) GTEST_SKIP() << "no tmpfs";
  const auto r = run_cli("run " + scene("fig15-vortical-break") + " --out " +
                         (mnt / "out").string() + " --quiet --every 1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "out of disk space")) << r.out;
  EXPECT_TRUE(contains(r.out, "KiB are free")) << r.out;  // the sizes, in readable units
  // Nothing but the run's bookkeeping was created (the write error itself, ENOSPC with the
  // system's reason and no file left, is tested in tests/io/run_directory_test.cpp).
  for (const auto& f : names(mnt / "out")) {
    EXPECT_TRUE(f == ".bubbles-lock" || f == ".bubbles-manifest") << f;
  }
  ::umount(mnt.c_str());
}

TEST(Cli, VersionHelpAndRenderPastTheEnd) {
  const auto v = run_cli("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_TRUE(contains(v.out, "bubbles 0.")) << v.out;
  const auto h = run_cli("help");
  EXPECT_EQ(h.code, 0);
  EXPECT_TRUE(contains(h.out, "commands:")) << h.out;
  const auto hr = run_cli("help run");
  EXPECT_EQ(hr.code, 0);
  EXPECT_TRUE(contains(hr.out, "usage: bubbles run")) << hr.out;
  const fs::path d = fresh("render");
  const auto r = run_cli("render " + scene("fig03-textured") + " --step 100000 --out " +
                         (d / "x.png").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "beyond the run's last step 300")) << r.out;
  EXPECT_FALSE(fs::exists(d / "x.png"));
}

TEST(Cli, AFifoAsInputIsRefusedNotReadForever) {
  const fs::path d = fresh("fifo");
  ASSERT_EQ(::mkfifo((d / "scene.json").c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_cli("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "not a regular file")) << r.out;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

TEST(Cli, ErrorsNameTheFileButDoNotQuoteItsContents) {
  const fs::path d = fresh("secret");
  std::ofstream(d / "secret.vtk") << "root:SECRET-TOKEN:0:0\nmore secrets\n";
  std::ofstream(d / "s.json") << R"({"field": {"type": "vtk", "file": "secret.vtk"},
      "seeds": [{"type": "box", "name": "b", "centre": [0, 0, 0], "size": [1, 1, 1]}]})";
  const auto r = run_cli("run " + (d / "s.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "secret.vtk")) << r.out;
  EXPECT_FALSE(contains(r.out, "SECRET-TOKEN")) << r.out;
  std::ofstream(d / "bad.json") << "{\"field\": SECRET-TOKEN}";
  const auto j = run_cli("run " + (d / "bad.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(j.code, 1) << j.out;
  EXPECT_FALSE(contains(j.out, "SECRET-TOKEN")) << j.out;
}

}  // namespace
