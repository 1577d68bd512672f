// The bundled scenes of data/scenes/ (the paper's experiments, docs/experiments.md) run through
// the `bubbles` executable with short step counts, and their outputs have the properties each
// figure is about. Plus an interrupted run (SIGINT) that must leave only complete files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/base64.h"
#include "tests/support/run_cli.h"

namespace fs = std::filesystem;

namespace {

using Result = bubbles::testing::CliResult;
Result run(const std::string& args) {
  return bubbles::testing::run_cli(args);
}

std::string scene(const std::string& name) {
  return std::string(BUBBLES_SOURCE_DIR) + "/data/scenes/" + name + ".json";
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("bubbles_scene_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs a bundled scene into a fresh directory; fails the test unless it exits 0.
fs::path run_scene(const std::string& name, const std::string& options) {
  const fs::path d = temp_dir(name);
  const Result r = run("run " + scene(name) + " --out " + d.string() + " --quiet " + options);
  EXPECT_EQ(r.code, 0) << name << ": " << r.out;
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count_files(const fs::path& d, const std::string& prefix, const std::string& ext) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string f = e.path().filename().string();
    n += f.rfind(prefix, 0) == 0 && e.path().extension() == ext;
  }
  return n;
}

int count_events(const fs::path& d, const std::string& kind) {
  std::ifstream in(d / "events.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find("\"kind\":\"" + kind + "\"") != std::string::npos;
  return n;
}

// The last row of summary.csv by column name.
std::map<std::string, double> last_summary(const fs::path& d) {
  std::ifstream in(d / "summary.csv");
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::map<std::string, double> row;
  std::stringstream hs(header), ls(last);
  std::string name, value;
  while (std::getline(hs, name, ',') && std::getline(ls, value, ',')) row[name] = std::stod(value);
  return row;
}

// The files a .pvd lists.
std::set<std::string> pvd_files(const fs::path& pvd) {
  const std::string text = read(pvd);
  std::set<std::string> out;
  const std::regex file_attr("file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), file_attr);
       it != std::sregex_iterator(); ++it)
    out.insert((*it)[1]);
  return out;
}

std::set<std::string> files_with(const fs::path& d, const std::string& prefix,
                                 const std::string& ext) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) == 0 && e.path().extension() == ext) out.insert(f);
  }
  return out;
}

// A binary or ASCII PLY of triangles is complete: the header's vertex and face counts match the
// body (binary: the exact file size; ASCII: the number of lines). Returns "" or what is wrong.
std::string check_ply(const fs::path& p, long* vertices = nullptr) {
  const std::string data = read(p);
  const std::size_t end = data.find("end_header\n");
  if (data.rfind("ply\n", 0) != 0 || end == std::string::npos) return "no PLY header";
  std::istringstream header(data.substr(0, end));
  std::string line, element;
  long nv = -1, nf = -1, vertex_bytes = 0, face_bytes = 1 + 3 * 4;  // uchar + 3 int
  bool binary = false;
  while (std::getline(header, line)) {
    std::istringstream w(line);
    std::string a, b, c;
    w >> a >> b >> c;
    if (a == "format") binary = b == "binary_little_endian";
    if (a == "element") {
      element = b;
      (b == "vertex" ? nv : nf) = std::stol(c);
    }
    if (a == "property" && element == "vertex" && b != "list")
      vertex_bytes += (b == "uchar" || b == "char") ? 1 : (b == "double" ? 8 : 4);
    if (a == "property" && element == "face" && b == "list" &&
        line.find("texcoord") != std::string::npos)
      face_bytes += 1 + 6 * 4;  // uchar count + 6 float wedge coordinates
  }
  if (vertices) *vertices = nv;
  if (nv <= 0 || nf <= 0) return "no vertices or faces in the header";
  const long body = static_cast<long>(data.size() - end - std::strlen("end_header\n"));
  if (binary) {
    const long expected = nv * vertex_bytes + nf * face_bytes;
    if (body != expected)
      return "binary body of " + std::to_string(body) + " bytes, header says " +
             std::to_string(expected);
  } else {
    const long lines = std::count(data.begin() + static_cast<long>(end), data.end(), '\n') - 1;
    if (lines != nv + nf)
      return "ASCII body of " + std::to_string(lines) + " lines, header says " +
             std::to_string(nv + nf);
  }
  return "";
}

