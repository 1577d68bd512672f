// A dataset's point arrays from the readers to the bubble files (io/point_arrays.h): the PLOT3D Q
// variables with VTK's names and VTK's pressure, checked on the bundled blunt fin against values
// decoded from the file's bytes here; the other readers' vector arrays; the scene keys
// (colour.array, output.point_arrays) read, written back and refused with the arrays that exist;
// and the per-vertex properties of the PLY and VTP files a run writes.
#include "io/point_arrays.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "flow/colour.h"
#include "flow/grid_field.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/topology.h"
#include "io/grid_fields.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "io/run_directory.h"
#include "io/scene.h"
#include "io/scene_writer.h"
#include "io/series_writer.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml.h"
#include "io/vtk_xml_reader.h"
#include "tests/support/io_test_files.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

const std::string kSource = BUBBLES_SOURCE_DIR;
const std::string kGrid = kSource + "/data/real/bluntfinxyz.bin";
const std::string kQ = kSource + "/data/real/bluntfinq.bin";

// The blunt fin's Q file decoded here from its bytes (big-endian float32, one block of
// 40 x 32 x 32, no record markers: ni nj nk, fsmach alpha re time, then density, the three
// momenta and the stagnation energy, each i fastest), independently of io/plot3d.cpp.
class BluntFinQ {
 public:
  BluntFinQ() : bytes_(bubbles::testing::slurp(kQ)) {}
  static constexpr std::size_t kPoints = 40 * 32 * 32;
  // Q variable q (0 density, 1-3 momentum, 4 energy) at point (i, j, k).
  double q(int var, int i, int j, int k) const {
    const std::size_t n = static_cast<std::size_t>(i + 40 * (j + 32 * k));
    const std::size_t at = 12 + 16 + 4 * (static_cast<std::size_t>(var) * kPoints + n);
    std::uint32_t u = 0;
    for (int b = 0; b < 4; ++b) u = (u << 8) | static_cast<unsigned char>(bytes_.at(at + b));
    float f = 0;
    std::memcpy(&f, &u, 4);
    return f;
  }
  // VTK's pressure (gamma 1.4): (gamma - 1) (E - |m|^2 / (2 rho)).
  double pressure(int i, int j, int k) const {
    const double rho = q(0, i, j, k), e = q(4, i, j, k);
    const double m2 = q(1, i, j, k) * q(1, i, j, k) + q(2, i, j, k) * q(2, i, j, k) +
                      q(3, i, j, k) * q(3, i, j, k);
    return 0.4 * (e - 0.5 * m2 / rho);
  }

 private:
  std::string bytes_;
};

struct Ijk {
  int i, j, k;
};
const Ijk kPlaces[] = {{0, 0, 0}, {39, 31, 31}, {12, 7, 3}, {20, 16, 16}, {5, 30, 1}, {33, 2, 25}};

TEST(PointArraysPlot3d, TheQVariablesHaveVtksNamesAndVtksPressure) {
  const StructuredDataset d = read_plot3d(kGrid, kQ);
  ASSERT_EQ(d.blocks.size(), 1u);
  const StructuredBlock& b = d.blocks[0];
  EXPECT_EQ(b.vectors_name, "Velocity");
  for (const char* name : {"Density", "StagnationEnergy", "Pressure"})
    ASSERT_EQ(b.scalars.count(name), 1u) << name;
  ASSERT_EQ(b.vector_arrays.count("Momentum"), 1u);
  const BluntFinQ q;
  for (const Ijk& p : kPlaces) {
    const std::size_t n = b.index(p.i, p.j, p.k);
    const double expected = q.pressure(p.i, p.j, p.k);
    EXPECT_NEAR(b.scalars.at("Pressure")[n], expected, 1e-12 * std::abs(expected))
        << p.i << " " << p.j << " " << p.k;
    EXPECT_EQ(b.scalars.at("Density")[n], q.q(0, p.i, p.j, p.k));
    EXPECT_EQ(b.scalars.at("StagnationEnergy")[n], q.q(4, p.i, p.j, p.k));
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(b.vector_arrays.at("Momentum")[n][a], q.q(1 + a, p.i, p.j, p.k));
  }
  // Physically: positive everywhere, and in the free stream upstream (point (0, 31, 31), at
  // x = -7.8 far from the plate, density 1.001, speed 2.95 = Mach 2.95) the 1 / gamma of
  // PLOT3D's non-dimensional variables (free-stream density and sound speed 1).
  for (const double p : b.scalars.at("Pressure")) ASSERT_GT(p, 0);
  EXPECT_NEAR(b.scalars.at("Pressure")[b.index(0, 31, 31)], 1 / 1.4, 0.005);
}

