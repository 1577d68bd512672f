// The bad-input matrix (docs/reliability.md): `bubbles run SCENE --out DIR --quiet` on crafted
// inputs. Each must be refused with exit status 1, a message naming the offending file and the
// place in it (line, byte offset, key path, index or corner), and nothing written: DIR is not
// created and the input directory holds no new file (no .ply/.vtp/.pvd/.csv/.jsonl, no temporary).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "io/plot3d.h"
#include "tests/support/plot3d_writer.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_dir_test.h"

namespace fs = std::filesystem;

namespace {

using bubbles::testing::CliResult;

// 2x2x2 unit cube, STRUCTURED_POINTS, ASCII; every part can be replaced.
struct Vtk {
  std::string dims = "2 2 2";
  std::string origin = "0 0 0";
  std::string spacing = "1 1 1";
  std::string point_data = "8";
  std::vector<std::string> vectors = std::vector<std::string>(8, "1 0 0");
  std::string text() const {
    std::string s = "# vtk DataFile Version 3.0\nbad input\nASCII\nDATASET STRUCTURED_POINTS\n";
    s += "DIMENSIONS " + dims + "\nORIGIN " + origin + "\nSPACING " + spacing + "\n";
    s += "POINT_DATA " + point_data + "\nVECTORS velocity float\n";
    for (const std::string& v : vectors) s += v + "\n";
    return s;
  }
};

// The faces (OFF, 0-based) of the outward tetrahedron on (0,0,0), (1,0,0), (0,1,0), (0,0,1).
const char* kTetFaces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

std::string seed_box(const std::string& centre, double size = 0.2) {
  return R"({"type": "box", "centre": [)" + centre + "], \"size\": " + std::to_string(size) + "}";
}

std::string cell_seed(const std::string& corners) {
  return R"({"type": "cell", "name": "c", "corners": [)" + corners + "]}";
}

const std::string kUniform = R"({"type": "analytic", "name": "uniform"})";

class BadInput : public bubbles::testing::TempDirTest {
 protected:
  // A scene of `field` (a JSON object), `seeds` (JSON array elements) and further top-level keys.
  std::string scene(const std::string& field, const std::string& seeds,
                    const std::string& extra = "") {
    return write("scene.json", "{\"field\": " + field + ", \"seeds\": [" + seeds + "]" +
                                   (extra.empty() ? "" : ", " + extra) +
                                   ", \"integration\": {\"steps\": 2}}");
  }
  std::string vtk_scene(const Vtk& v, const std::string& seed = seed_box("0.5, 0.5, 0.5")) {
    write("field.vtk", v.text());
    return scene(R"({"type": "vtk", "file": "field.vtk"})", seed);
  }
  std::string obstacle_scene(const std::string& off) {
    write("body.off", off);
    return scene(kUniform, seed_box("5, 5, 5"), R"("obstacles": [{"mesh": "body.off"}])");
  }
  // Runs the scene; expects exit 1, every part in the output, none of `absent`, and no file
  // written.
  void expect_refused(const std::string& scene_path, const std::vector<std::string>& parts,
                      const std::vector<std::string>& absent = {}) {
    const std::set<std::string> before = entries();
    const fs::path out = dir_ / "out";
    const CliResult r =
        bubbles::testing::run_cli("run " + scene_path + " --out " + out.string() + " --quiet");
    EXPECT_EQ(r.code, 1) << r.out;
    for (const std::string& p : parts)
      EXPECT_NE(r.out.find(p), std::string::npos) << "missing '" << p << "' in: " << r.out;
    for (const std::string& a : absent)
      EXPECT_EQ(r.out.find(a), std::string::npos) << "'" << a << "' quoted in: " << r.out;
    EXPECT_FALSE(fs::exists(out)) << "the output directory was created: " << r.out;
    EXPECT_EQ(entries(), before) << "a file appeared beside the input";
    // BAD_INPUT_SHOW=1 prints every message, for review.
    if (std::getenv("BAD_INPUT_SHOW")) std::fprintf(stderr, "%s", r.out.c_str());
  }
};

TEST_F(BadInput, GoodInputRunsSoTheCasesBelowFailForTheirDefectOnly) {
  const std::string s = vtk_scene(Vtk{});
  const fs::path out = dir_ / "out";
  const CliResult r = bubbles::testing::run_cli("run " + s + " --out " + out.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(out / "bubbles_00002.ply"));
}

// ---- VTK legacy -------------------------------------------------------------------------------

TEST_F(BadInput, TruncatedVtkAscii) {
  Vtk v;
  v.vectors.resize(5);
  expect_refused(vtk_scene(v),
                 {"field.vtk", "line 10", "truncated", "VECTORS array 0 of POINT_DATA"});
}

TEST_F(BadInput, TruncatedVtkBinary) {
  std::string s =
      "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
      "ORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nVECTORS v float\n";
  const std::size_t data = s.size();
  s += std::string(8 * 3 * 4 - 7, '\0');  // 7 bytes short
  write("field.vtk", s);
  expect_refused(scene(R"({"type": "vtk", "file": "field.vtk"})", seed_box("0.5, 0.5, 0.5")),
                 {"field.vtk", "byte offset " + std::to_string(data), "truncated", "96 bytes"});
}

TEST_F(BadInput, VtkDimensionsDoNotMatchTheData) {
  Vtk v;
  v.dims = "3 2 2";
  expect_refused(vtk_scene(v), {"field.vtk", "line 8", "POINT_DATA 8 does not match"});
}

TEST_F(BadInput, VtkDimensionsWhoseProductOverflows) {
  Vtk v;
  v.dims = "2000000 2000000 2000000";  // 8e18 points: refused at the header, nothing allocated
  v.point_data = "8000000000000000000";
  expect_refused(vtk_scene(v), {"field.vtk", "line 5", "DIMENSIONS 2000000 2000000 2000000"});
}

TEST_F(BadInput, VtkDimensionsNeedingAbsurdMemoryAgainstTheFileSize) {
  // 1e9 points fit an int but 12 GB of vectors do not fit a file of a few hundred bytes: the
  // count is checked against the bytes left before any allocation.
  Vtk v;
  v.dims = "1000 1000 1000";
  v.point_data = "1000000000";
  expect_refused(vtk_scene(v), {"field.vtk", "line 10", "truncated", "3000000000 values"});
}

TEST_F(BadInput, NanInVtkVectors) {
  Vtk v;
  v.vectors[2] = "1 nan 0";
  expect_refused(vtk_scene(v), {"field.vtk", "line 12", "non-finite", "value 7"});
}

TEST_F(BadInput, InfInVtkVectors) {
  Vtk v;
  v.vectors[5] = "-inf 0 0";
  expect_refused(vtk_scene(v), {"field.vtk", "line 15", "non-finite", "value 15"});
}

TEST_F(BadInput, NanInVtkOrigin) {
  Vtk v;
  v.origin = "0 nan 0";
  expect_refused(vtk_scene(v), {"field.vtk", "line 6", "non-finite y", "ORIGIN"});
}

TEST_F(BadInput, InfInVtkSpacing) {
  Vtk v;
  v.spacing = "1 1 inf";
  expect_refused(vtk_scene(v), {"field.vtk", "line 7", "non-finite z", "SPACING"});
}

TEST_F(BadInput, ZeroVtkSpacing) {
  Vtk v;
  v.spacing = "1 0 1";
  expect_refused(vtk_scene(v), {"field.vtk", "line 7", "zero spacing"});
}

TEST_F(BadInput, NegativeVtkSpacing) {
  // flow::UniformGridField accepts a flipped axis from code; a file's negative spacing is refused.
  Vtk v;
  v.spacing = "1 -1 1";
  expect_refused(vtk_scene(v, seed_box("0.5, -0.5, 0.5")),
                 {"field.vtk", "line 7", "negative spacing in SPACING"});
}

std::string rectilinear(const std::string& y) {
  std::string s =
      "# vtk DataFile Version 3.0\nt\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n"
      "X_COORDINATES 2 float\n0 1\nY_COORDINATES 2 float\n" +
      y + "\nZ_COORDINATES 2 float\n0 1\nPOINT_DATA 8\nVECTORS v float\n";
  for (int n = 0; n < 8; ++n) s += "1 0 0\n";
  return s;
}

TEST_F(BadInput, NegativeRectilinearSpacing) {
  write("field.vtk", rectilinear("0 -1"));
  expect_refused(scene(R"({"type": "vtk", "file": "field.vtk"})", seed_box("0.5, 0.5, 0.5")),
                 {"field.vtk", "line 8", "Y_COORDINATES", "strictly increasing"});
}

TEST_F(BadInput, ZeroRectilinearSpacing) {
  write("field.vtk", rectilinear("0.5 0.5"));
  expect_refused(scene(R"({"type": "vtk", "file": "field.vtk"})", seed_box("0.5, 0.5, 0.5")),
                 {"field.vtk", "line 8", "Y_COORDINATES", "strictly increasing"});
}

// ---- PLOT3D -----------------------------------------------------------------------------------

bubbles::testing::Plot3dBlockData plot3d_block(int ni, int nj, int nk) {
  bubbles::testing::Plot3dBlockData b;
  b.dims = {ni, nj, nk};
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        b.xyz.emplace_back(i, j, k);
        b.q.push_back({1.0, 1.0, 0.0, 0.0, 2.5});
      }
  return b;
}