// A .vtp with inline base64 arrays is complete: every array's text is exactly as long as its
// UInt64 byte count says, the Points array holds 3 doubles per NumberOfPoints, and the file ends
// with "</VTKFile>".
std::string check_vtp(const fs::path& p) {
  const std::string data = read(p);
  if (data.rfind("<?xml", 0) != 0) return "no VTK XML header";
  std::smatch m;
  if (!std::regex_search(data, m, std::regex("NumberOfPoints=\"(\\d+)\"")))
    return "no NumberOfPoints";
  const long points = std::stol(m[1]);
  int arrays = 0;
  // Found by hand: std::regex recurses per character and overflows the stack on long arrays.
  for (std::size_t at = data.find("<DataArray"); at != std::string::npos;
       at = data.find("<DataArray", at + 1)) {
    const std::size_t open_end = data.find('>', at);
    const std::size_t close = data.find("</DataArray>", at);
    if (open_end == std::string::npos || close == std::string::npos) return "an array is cut short";
    const std::string tag = data.substr(at, open_end - at);
    const std::size_t name_at = tag.find("Name=\"");
    const std::string name =
        name_at == std::string::npos
            ? "?"
            : tag.substr(name_at + 6, tag.find('"', name_at + 6) - name_at - 6);
    std::string text;
    for (std::size_t i = open_end + 1; i < close; ++i) {
      if (data[i] != ' ' && data[i] != '\n') text += data[i];
    }
    if (text.size() < 12 || text.size() % 4 != 0) return "array " + name + " is cut short";
    std::uint64_t n = 0;
    std::memcpy(&n, bubbles::testing::decode_base64(text.substr(0, 12)).data(), 8);
    if (text.size() != 4 * ((8 + n + 2) / 3))
      return "array " + name + " does not hold its byte count";
    if (name == "Points" && static_cast<long>(n) != 24 * points)
      return "Points array of " + std::to_string(n) + " bytes for " + std::to_string(points);
    ++arrays;
  }
  if (arrays == 0) return "no complete array";
  if (data.size() < 11 || data.compare(data.size() - 11, 11, "</VTKFile>\n") != 0)
    return "no </VTKFile> at the end";
  return "";
}

// Every .vtp and .ply in d is complete, no temporary is left, and bubbles.pvd lists exactly the
// bubbles_*.vtp files present.
void expect_complete_outputs(const fs::path& d) {
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string f = e.path().filename().string();
    EXPECT_EQ(f.find("bubbles-tmp-"), std::string::npos) << "temporary left: " << f;
    if (e.path().extension() == ".vtp") {
      EXPECT_EQ(check_vtp(e.path()), "") << f;
    }
    if (e.path().extension() == ".ply") {
      EXPECT_EQ(check_ply(e.path()), "") << f;
    }
  }
  EXPECT_EQ(pvd_files(d / "bubbles.pvd"), files_with(d, "bubbles_", ".vtp"));
}

}  // namespace