TEST(PointArraysPlot3d, InterpolatedThroughTheGridAsTheVelocity) {
  const StructuredDataset d = read_plot3d(kGrid, kQ);
  std::shared_ptr<const flow::VectorField> field = make_grid_field(d);
  const auto arrays = make_point_arrays(d, field);
  EXPECT_EQ(arrays->names_text(),
            "Density, Pressure, StagnationEnergy, Momentum_magnitude, Velocity_magnitude");
  const std::size_t pressure = arrays->find("Pressure"), momentum = arrays->find("Momentum_magnitude");
  ASSERT_LT(pressure, arrays->size());
  const auto& grid = dynamic_cast<const flow::CurvilinearGridField&>(*field);
  const BluntFinQ q;
  for (const Ijk& p : kPlaces) {
    if (p.i == 39 || p.j == 31 || p.k == 31) continue;  // cells start here
    // The centre of cell (i, j, k) in its own cell coordinates: the mean of its 8 corners' values.
    const Vec3 centre = geometry::trilinear(grid.corners({p.i, p.j, p.k}), 0.5, 0.5, 0.5);
    double mean = 0, mean_m = 0;
    for (const auto& c : geometry::kUnitCubeCorners) {
      const int i = p.i + c[0], j = p.j + c[1], k = p.k + c[2];
      mean += q.pressure(i, j, k) / 8;
      mean_m += std::sqrt(q.q(1, i, j, k) * q.q(1, i, j, k) + q.q(2, i, j, k) * q.q(2, i, j, k) +
                          q.q(3, i, j, k) * q.q(3, i, j, k)) / 8;
    }
    std::vector<std::vector<double>> v;
    arrays->sample({pressure, momentum}, &centre, 1, v);
    EXPECT_NEAR(v[0][0], mean, 1e-9 * std::abs(mean)) << p.i << " " << p.j << " " << p.k;
    EXPECT_NEAR(v[1][0], mean_m, 1e-9 * std::max(1.0, mean_m));
  }
}

TEST(PointArraysReaders, OtherVectorArraysAreKeptAndGiveMagnitudes) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("bubbles_pa_readers_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Legacy: two VECTORS and a FIELD with a 3-component array; the first VECTORS is the field.
  const std::string legacy = (dir / "two.vtk").string();
  std::ofstream(legacy) << "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n"
                           "DIMENSIONS 2 2 2\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\n"
                           "VECTORS v float\n1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0\n"
                           "VECTORS w float\n3 4 0 3 4 0 3 4 0 3 4 0 0 0 2 0 0 2 0 0 2 0 0 2\n"
                           "FIELD f 1\nb 3 8 float\n0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1\n"
                           "SCALARS my%20s float 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7\n";
  const StructuredDataset l = read_vtk_legacy(legacy);
  EXPECT_EQ(l.blocks[0].vectors_name, "v");
  EXPECT_EQ(l.blocks[0].vector_arrays.size(), 2u);
  EXPECT_EQ(l.blocks[0].vector_arrays.count("w"), 1u);
  EXPECT_EQ(l.blocks[0].vector_arrays.count("b"), 1u);
  const auto arrays = make_point_arrays(l, make_field(l));
  EXPECT_EQ(arrays->names_text(), "my s, b_magnitude, v_magnitude, w_magnitude");
  // w is (3, 4, 0) on the k = 0 face and (0, 0, 2) on k = 1: its magnitude 5 and 2, so 3.5
  // half-way; "my s" is i + 2 j + 4 k.
  const std::vector<double> w = arrays->sample(arrays->find("w_magnitude"), {Vec3(0.3, 0.6, 0.5)});
  EXPECT_DOUBLE_EQ(w[0], 3.5);
  const std::vector<double> s = arrays->sample(arrays->find("my s"), {Vec3(0.25, 0.5, 0.75)});
  EXPECT_DOUBLE_EQ(s[0], 0.25 + 1 + 3);
  // Choosing w as the vectors keeps v as a point array instead.
  VtkReadOptions o;
  o.vectors = "w";
  const StructuredDataset l2 = read_vtk_legacy(legacy, o);
  EXPECT_EQ(l2.blocks[0].vector_arrays.count("v"), 1u);
  EXPECT_EQ(l2.blocks[0].vector_arrays.count("w"), 0u);

  // XML: an ASCII .vti with two 3-component arrays and a scalar; Vectors= chooses.
  const std::string xml = (dir / "two.vti").string();
  std::ofstream(xml)
      << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">\n"
         "<ImageData WholeExtent=\"0 1 0 1 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
         "<Piece Extent=\"0 1 0 1 0 1\"><PointData Vectors=\"u\">\n"
         "<DataArray type=\"Float32\" Name=\"m\" NumberOfComponents=\"3\" format=\"ascii\">"
         "0 0 1 0 0 1 0 0 1 0 0 1 0 0 3 0 0 3 0 0 3 0 0 3</DataArray>\n"
         "<DataArray type=\"Float64\" Name=\"u\" NumberOfComponents=\"3\" format=\"ascii\">"
         "1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0</DataArray>\n"
         "<DataArray type=\"Float64\" Name=\"p\" format=\"ascii\">0 0 0 0 8 8 8 8</DataArray>\n"
         "</PointData></Piece></ImageData></VTKFile>\n";
  const StructuredDataset x = read_vtk_xml(xml);
  EXPECT_EQ(x.blocks[0].vectors_name, "u");
  ASSERT_EQ(x.blocks[0].vector_arrays.count("m"), 1u);
  EXPECT_EQ(x.blocks[0].vector_arrays.at("m")[7], Vec3(0, 0, 3));
  const auto xa = make_point_arrays(x, make_field(x));
  EXPECT_EQ(xa->names_text(), "p, m_magnitude, u_magnitude");
  EXPECT_DOUBLE_EQ(xa->sample(xa->find("m_magnitude"), {Vec3(0.5, 0.5, 0.25)})[0], 1.5);
  EXPECT_DOUBLE_EQ(xa->sample(xa->find("p"), {Vec3(0.5, 0.5, 0.25)})[0], 2);
  fs::remove_all(dir);
}