std::string plot3d_field() {
  return R"({"type": "plot3d", "grid": "grid.xyz", "solution": "flow.q"})";
}

TEST_F(BadInput, Plot3dGridAndSolutionOfDifferentSizes) {
  const bubbles::io::Plot3dFormat f;
  write("grid.xyz", bubbles::testing::plot3d_grid_bytes({plot3d_block(2, 2, 2)}, f));
  write("flow.q", bubbles::testing::plot3d_q_bytes({plot3d_block(3, 2, 2)}, f));
  expect_refused(scene(plot3d_field(), seed_box("0.5, 0.5, 0.5")),
                 {"flow.q", "grid.xyz", "3x2x2", "2x2x2"});
}

TEST_F(BadInput, NanInPlot3dGridCoordinates) {
  const bubbles::io::Plot3dFormat f;
  auto b = plot3d_block(2, 2, 2);
  b.xyz[5].y() = std::nan("");
  write("grid.xyz", bubbles::testing::plot3d_grid_bytes({b}, f));
  write("flow.q", bubbles::testing::plot3d_q_bytes({b}, f));
  // y of point 5 in a float32 file after the 12-byte header: 12 + (8 + 5) * 4.
  expect_refused(scene(plot3d_field(), seed_box("0.5, 0.5, 0.5")),
                 {"grid.xyz", "byte offset 64", "non-finite"});
}