TEST(Scenes, Fig01SplineLeavesTheConcaveCellTheBubbleDoesNot) {
  const fs::path d = run_scene("fig01-concave-cell", "");
  for (const char* f : {"bubbles_00000.ply", "bubbles_00000.off", "bubbles_00000.vtp",
                        "spline_00000.ply", "spline_reference.csv"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  // spline_reference.csv: step,bubble,name,vertices,vertices_outside,...
  std::ifstream csv(d / "spline_reference.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  std::vector<std::string> cols;
  std::stringstream rs(row);
  for (std::string c; std::getline(rs, c, ',');) cols.push_back(c);
  ASSERT_GE(cols.size(), 5u) << row;
  EXPECT_EQ(std::stoi(cols[3]), 386);  // depth 3 Catmull-Clark: 6 * 64 + 2 vertices
  EXPECT_GT(std::stoi(cols[4]), 0) << row;
  const std::string cell = std::string(BUBBLES_SOURCE_DIR) + "/data/cells/fig01-concave.txt";
  const Result bubble =
      run("verify " + (d / "bubbles_00000.ply").string() + " --cell-file " + cell);
  EXPECT_EQ(bubble.code, 0) << bubble.out;
  EXPECT_NE(bubble.out.find("valid: contained"), std::string::npos) << bubble.out;
  const Result spline = run("verify " + (d / "spline_00000.ply").string() + " --cell-file " + cell);
  EXPECT_EQ(spline.code, 2) << spline.out;
  EXPECT_NE(spline.out.find("vertices outside " + cols[4]), std::string::npos) << spline.out;
  expect_complete_outputs(d);
}

TEST(Scenes, Fig03TexturedBubbleHasTextureCoordinatesAndKeepsItsVolume) {
  const fs::path d = run_scene("fig03-textured", "--steps 40 --every 20");
  EXPECT_EQ(count_files(d, "bubbles_", ".ply"), 3);
  EXPECT_EQ(count_files(d, "bubbles_", ".vtp"), 3);
  const std::string ply = read(d / "bubbles_00040.ply");
  // The checker's coordinates per face corner: the bubble stays one closed surface.
  EXPECT_NE(ply.find("property list uchar float texcoord\n"), std::string::npos);
  EXPECT_NE(ply.find("element vertex 386\n"), std::string::npos);
  // trace(A) = 0: the volume is conserved (RK4, dt 0.02).
  EXPECT_NEAR(last_summary(d)["total_volume"], 0.125, 1e-6);
  EXPECT_TRUE(fs::exists(d / "tube_4_0.ply"));
  expect_complete_outputs(d);
}

TEST(Scenes, Fig04ErodesAgainstTheSphereWithoutSplitting) {
  const fs::path d = run_scene("fig04-erosion", "--steps 100");
  EXPECT_GT(count_events(d, "erode"), 10);
  EXPECT_EQ(count_events(d, "split"), 0);
  auto s = last_summary(d);
  EXPECT_EQ(s["alive"], 1);
  EXPECT_LT(s["total_volume"], 0.064 * 0.95);  // eroded: smaller than the 0.4^3 seed
  EXPECT_EQ(count_files(d, "bubbles_", ".ply"), 11);
  expect_complete_outputs(d);
}

TEST(Scenes, Fig07SplitsIntoTwoAtTheCylinder) {
  const fs::path d = run_scene("fig07-split", "--steps 80");
  const std::string events = read(d / "events.jsonl");
  EXPECT_TRUE(std::regex_search(
      events, std::regex("\"kind\":\"split\"[^\\n]*\"children\":\\[\\d+,\\d+\\]")))
      << events;
  EXPECT_EQ(last_summary(d)["alive"], 2);
  expect_complete_outputs(d);
}

TEST(Scenes, Fig10WritesStreamlinesRibbonsAndTube) {
  const fs::path d = run_scene("fig10-traces", "--steps 40");
  for (const char* f : {"streamlines_0.vtp", "ribbon_0_1_0.ply", "ribbon_0_1_0.vtp",
                        "ribbon_1_2_0.ply", "ribbon_1_2_0.vtp", "tube_4_0.ply", "tube_4_0.vtp"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  // Four streamlines of 41 points each; a ribbon of 41 point pairs.
  const std::string sl = read(d / "streamlines_0.vtp");
  EXPECT_NE(sl.find("NumberOfPoints=\"164\""), std::string::npos);
  EXPECT_NE(sl.find("NumberOfLines=\"4\""), std::string::npos);
  long ribbon_vertices = 0;
  EXPECT_EQ(check_ply(d / "ribbon_0_1_0.ply", &ribbon_vertices), "");
  EXPECT_EQ(ribbon_vertices, 82);
  expect_complete_outputs(d);
}

TEST(Scenes, Fig12WingRakeSplitsAndErodes) {
  const fs::path d = run_scene("fig12-wing", "--every 20");
  EXPECT_EQ(count_events(d, "seed"), 3);
  EXPECT_GE(count_events(d, "split"), 1);
  EXPECT_GE(count_events(d, "erode"), 1);
  EXPECT_EQ(count_files(d, "bubbles_", ".vtp"), 11);
  expect_complete_outputs(d);
}

TEST(Scenes, Fig13And15BreakOnlyWithBreakOn) {
  const fs::path off = run_scene("fig13-vortical", "--steps 200 --every 100");
  const fs::path on = run_scene("fig15-vortical-break", "--steps 200 --every 100");
  EXPECT_EQ(count_events(off, "break"), 0);
  EXPECT_EQ(last_summary(off)["alive"], 1);
  EXPECT_GT(count_events(on, "break"), 0);
  EXPECT_GT(last_summary(on)["alive"], 1);
  // Divergence-free: breaking conserves the total volume, as does the single bubble.
  EXPECT_NEAR(last_summary(off)["total_volume"], 0.125, 1e-6);
  // fig15's differential swirl is nonlinear across the bubble: the straight-edged cells of the
  // advected corners lose volume at O(size^2) (measured 3.2% at step 200, 4.3% at 500).
  EXPECT_NEAR(last_summary(on)["total_volume"], 0.125, 0.05 * 0.125);
  EXPECT_LT(last_summary(on)["total_volume"], 0.125);
  EXPECT_TRUE(fs::exists(off / "streamlines_0.vtp"));
  expect_complete_outputs(off);
  expect_complete_outputs(on);
}

TEST(Scenes, RealDataScenesRun) {
  struct Case {
    const char* name;
    const char* options;
    int files, alive;
  };
  for (const Case& c :
       {Case{"real-bluntfin", "--steps 100", 6, 6}, Case{"real-combustor", "--steps 100", 6, 6},
        Case{"real-carotid", "--steps 50", 6, 6}}) {
    const fs::path d = run_scene(c.name, c.options);
    EXPECT_EQ(count_files(d, "bubbles_", ".ply"), c.files) << c.name;
    EXPECT_EQ(count_files(d, "bubbles_", ".vtp"), c.files) << c.name;
    auto s = last_summary(d);
    EXPECT_EQ(s["alive"], c.alive) << c.name;
    EXPECT_EQ(s["seed"], 6) << c.name;
    expect_complete_outputs(d);
  }
}

TEST(Scenes, GridSeedScalesAndWarningsAreSummarised) {
  // grid-rankine: 4 x 4 x 4 bubbles from one seed entry; the cells near the vortex core shear
  // until they are not star-shaped, which the run reports once, with a count, even with --quiet.
  const fs::path d = temp_dir("grid-rankine");
  const Result r = run("run " + scene("grid-rankine") + " --out " + d.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  auto s = last_summary(d);
  EXPECT_EQ(s["seed"], 64);
  EXPECT_EQ(s["bubbles_ever"], 64);
  EXPECT_EQ(s["alive"], 64);
  const int warned = count_events(d, "surface_warning");
  EXPECT_GT(warned, 0);
  EXPECT_LT(warned, 64);  // the outer bubbles turn almost rigidly
  const std::string line = "bubbles run: warnings: " + std::to_string(warned) +
                           " bubbles had a cell that is not star-shaped at some step (no valid "
                           "surface: their control surface was written; see summary.csv "
                           "surface_warnings and the surface_warning events in events.jsonl)\n";
  EXPECT_EQ(r.out, line);  // --quiet: the warnings line and nothing else
  const std::string events = read(d / "events.jsonl");
  EXPECT_TRUE(
      std::regex_search(events, std::regex("\"kind\":\"seed\"[^\\n]*\"name\":\"g\\[3,3,3\\]\"")))
      << events.substr(0, 400);
  EXPECT_TRUE(std::regex_search(
      events, std::regex("\"kind\":\"surface_warning\",\"step\":\\d+,[^\\n]*"
                         "\"name\":\"g\\[\\d,\\d,\\d\\]\"[^\\n]*\"warning\":\"not_star_shaped\"")));
  expect_complete_outputs(d);
}

// SIGINT, SIGTERM and SIGHUP alike: the run stops between steps with exit 128 + the signal,
// every file left is complete, the .pvd lists exactly the .vtp files, and no temporary is left.
class SceneStopSignal : public ::testing::TestWithParam<int> {};

TEST_P(SceneStopSignal, LeavesOnlyCompleteFilesAndAMatchingPvd) {
  const int signal = GetParam();
  const fs::path d = temp_dir("signal" + std::to_string(signal));
  const std::string scene_file = scene("fig15-vortical-break");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) {
      dup2(fileno(null), STDOUT_FILENO);
      dup2(fileno(null), STDERR_FILENO);
    }
    execl(BUBBLES_EXE, BUBBLES_EXE, "run", scene_file.c_str(), "--out", d.c_str(), "--steps",
          "100000", "--every", "5", "--threads", "1", nullptr);
    _exit(127);
  }
  // A failed assertion must not leave the run writing step files until the disk is full.
  struct Reap {
    pid_t pid;
    bool done = false;
    ~Reap() {
      if (!done) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  } reap{pid};
  // Wait until a few steps are written (and the bubbles have started breaking), then stop it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && count_files(d, "bubbles_", ".vtp") < 40)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(kill(pid, signal), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  reap.done = true;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
  const int vtp = count_files(d, "bubbles_", ".vtp");
  EXPECT_GE(vtp, 40);
  EXPECT_EQ(count_files(d, "bubbles_", ".ply"), vtp);
  expect_complete_outputs(d);
  // The summary has one row per output step written.
  std::ifstream csv(d / "summary.csv");
  int rows = -1;  // the header
  for (std::string line; std::getline(csv, line);) rows += !line.empty();
  EXPECT_EQ(rows, vtp);
  if (signal != SIGINT) return;

  // The completeness checks themselves catch a file cut short.
  for (const char* f : {"bubbles_000010.vtp", "bubbles_000010.ply"}) {  // 100000 steps: 6 digits
    const std::string whole = read(d / f);
    const fs::path cut = d / (std::string("cut_") + f);
    std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() - 100);
    EXPECT_NE(fs::path(f).extension() == ".vtp" ? check_vtp(cut) : check_ply(cut), "") << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, SceneStopSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return i.param == SIGINT    ? "SIGINT"
                                  : i.param == SIGTERM ? "SIGTERM"
                                                       : "SIGHUP";
                         });