TEST(PointArraysReaders, MultiBlockDatasetsGiveOneArrayOverEveryBlock) {
  // Two uniform blocks side by side (x in [0, 1] and [1, 2]); "t" = 10 x + y in both, "only0"
  // in block 0 alone (NaN in block 1), and block 1's vectors named differently.
  StructuredDataset d;
  for (int b = 0; b < 2; ++b) {
    StructuredBlock block;
    block.dims = {3, 3, 3};
    block.origin = Vec3(b, 0, 0);
    block.spacing = Vec3::Constant(0.5);
    std::vector<double> t, only;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const Vec3 p = block.point(i, j, k);
          block.vectors.emplace_back(1, 0, 0);
          t.push_back(10 * p.x() + p.y());
          only.push_back(7);
        }
    block.vectors_name = b == 0 ? "v" : "u";
    block.scalars["t"] = t;
    if (b == 0) block.scalars["only0"] = only;
    d.blocks.push_back(block);
  }
  std::shared_ptr<const flow::VectorField> field = make_field(d);
  const auto a = make_point_arrays(d, field);
  EXPECT_EQ(a->names_text(), "only0, t, u_magnitude, v_magnitude");
  const std::vector<Vec3> pts{Vec3(0.3, 0.2, 0.5), Vec3(1.7, 0.9, 0.1)};
  std::vector<std::vector<double>> v;
  a->sample({a->find("t"), a->find("only0"), a->find("u_magnitude")}, pts.data(), 2, v);
  EXPECT_NEAR(v[0][0], 3.2, 1e-12);
  EXPECT_NEAR(v[0][1], 17.9, 1e-12);
  EXPECT_NEAR(v[1][0], 7, 1e-12);
  EXPECT_TRUE(std::isnan(v[1][1]));  // block 1 has no "only0"
  EXPECT_TRUE(std::isnan(v[2][0]));  // nor block 0 a "u"
  EXPECT_NEAR(v[2][1], 1, 1e-12);
}

TEST(PointArraysNames, PlyPropertyNames) {
  EXPECT_EQ(ply_property_name("Pressure"), "Pressure");
  EXPECT_EQ(ply_property_name("my scalar"), "my_scalar");
  EXPECT_EQ(ply_property_name("3d"), "_3d");
  EXPECT_EQ(ply_property_name(""), "_");
  EXPECT_EQ(ply_property_name("speed"), "field_speed");
  EXPECT_EQ(ply_property_name("x"), "field_x");
  EXPECT_EQ(ply_property_name("colour_value"), "field_colour_value");
}