TEST_F(BadInput, InfInPlot3dMomentum) {
  const bubbles::io::Plot3dFormat f;
  auto b = plot3d_block(2, 2, 2);
  b.q[3][1] = HUGE_VAL;
  write("grid.xyz", bubbles::testing::plot3d_grid_bytes({b}, f));
  write("flow.q", bubbles::testing::plot3d_q_bytes({b}, f));
  // Q data after the 12-byte header and 16 bytes of parameters; x-momentum of point 3.
  expect_refused(scene(plot3d_field(), seed_box("0.5, 0.5, 0.5")),
                 {"flow.q", "byte offset " + std::to_string(12 + 16 + (8 + 3) * 4), "non-finite"});
}

// ---- Obstacles (OFF) --------------------------------------------------------------------------

TEST_F(BadInput, OpenObstacleMesh) {
  // The tetrahedron without its last face: three edges used by one triangle.
  expect_refused(obstacle_scene("OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                "3 0 2 1\n3 0 1 3\n3 0 3 2\n"),
                 {"scene.json", "obstacles[0]", "body", "closed"});
}

TEST_F(BadInput, NonManifoldObstacleMesh) {
  // Two closed tetrahedra that share only the edge 0-1: that edge is used by four triangles.
  // (io::read_mesh maps OpenMesh's vertex copies back, so the obstacle sees the file's edge.)
  expect_refused(
      obstacle_scene(std::string("OFF\n6 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                 "0 -1 0\n0 0 -1\n") +
                     kTetFaces + "3 0 4 1\n3 0 1 5\n3 0 5 4\n3 1 4 5\n"),
      {"scene.json", "obstacles[0]", "obstacle 'body'", "edge (0, 1)", "non-manifold edge"});
}

TEST_F(BadInput, SelfIntersectingObstacleMesh) {
  // Two closed, outward tetrahedra that pass through each other.
  expect_refused(obstacle_scene(std::string("OFF\n8 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                            "0.2 0.2 0.2\n1.2 0.2 0.2\n0.2 1.2 0.2\n"
                                            "0.2 0.2 1.2\n") +
                                kTetFaces + "3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n"),
                 {"scene.json", "obstacles[0]", "body", "self-intersect"});
}

// ---- A file that is not what the scene says --------------------------------------------------

// A scene can name any file the user can read (a password file as an obstacle mesh or a field):
// the run is refused with a message that names the file but quotes nothing of it.
TEST_F(BadInput, MessagesNameButNeverQuoteAFileTheSceneNames) {
  const std::string secret = "s3cr3t-Tok3n-XYZ:$y$j9T$salt$hash:19700:0:99999:7:::\nline two\n";
  const std::vector<std::string> absent = {"s3cr3t", "Tok3n"};
  for (const std::string ext : {".off", ".obj", ".ply", ".stl", ""}) {
    const std::string name = "secret" + ext;
    write(name, secret);
    expect_refused(
        scene(kUniform, seed_box("5, 5, 5"), R"("obstacles": [{"mesh": ")" + name + "\"}]"),
        {"scene.json", "obstacles[0]", name}, absent);
  }
  // OpenMesh's OBJ reader logs the name an mtllib line gives: its logs are off while it reads.
  write("mtllib.obj", "mtllib " + secret + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_refused(scene(kUniform, seed_box("5, 5, 5"), R"("obstacles": [{"mesh": "mtllib.obj"}])"),
                 {"scene.json", "obstacles[0]", "mtllib.obj"}, absent);
  for (const std::string name : {"secret.vtk", "secret.vti", "secret"}) {
    write(name, secret);
    expect_refused(scene(R"({"type": "vtk", "file": ")" + name + "\"}", seed_box("0.5, 0.5, 0.5")),
                   {"scene.json", name}, absent);
  }
  write("secret.xyz", secret);
  write("secret.q", secret);
  expect_refused(scene(R"({"type": "plot3d", "grid": "secret.xyz", "solution": "secret.q"})",
                       seed_box("0.5, 0.5, 0.5")),
                 {"scene.json", "secret.xyz"}, absent);
  // A cell seed's corner file (its 24 numbers), and the same secret as its 5th number.
  write("secret.txt", secret);
  expect_refused(scene(kUniform, R"({"type": "cell", "name": "c", "file": "secret.txt"})"),
                 {"scene.json", "seeds[0]", "secret.txt", "number 1"}, absent);
  write("corners.txt", "0 0 0 1 s3cr3t-Tok3n 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n");
  expect_refused(scene(kUniform, R"({"type": "cell", "name": "c", "file": "corners.txt"})"),
                 {"scene.json", "seeds[0]", "corners.txt", "number 5"}, absent);
  // The same file as both the field and an obstacle.
  expect_refused(scene(R"({"type": "vtk", "file": "secret"})", seed_box("0.5, 0.5, 0.5"),
                       R"("obstacles": [{"mesh": "secret.off"}])"),
                 {"scene.json", "secret"}, absent);
}

// ---- Seed cells -------------------------------------------------------------------------------

TEST_F(BadInput, InvertedSeedCell) {
  // The cube with top and bottom exchanged: a mirror image, negative orientation.
  expect_refused(scene(kUniform, cell_seed("[0,0,1],[1,0,1],[1,1,1],[0,1,1],"
                                           "[0,0,0],[1,0,0],[1,1,0],[0,1,0]")),
                 {"scene.json", "seeds[0]", "inverted"});
}

TEST_F(BadInput, DegenerateSeedCell) {
  // A flat cell: the top face lies on the bottom one.
  expect_refused(scene(kUniform, cell_seed("[0,0,0],[1,0,0],[1,1,0],[0,1,0],"
                                           "[0,0,0],[1,0,0],[1,1,0],[0,1,0]")),
                 {"scene.json", "seeds[0]", "degenerate"});
}

TEST_F(BadInput, TwistedSeedCell) {
  // Corner 6 pushed through the bottom face: the side faces pass through each other while the
  // signed volume stays positive (as in tests/geometry/hex_cell_test.cpp).
  expect_refused(scene(kUniform, cell_seed("[0,0,0],[1,0,0],[1,1,0],[0,1,0],"
                                           "[0,0,1],[1,0,1],[1,1,-0.5],[0,1,1]")),
                 {"scene.json", "seeds[0]", "seed 'c'", "twisted"});
}

TEST_F(BadInput, SeedOutsideTheDomain) {
  expect_refused(vtk_scene(Vtk{}, seed_box("0.5, 0.5, 1.05")),
                 {"scene.json", "seeds[0]", "corner 4", "outside the domain"});
}

TEST_F(BadInput, CellSeedWithSevenCorners) {
  expect_refused(scene(kUniform, cell_seed("[0,0,0],[1,0,0],[1,1,0],[0,1,0],"
                                           "[0,0,1],[1,0,1],[1,1,1]")),
                 {"scene.json", "seeds[0].corners"});
}

// ---- Scene values -----------------------------------------------------------------------------

std::string integration(const std::string& dt) {
  return R"({"field": {"type": "analytic", "name": "uniform"}, "integration": {"dt": )" + dt + "}}";
}

TEST_F(BadInput, ZeroDt) {
  expect_refused(write("s.json", integration("0")), {"s.json", "integration.dt"});
}

TEST_F(BadInput, NegativeDt) {
  expect_refused(write("s.json", integration("-0.01")), {"s.json", "integration.dt"});
}

TEST_F(BadInput, NanDt) {
  // JSON has no NaN: the nearest a user can write is the string "nan" (a wrong type) or the bare
  // token NaN (a syntax error, with line and column).
  expect_refused(write("s.json", integration("\"nan\"")), {"s.json", "integration.dt"});
  expect_refused(write("t.json", integration("NaN")), {"t.json", "line 1", "column"});
}

TEST_F(BadInput, DepthOverTheLimit) {
  expect_refused(write("s.json", R"({"field": {"type": "analytic", "name": "uniform"},
                                         "surface": {"depth": 7}})"),
                 {"s.json", "surface.depth", "7"});
}

