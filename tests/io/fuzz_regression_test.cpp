// Regression tests for the readers' fuzzing findings (fuzz/ and docs/reliability.md):
// every input kept in tests/io/fuzz_regressions/ is fed to its reader, exactly as its libFuzzer
// target feeds it, and must give the recorded answer: a bubbles::Error whose message contains
// the recorded text, or success. Never a crash, a sanitizer report or another exception type.
// File names: <target>-<what>.<ext>, the target being the fuzz/fuzz_<target>.cpp that found it.
#include <gtest/gtest.h>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "geometry/exceptions.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "io/scene.h"
#include "io/vtk_legacy.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(BUBBLES_SOURCE_DIR) / "tests/io/fuzz_regressions";

struct Kept {
  const char* file;      ///< in tests/io/fuzz_regressions
  const char* expected;  ///< a part of the bubbles::Error's message; nullptr: success
};

// One entry per kept input (docs/reliability.md says what each one found and how it was fixed).
const std::vector<Kept> kKept = {
    // fuzz_off. "OFF\n40403939": OpenMesh reserved 40 million vertices (3.9 GB); now the
    // header check stops it (and ReadMesh::reserve would: see the two crafted files below).
    {"off-vertex-count-oom.off", "bad OFF vertex and face counts"},
    // COFF with float colours 245 and 255: undefined float-to-uchar casts in OpenMesh's
    // color_cast (UBSan); now read, the colours clamped to [0, 1].
    {"off-float-colour-out-of-range.off", nullptr},
    // A face of "0" vertices, then one of 1888832103: OpenMesh read indices forever at the end.
    {"off-face-valence-hang.off", "face 0 has 0 vertices"},
    // Counts on the header line ("NOFF 0 0 0..."), which OpenMesh ignores: it read the next
    // lines as counts and a face of 7777777070 vertices, forever. Found in the 10-minute runs.
    {"off-header-line-counts-hang.off", "line 1: an integer after the OFF header"},
    // "NOFF  BINARY OFF": OpenMesh reads binary only after exactly one blank, so it read this
    // as ASCII (a face of 10000000000700 vertices, forever) while the check took it as binary.
    {"off-binary-after-two-blanks-hang.off", "line 1: 'BINARY' after the OFF header must follow"},
    // "CNOFF BINARY" with a face of 0x49420000... vertices: OpenMesh's binary OFF reader looped
    // on it; binary OFF is now checked face by face, and with colours/normals refused.
    {"off-binary-face-count-hang.off", "binary CNOFF is not supported"},
    // Crafted (not found): counts too large for the file (binary OFF: the binary check; binary
    // PLY: ReadMesh::reserve).
    {"off-binary-vertex-count.off", "need more bytes than the file has"},
    {"ply-vertex-count-exceeds-size.ply", "entries cannot fit in the file"},
    // fuzz_ply. Malformed headers: OpenMesh's PLY reader looped forever (can_u_read).
    {"ply-no-end-header-hang.ply", "line 5: bad PLY property line"},
    {"ply-bad-element-line-hang.ply", "line 3: bad PLY element line"},
    {"ply-bad-format-version-hang.ply", "line 2: bad PLY format line"},
    // A property before any element: a SEGV in OpenMesh's PLY reader (can_u_read).
    {"ply-property-before-element-segv.ply", "line 4: a PLY property line before any element"},
    // An ASCII face whose count "0822...2" (130 digits) overflows its uchar: OpenMesh's
    // read_ascii read forever; now the body check refuses it.
    {"ply-ascii-face-count-hang.ply",
     "line 16: face 0 property vertex_indices count is not a uchar"},
    // A header whose end_header is the file's last byte (no newline): the body check started past
    // the end of the text (std::out_of_range, uncaught). Found in the 10-minute runs.
    {"ply-end-header-at-eof-out-of-range.ply", "truncated: the file ends in element #0 entry 0"},
    // fuzz_obj. "f 1/1/1 4/1/1 3/1/1" with 3 vertices: OpenMesh's OBJ reader set the normal of
    // vertex 3 past the end of the normals (assertion; heap overflow without assertions).
    {"obj-normal-of-missing-vertex.obj", "names an undefined vertex"},
    // "f 1 2 8" with 4 vertices, then malformed faces: an assertion in OpenMesh's OBJ reader
    // (Debian builds it with assertions: an abort).
    {"obj-face-without-vertices-abort.obj", "names an undefined vertex"},
    // fuzz_scene. A number beyond double: nlohmann's out_of_range escaped parse_scene.
    {"scene-number-overflow.json", "JSON error: number overflow"},
};

std::string content(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class FuzzRegressionTest : public bubbles::testing::TempDirTest {
 protected:
  void write(const std::string& path, const std::string& bytes) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  // Runs the reader of `name`'s target on its bytes as fuzz/fuzz_<target>.cpp does.
  void read(const std::string& name, const std::string& bytes) const {
    const std::string target = name.substr(0, name.find('-'));
    if (target == "off" || target == "ply" || target == "obj" || target == "stl") {
      const std::string path = file("input." + target);
      write(path, bytes);
      (void)read_mesh(path);
    } else if (target == "vtk") {
      const std::string path = file("input.vtk");
      write(path, bytes);
      VtkReadOptions options;
      options.allow_non_finite = !bytes.empty() && (bytes.back() & 1);
      (void)read_vtk_legacy(path, options);
    } else if (target == "plot3d") {
      ASSERT_GE(bytes.size(), 4u);
      auto byte = [&](int k) { return std::uint64_t{static_cast<unsigned char>(bytes[k])}; };
      std::uint64_t grid_size = byte(0) | byte(1) << 8 | byte(2) << 16 | byte(3) << 24;
      const std::string rest = bytes.substr(4);
      if (grid_size > rest.size()) grid_size = rest.size();
      const std::string grid = file("input.xyz"), solution = file("input.q");
      write(grid, rest.substr(0, grid_size));
      const bool with_solution = rest.size() > grid_size;
      if (with_solution) write(solution, rest.substr(grid_size));
      Plot3dOptions options;
      if (!rest.empty() && (rest.back() & 1))
        options.bad_density = Plot3dOptions::BadDensity::blank;
      (void)read_plot3d(grid, with_solution ? solution : std::string(), options);
    } else if (target == "scene") {
      (void)parse_scene(bytes, "fuzz.json", fs::path(BUBBLES_SOURCE_DIR) / "data/scenes");
    } else {
      FAIL() << name << ": unknown target '" << target << "'";
    }
  }
};

TEST_F(FuzzRegressionTest, EveryKeptInputGivesItsRecordedAnswer) {
  for (const Kept& kept : kKept) {
    SCOPED_TRACE(kept.file);
    const fs::path path = kDir / kept.file;
    ASSERT_TRUE(fs::exists(path));
    try {
      read(kept.file, content(path));
      EXPECT_EQ(kept.expected, nullptr) << "read without the expected error";
    } catch (const bubbles::Error& e) {
      ASSERT_NE(kept.expected, nullptr) << "unexpected error: " << e.what();
      EXPECT_NE(std::string(e.what()).find(kept.expected), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a bubbles::Error: " << typeid(e).name() << ": " << e.what();
    }
  }
}

// A file added to the folder without a table entry would never be run.
TEST(FuzzRegressions, EveryFileInTheFolderIsListed) {
  std::set<std::string> listed;
  for (const Kept& kept : kKept) listed.insert(kept.file);
  for (const auto& entry : fs::directory_iterator(kDir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file()) continue;
    EXPECT_EQ(listed.count(name), 1u) << name << " is not in kKept";
  }
}

}  // namespace
}  // namespace bubbles::io