class PointArraysScene : public bubbles::testing::TempDirTest {
 protected:
  std::string scene_text(const std::string& colour, const std::string& output) {
    return R"({
  "field": {"type": "plot3d", "grid": ")" + kGrid + R"(", "solution": ")" + kQ + R"("},
  "seeds": [{"type": "box", "name": "a", "centre": [-1, 0.3, 0.6], "size": [0.2, 0.2, 0.2]},
            {"type": "box", "name": "b", "centre": [-2, 0.3, 1.5], "size": [0.25, 0.25, 0.25]}],
  "integration": {"dt": 0.02, "steps": 3},
  "surface": {"depth": 2},
  "colour": )" + colour + R"(,
  "output": )" + output + "}";
  }
  Scene load(const std::string& text) {
    const fs::path p = dir_ / "scene.json";
    std::ofstream(p) << text;
    return load_scene(p);
  }
  // The message of the InvalidInput `f` throws.
  template <class F>
  std::string invalid(F&& f) {
    return bubbles::testing::error_message<InvalidInput>(std::forward<F>(f));
  }
};

TEST_F(PointArraysScene, KeysAreReadWrittenBackAndChecked) {
  const Scene s = load(scene_text(R"({"array": "Pressure", "map": "coolwarm"})",
                                  R"({"point_arrays": ["Density", "Momentum_magnitude"]})"));
  EXPECT_EQ(s.colour.array, "Pressure");
  EXPECT_EQ(s.output.point_arrays, (std::vector<std::string>{"Density", "Momentum_magnitude"}));
  const Scene back = parse_scene(to_json(s), s.source, s.directory);
  EXPECT_EQ(back.colour.array, "Pressure");
  EXPECT_EQ(back.output.point_arrays, s.output.point_arrays);
  EXPECT_FALSE(back.output.all_point_arrays);
  const Scene all = load(scene_text(R"({"scalar": "speed"})", R"({"point_arrays": "all"})"));
  EXPECT_TRUE(all.output.all_point_arrays);
  EXPECT_TRUE(parse_scene(to_json(all), all.source, all.directory).output.all_point_arrays);

  const SceneObjects objects = build_scene(s);
  ASSERT_NE(objects.point_arrays, nullptr);
  const PointArraySelection sel = select_point_arrays(s, objects.point_arrays.get());
  ASSERT_EQ(sel.written.size(), 3u);
  EXPECT_EQ(sel.colour, sel.written[0]);
  EXPECT_EQ(sel.ply_names, (std::vector<std::string>{"Pressure", "Density", "Momentum_magnitude"}));
  EXPECT_EQ(sel.written.size(), select_point_arrays(all, objects.point_arrays.get()).written.size() - 2);

  // Refused: both scalar and array; a bad name; a name given twice.
  EXPECT_NE(invalid([&] { load(scene_text(R"({"scalar": "speed", "array": "Pressure"})", "{}")); })
                .find("colour.array: give either scalar"),
            std::string::npos);
  EXPECT_NE(invalid([&] { load(scene_text(R"({"array": 3})", "{}")); }).find("colour.array"),
            std::string::npos);
  EXPECT_NE(invalid([&] { load(scene_text("{}", R"({"point_arrays": ["a", "a"]})")); })
                .find("output.point_arrays[1]"),
            std::string::npos);
  EXPECT_NE(invalid([&] { load(scene_text("{}", R"({"point_arrays": 1})")); })
                .find("output.point_arrays"),
            std::string::npos);
}

TEST_F(PointArraysScene, AnArrayTheDatasetLacksNamesTheSceneTheKeyAndTheArrays) {
  const std::string m =
      invalid([&] { build_scene(load(scene_text(R"({"array": "Temperature"})", "{}"))); });
  const std::string scene_file = (dir_ / "scene.json").string();
  EXPECT_NE(m.find("scene '" + scene_file + "': colour.array: "), std::string::npos) << m;
  EXPECT_NE(m.find("'Temperature'"), std::string::npos) << m;
  EXPECT_NE(m.find("Density, Pressure, StagnationEnergy, Momentum_magnitude, Velocity_magnitude"),
            std::string::npos)
      << m;
  const std::string m2 = invalid(
      [&] { build_scene(load(scene_text("{}", R"({"point_arrays": ["Density", "rho"]})"))); });
  EXPECT_NE(m2.find("output.point_arrays[1]: the field has no point array 'rho'"),
            std::string::npos)
      << m2;
  // An analytic field has none at all.
  const std::string m3 = invalid([&] {
    build_scene(load(R"({"field": {"type": "analytic", "name": "uniform"},
                         "colour": {"array": "Pressure"}})"));
  });
  EXPECT_NE(m3.find("colour.array: the field has no point array 'Pressure' (it has no point arrays"),
            std::string::npos)
      << m3;
}

