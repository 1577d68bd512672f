// The `bubbles` command line, run as a user would: exit codes, messages, files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "geometry/surface.h"
#include "geometry/verify.h"
#include "io/mesh_io.h"
#include "tests/support/run_cli.h"

namespace fs = std::filesystem;
using namespace bubbles;

namespace {

using Result = bubbles::testing::CliResult;
Result run(const std::string& args) {
  return bubbles::testing::run_cli(args);
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("bubbles_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::string kCube = "\"0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\"";

}  // namespace

TEST(Cli, HelpForEveryCommand) {
  for (const char* c : {"surface", "verify", "fairing-study"}) {
    const Result r = run(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_TRUE(contains(r.out, "usage: bubbles")) << r.out;
  }
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("").code, 1);
  const Result u = run("frobnicate");
  EXPECT_EQ(u.code, 1);
  EXPECT_TRUE(contains(u.out, "unknown command 'frobnicate'"));
}

TEST(Cli, SurfaceOfTheBundledConcaveCellVerifiesAndRoundTrips) {
  const fs::path d = temp_dir("surface");
  const std::string cell = std::string(BUBBLES_SOURCE_DIR) + "/data/cells/concave.txt";
  const Result r = run("surface --cell-file " + cell + " --out " + (d / "b.ply").string() +
                       " --metrics " + (d / "b.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "valid: contained, no self-intersection")) << r.out;
  EXPECT_TRUE(contains(r.out, "ratio")) << r.out;
  std::ifstream json(d / "b.json");
  std::stringstream js;
  js << json.rdbuf();
  EXPECT_TRUE(contains(js.str(), "\"valid\": true")) << js.str();
  // The exported file verifies too (float64 positions, one vertex per surface point).
  const Result v = run("verify " + (d / "b.ply").string() + " --cell-file " + cell);
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_TRUE(contains(v.out, "386 vertices, 768 triangles")) << v.out;
  // Nothing but the two outputs is left in the folder (no temporaries).
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

// The metrics say which of the stages after the radial smoothing ran (docs/fairing.md,
// "Refinishing" and "The volume floor"), and their flags are range-checked by name.
TEST(Cli, SurfaceMetricsNameTheRefinishingAndTheVolumeFloor) {
  const fs::path d = temp_dir("refinish");
  const auto metrics = [&](const std::string& flags) {
    const fs::path json = d / "m.json";
    const Result r = run("surface --preset twisted --uniform --metrics " + json.string() + " " +
                         flags);
    EXPECT_EQ(r.code, 0) << flags << ": " << r.out;
    std::ifstream in(json);
    std::stringstream js;
    js << in.rdbuf();
    return js.str();
  };
  EXPECT_TRUE(contains(metrics("--refinish-threshold 0"), "\"refinish_rounds\": 1"));
  EXPECT_TRUE(contains(metrics("--refinish-rounds 0"), "\"refinish_rounds\": 0"));
  EXPECT_TRUE(contains(metrics("--radial-volume-floor 0.99"), "\"volume_floor\": true"));
  EXPECT_TRUE(contains(metrics("--radial-volume-floor 0"), "\"volume_floor\": false"));
  for (const char* bad : {"--refinish-threshold 180", "--radial-volume-floor 1",
                          "--radial-volume-weight-floor -1"}) {
    const Result r = run(std::string("surface --preset twisted ") + bad);
    EXPECT_NE(r.code, 0) << bad;
    const std::string flag = std::string(bad).substr(2, std::string(bad).find(' ') - 2);
    EXPECT_TRUE(contains(r.out, flag)) << bad << ": " << r.out;
  }
}

TEST(Cli, SurfaceOptionsAndFormats) {
  const fs::path d = temp_dir("formats");
  for (const char* op : {"none", "umbrella", "curvature-weighted"}) {
    const std::string out = (d / (std::string(op) + ".off")).string();
    const Result r = run(std::string("surface --preset twisted --depth 1 --uniform --fairing ") +
                         op + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    const io::MeshData m = io::read_mesh(out);
    EXPECT_EQ(m.triangles.size(), 192u);
  }
  const Result r = run("surface --preset random --seed 9 --depth 3 --uniform --final-iterations 3");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "3072 triangles")) << r.out;
  // Without --uniform the default refines the twisted cell where it bends, within twice the
  // uniform count, and the file holds the refined surface; fairing none stays uniform.
  const std::string out = (d / "default.off").string();
  const Result a = run("surface --preset twisted --depth 1 --out " + out);
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_TRUE(contains(a.out, " adaptive,")) << a.out;
  const std::size_t refined = io::read_mesh(out).triangles.size();
  EXPECT_GT(refined, 192u);
  EXPECT_LE(refined, 384u);
  const Result n = run("surface --preset twisted --depth 1 --fairing none --out " + out);
  ASSERT_EQ(n.code, 0) << n.out;
  EXPECT_EQ(io::read_mesh(out).triangles.size(), 192u);
  // Depth 0 with the default (adaptive) options is the control mesh; --adaptive there, and
  // --adaptive with --uniform, are refused (Cli.BadInputGivesAClearErrorAndExitCode1).
  EXPECT_EQ(run("surface --depth 0").code, 0);
}

TEST(Cli, VerifyCatchesAPlantedViolation) {
  // A depth-1 bubble of the cube with one vertex pushed far out of the cell.
  const fs::path d = temp_dir("planted");
  geometry::SurfaceOptions o;
  o.depth = 1;
  geometry::Surface s = geometry::make_surface(geometry::unit_cube(), o);
  s.positions[0] = geometry::Vec3(-1, -1, -1);
  io::ExportOptions eo;
  eo.tex_coords = false;
  io::write_surface((d / "bad.off").string(), geometry::surface_topology(1), s.positions, eo);
  const Result r = run("verify " + (d / "bad.off").string() + " --cell " + kCube);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "vertices outside 1")) << r.out;
  EXPECT_TRUE(contains(r.out, "outside: vertex 0")) << r.out;
}

TEST(Cli, BadInputGivesAClearErrorAndExitCode1) {
  const fs::path d = temp_dir("bad");
  struct Case {
    std::string args, message;
  };
  std::ofstream(d / "garbage.ply") << "this is not a mesh\n";
  std::ofstream(d / "short.txt") << "0 0 0 1 0 0\n";
  const std::vector<Case> cases = {
      {"surface --cell \"0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 zero 1 1\"",
       "--cell: number 22 (a 4-character token) is not a number"},
      {"surface --cell \"1 2 3\"", "expected 24 numbers"},
      {"surface --uniform --adaptive", "--adaptive and --uniform: give one of them"},
      {"surface --adaptive --depth 0", "--adaptive needs --depth 1 or more"},
      {"surface --cell-file " + (d / "short.txt").string(), "short.txt: expected 24 numbers"},
      {"surface --cell-file " + (d / "missing.txt").string(), "missing.txt"},
      {"surface --cell \"0 0 0 0 1 0 1 1 0 1 0 0 0 0 1 0 1 1 1 1 1 1 0 1\"", "inverted cell"},
      {"surface --preset cube --depth 9", "--depth 9 is out of range"},
      {"surface --preset cube --fairing loop", "unknown fairing operator 'loop'"},
      {"surface --preset cube --colour red", "unknown option --colour"},
      {"surface --preset cube --out " + (d / "x.stl").string(), "x.stl"},
      {"verify " + (d / "garbage.ply").string() + " --preset cube", "garbage.ply"},
      {"verify --preset cube", "exactly one mesh file"},
      {"fairing-study --cells 0 --out x.csv", "--cells 0 is out of range"},
      {"fairing-study --cells 2", "needs --out"},
      {"fairing-study --cells 2 --kinds slab,wedge --out x.csv",
       "--kinds 'slab,wedge': 'wedge' is not a cell kind"},
      {"fairing-study --cells 2 --max-triangles -4 --out x.csv", "--max-triangles -4"},
      {"fairing-study --cells 1 --depths 1 --max-triangles 100 --out x.csv",
       "adaptive max_triangles 100 is neither 0"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.out;
    EXPECT_TRUE(contains(r.out, c.message)) << c.args << "\n" << r.out;
  }
  // No output was left behind by the failed export.
  EXPECT_FALSE(fs::exists(d / "x.stl"));
}

TEST(Cli, FairingStudyWritesATableForEveryOperatorDepthAndKind) {
  const fs::path d = temp_dir("study");
  const Result r =
      run("fairing-study --cells 3 --seed 4 --depths 1,2 --out " + (d / "t.csv").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(d / "t.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_TRUE(contains(header, "containment_rate"));
  EXPECT_TRUE(contains(header, "hausdorff_to_loop_limit"));
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    // Our operators are contained in every cell: the fifth column is 1.
    std::stringstream ss(line);
    std::string cell;
    for (int i = 0; i < 5; ++i) std::getline(ss, cell, ',');
    EXPECT_EQ(cell, "1") << line;
  }
  EXPECT_EQ(rows, 5 * 2 * 9);  // 5 configurations (the last adaptive), 2 depths, 9 kinds
  EXPECT_TRUE(fs::exists(d / "t.md"));
}

TEST(Cli, FairingStudyTakesKindsAndTheAdaptiveRowsOptions) {
  const fs::path d = temp_dir("study-kinds");
  // A budget of the uniform count (192 at depth 1) leaves no room to refine: the adaptive rows
  // are then the uniform rows to the digit (same cells, same surfaces), timings aside.
  const Result r =
      run("fairing-study --cells 2 --seed 3 --depths 1 --kinds slab,reflex "
          "--max-triangles 192 --out " +
          (d / "t.csv").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(d / "t.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::string> by_row;  // "operator kind" -> the columns but the timing
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    ASSERT_EQ(cols.size(), 19u) << line;
    EXPECT_TRUE(cols[2] == "slab" || cols[2] == "reflex") << line;
    cols[14].clear();  // us_per_bubble
    std::string rest;
    for (std::size_t i = 1; i < cols.size(); ++i) rest += cols[i] + ",";
    by_row[cols[0] + " " + cols[2]] = rest;
  }
  EXPECT_EQ(rows, 5 * 2);
  for (const char* kind : {"slab", "reflex"}) {
    ASSERT_TRUE(by_row.count(std::string("adaptive ") + kind));
    EXPECT_EQ(by_row[std::string("adaptive ") + kind], by_row[std::string("uniform ") + kind])
        << kind;
  }
}