TEST_F(BadInput, EmptySceneFile) {
  expect_refused(write("empty.json", ""), {"empty.json"});
}

TEST_F(BadInput, SceneFileThatIsNotJson) {
  expect_refused(write("s.json", "field: uniform\nseeds: [box]\n"),
                 {"s.json", "JSON syntax error", "line 1"});
}

}  // namespace

// ---- Seeds that make many bubbles (docs/scenes.md, seeds) ------------------------------------

TEST_F(BadInput, CellsFileWithABadTokenIsNamedByLineNotQuoted) {
  write("seeds.txt",
        "# two cells\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
        "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 Sup3rS3cret\n");
  expect_refused(scene(kUniform, R"({"type": "cells", "name": "c", "file": "seeds.txt"})"),
                 {"seeds[0].file: cells file '" + file("seeds.txt") + "', line 3: number 24",
                  "(a 11-character token) is not a number"},
                 {"Sup3rS3cret"});
}

TEST_F(BadInput, CellsFileCellInsideAnObstacleNamesItsLine) {
  write("body.off", std::string("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n") + kTetFaces);
  write("seeds.txt",
        "5 5 5 6 5 5 6 6 5 5 6 5 5 5 6 6 5 6 6 6 6 5 6 6\n\n"
        "0.1 0.1 0.1 0.2 0.1 0.1 0.2 0.2 0.1 0.1 0.2 0.1 "
        "0.1 0.1 0.2 0.2 0.1 0.2 0.2 0.2 0.2 0.1 0.2 0.2\n");
  expect_refused(scene(kUniform, R"({"type": "cells", "name": "c", "file": "seeds.txt"})",
                       R"("obstacles": [{"mesh": "body.off"}])"),
                 {"seeds[0].cells[1]: cells file '" + file("seeds.txt") +
                  "', line 3: seed 'c[1]': corner 0 at (0.1, 0.1, 0.1) is inside obstacle "
                  "'body'"});
}

TEST_F(BadInput, GridOfTooManyBubbles) {
  expect_refused(scene(kUniform, R"({"type": "grid", "box": {"centre": [0, 0, 0], "size": 1},
                                     "counts": [200, 100, 100]})"),
                 {"seeds[0].counts: out of range: must be at most 1000000 bubbles in all (nx ny "
                  "nz), got 2000000"});
}