// The vertex table of an ASCII PLY: property names and one row of numbers per vertex.
struct PlyVertices {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& n) const {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  }
};
PlyVertices read_ascii_ply(const std::string& path) {
  std::istringstream in(bubbles::testing::slurp(path));
  PlyVertices out;
  std::string line;
  std::size_t vertices = 0;
  bool in_vertex = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream l(line);
    std::string a, b, c;
    l >> a >> b >> c;
    if (a == "element") {
      in_vertex = b == "vertex";
      if (in_vertex) vertices = std::stoul(c);
    } else if (a == "property" && in_vertex) {
      out.names.push_back(c);
    }
  }
  for (std::size_t v = 0; v < vertices && std::getline(in, line); ++v) {
    std::istringstream l(line);
    std::vector<double> row;
    std::string t;
    while (l >> t) row.push_back(t == "nan" || t == "-nan" ? NAN : std::stod(t));
    out.rows.push_back(row);
  }
  return out;
}

TEST_F(PointArraysScene, TheRunsFilesCarryTheArraysPerVertex) {
  const Scene scene = load(scene_text(R"({"array": "Pressure", "map": "viridis"})",
                                      R"({"formats": ["ply", "vtp"], "ply_binary": false,
                                          "point_arrays": ["Density"]})"));
  const SceneObjects objects = build_scene(scene);
  std::unique_ptr<flow::Simulation> sim = make_simulation(objects);
  RunDirectory run(dir_ / "out");
  SeriesWriter writer(run, scene, scene.steps, objects.point_arrays);
  sim->step();
  writer.write_step(*sim);
  const int digits = step_digits(scene.steps);

  const PlyVertices ply = read_ascii_ply((dir_ / "out" / step_file_name("bubbles", 1, "ply", digits)).string());
  const std::size_t x = ply.column("x"), p = ply.column("Pressure"), rho = ply.column("Density"),
                    cv = ply.column("colour_value"), red = ply.column("red");
  ASSERT_LT(p, ply.names.size());
  ASSERT_LT(rho, ply.names.size());
  ASSERT_LT(cv, ply.names.size());
  const geometry::SurfaceTopology& topo = geometry::surface_topology(2);
  ASSERT_EQ(ply.rows.size(), 2u * static_cast<std::size_t>(topo.finest().n_vertices));
  std::vector<Vec3> pos;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : ply.rows) {
    pos.emplace_back(r[x], r[x + 1], r[x + 2]);
    lo = std::min(lo, r[p]);
    hi = std::max(hi, r[p]);
  }
  const flow::PointArrays& a = *objects.point_arrays;
  const std::vector<double> want_p = a.sample(a.find("Pressure"), pos);
  const std::vector<double> want_rho = a.sample(a.find("Density"), pos);
  const flow::ColourRange range = flow::colour_range(NAN, NAN, lo, hi);
  int finite = 0;
  for (std::size_t v = 0; v < ply.rows.size(); ++v) {
    const auto& r = ply.rows[v];
    if (!std::isfinite(want_p[v])) continue;
    ++finite;
    EXPECT_NEAR(r[p], want_p[v], 1e-6 * std::abs(want_p[v])) << v;  // float in the file
    EXPECT_NEAR(r[rho], want_rho[v], 1e-6 * std::abs(want_rho[v])) << v;
    EXPECT_EQ(r[cv], r[p]) << v;
    const Vec3 c = flow::colour_of(r[p], range, "viridis");
    EXPECT_NEAR(r[red], std::round(255 * c.x()), 1.0) << v;
  }
  EXPECT_EQ(finite, static_cast<int>(ply.rows.size()));  // the seeds are inside the fin's grid
  EXPECT_GT(hi, lo);  // a pressure that varies over the surfaces

  const std::string vtp = bubbles::testing::slurp((dir_ / "out" / step_file_name("bubbles", 1, "vtp", digits)).string());
  EXPECT_NE(vtp.find("Scalars=\"Pressure\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"Pressure\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"Density\""), std::string::npos);
}

TEST_F(PointArraysScene, ASeriesWriterWithoutTheArraysRefusesASceneThatNeedsThem) {
  const Scene scene = load(scene_text(R"({"array": "Pressure"})", "{}"));
  RunDirectory run(dir_ / "out");
  const std::string m = invalid([&] { SeriesWriter writer(run, scene, scene.steps); });
  EXPECT_NE(m.find("colour.array"), std::string::npos) << m;
}

TEST(PointArraysFiles, WriteBubblesVertexScalarsAndTheirColours) {
  const geometry::SurfaceTopology& topo = geometry::surface_topology(0);
  const std::size_t n = static_cast<std::size_t>(topo.finest().n_vertices);
  std::vector<Vec3> a(n), b(n);
  for (std::size_t v = 0; v < n; ++v) {
    a[v] = Vec3(std::cos(v), std::sin(v), 0.1 * v);
    b[v] = a[v] + Vec3(3, 0, 0);
  }
  BubbleMeshes m;
  m.positions = {&a, &b};
  m.ids = {4, 9};
  m.scalars = {{"volume", {1, 2}}};
  VertexScalar p{"Pressure", std::vector<double>(2 * n)};
  for (std::size_t v = 0; v < 2 * n; ++v) p.values[v] = static_cast<double>(v);
  p.values[3] = NAN;  // no data: mid grey
  m.vertex_scalars = {p};
  m.colour_by = "Pressure";
  ExportOptions o;
  o.binary = false;
  o.tex_coords = false;
  o.scalar_min = 0;
  o.scalar_max = static_cast<double>(2 * n - 1);
  o.colour_map = "grey";
  const fs::path dir = fs::path(::testing::TempDir()) / ("bubbles_pa_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "b.ply").string();
  write_bubbles(path, topo, m, o);
  const PlyVertices ply = read_ascii_ply(path);
  const std::size_t col = ply.column("Pressure"), red = ply.column("red");
  ASSERT_LT(col, ply.names.size());
  EXPECT_LT(ply.column("volume"), col);  // bubble scalars first
  ASSERT_EQ(ply.rows.size(), 2 * n);
  EXPECT_EQ(ply.rows[5][col], 5);
  EXPECT_TRUE(std::isnan(ply.rows[3][col]));
  EXPECT_EQ(ply.rows[3][red], 128);  // round(0.5 * 255)
  EXPECT_EQ(ply.rows[0][red], 0);
  EXPECT_EQ(ply.rows[2 * n - 1][red], 255);
  // Sizes and names are checked like the bubble scalars'.
  BubbleMeshes bad = m;
  bad.vertex_scalars[0].values.pop_back();
  EXPECT_THROW(write_bubbles(path, topo, bad, o), InvalidInput);
  bad = m;
  bad.vertex_scalars[0].name = "volume";
  EXPECT_THROW(write_bubbles(path, topo, bad, o), InvalidInput);
  bad = m;
  bad.vertex_scalars[0].name = "has space";
  EXPECT_THROW(write_bubbles(path, topo, bad, o), InvalidInput);
  fs::remove_all(dir);

  // The VTP builder: per-vertex arrays after the bubble arrays, checked.
  BubblePolyDataBuilder vtp;
  EXPECT_THROW(vtp.set_point_arrays({"speed"}), InvalidInput);
  EXPECT_THROW(vtp.set_point_arrays({"a", "a"}), InvalidInput);
  EXPECT_THROW(vtp.set_point_arrays({"a"}, "b"), InvalidInput);
  vtp.set_point_arrays({"Pressure"}, "Pressure");
  BubbleValues bv;
  EXPECT_THROW(vtp.add(topo, a, bv), InvalidInput);  // no values for the array
  vtp.add(topo, a, bv, {p.values.data()});
  vtp.add(topo, b, bv, {p.values.data() + n});
  const PolyData& d = vtp.poly_data();
  EXPECT_EQ(d.active_scalars, "Pressure");
  ASSERT_EQ(d.point_data.back().name, "Pressure");
  ASSERT_EQ(d.point_data.back().reals.size(), 2 * n);
  EXPECT_EQ(d.point_data.back().reals[n + 1], static_cast<double>(n + 1));
  EXPECT_NE(to_vtp(d).find("Scalars=\"Pressure\""), std::string::npos);
}

}  // namespace
}  // namespace bubbles::io
