// Tests of the field readers (io/vtk_legacy, io/plot3d): the real datasets of data/real against
// SOURCES.md, procedural fixtures of every variant read back exactly, and error paths.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "io/structured_data.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml.h"
#include "io/vtk_xml_reader.h"
#include "tests/support/io_test_files.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;
using Kind = StructuredBlock::Kind;

const std::string kData = std::string(BUBBLES_SOURCE_DIR) + "/data/real/";

// ---------------------------------------------------------------------------------------------
// Helpers

class ReadersTest : public bubbles::testing::TempFilesTest {};

using bubbles::testing::io_error;
using bubbles::testing::slurp;

// Binary output in either byte order.
struct Binary {
  bool big = true;
  std::string s;
  void bytes(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) {
      const int shift = 8 * (big ? n - 1 - k : k);
      s.push_back(static_cast<char>((v >> shift) & 0xff));
    }
  }
  void i32(std::int32_t v) { bytes(static_cast<std::uint32_t>(v), 4); }
  void f32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    bytes(u, 4);
  }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    bytes(u, 8);
  }
  void real(double v, bool f64_) { f64_ ? f64(v) : f32(static_cast<float>(v)); }
};

// ---------------------------------------------------------------------------------------------
// Real datasets (values as stated in data/real/SOURCES.md, to the stated digits)

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

// Half a unit of the last stated digit.
void expect_range(const Range& r, double lo, double lo_tol, double hi, double hi_tol,
                  const char* what) {
  // (plus float32 rounding: 36.195 is stored as 36.19499969)
  EXPECT_NEAR(r.lo, lo, lo_tol + 1e-6 * std::abs(lo)) << what << " min";
  EXPECT_NEAR(r.hi, hi, hi_tol + 1e-6 * std::abs(hi)) << what << " max";
}

TEST(RealData, BluntFin) {
  Plot3dFormats formats;
  const StructuredDataset d =
      read_plot3d(kData + "bluntfinxyz.bin", kData + "bluntfinq.bin", {}, &formats);
  EXPECT_EQ(formats.grid.describe(),
            "big-endian, float32, single block, no record markers, no IBLANK");
  EXPECT_EQ(formats.solution.describe(false),
            "big-endian, float32, single block, no record markers");
  ASSERT_EQ(d.blocks.size(), 1u);
  const StructuredBlock& b = d.blocks[0];
  EXPECT_EQ(b.dims, (std::array<int, 3>{40, 32, 32}));
  EXPECT_EQ(b.kind, Kind::curvilinear);
  ASSERT_EQ(b.point_count(), 40960u);
  ASSERT_EQ(b.points.size(), 40960u);
  ASSERT_EQ(b.vectors.size(), 40960u);
  EXPECT_TRUE(b.iblank.empty());
  Range x, y, z, rho, speed, energy;
  for (std::size_t n = 0; n < b.point_count(); ++n) {
    x.add(b.points[n].x());
    y.add(b.points[n].y());
    z.add(b.points[n].z());
    rho.add(b.scalars.at("Density")[n]);
    energy.add(b.scalars.at("StagnationEnergy")[n]);
    ASSERT_TRUE(b.vectors[n].allFinite());
    speed.add(b.vectors[n].norm());
  }
  expect_range(x, -7.82, 0.005, 14.36, 0.005, "x");
  expect_range(y, 0, 0.005, 8.33, 0.005, "y");
  expect_range(z, 0, 0.005, 5.72, 0.005, "z");
  expect_range(rho, 0.193, 0.0005, 4.98, 0.005, "density");
  expect_range(speed, 0, 0.005, 3.12, 0.005, "|velocity|");
  expect_range(energy, 0.77, 0.005, 25.2, 0.05, "energy");
  EXPECT_NEAR(b.parameters.at("fsmach"), 2.95, 0.005);
  EXPECT_EQ(b.parameters.at("alpha"), 0);
  EXPECT_NEAR(b.parameters.at("re"), 2.1e6, 0.05e6);
  EXPECT_NEAR(b.parameters.at("time"), 1.3911, 0.00005);
  EXPECT_EQ(b.vectors_name, "Velocity");
  // The point accessor agrees with the array.
  EXPECT_EQ(b.point(3, 5, 7), b.points[b.index(3, 5, 7)]);
}

TEST(RealData, Combustor) {
  const StructuredDataset d = read_plot3d(kData + "combxyz.bin", kData + "combq.bin");
  ASSERT_EQ(d.blocks.size(), 1u);
  const StructuredBlock& b = d.blocks[0];
  EXPECT_EQ(b.dims, (std::array<int, 3>{57, 33, 25}));
  ASSERT_EQ(b.point_count(), 47025u);
  Range x, y, z, rho, speed, momentum;
  for (std::size_t n = 0; n < b.point_count(); ++n) {
    x.add(b.points[n].x());
    y.add(b.points[n].y());
    z.add(b.points[n].z());
    const double r = b.scalars.at("Density")[n];
    rho.add(r);
    speed.add(b.vectors[n].norm());
    for (int a = 0; a < 3; ++a) momentum.add(b.vectors[n][a] * r);
    EXPECT_EQ(b.scalars.at("StagnationEnergy")[n], 0);
  }
  expect_range(x, 0, 0.005, 16.51, 0.005, "x");
  expect_range(y, -5.66, 0.005, 5.66, 0.005, "y");
  expect_range(z, 23.33, 0.005, 36.20, 0.005, "z");
  expect_range(rho, 0.198, 0.0005, 0.710, 0.0005, "density");
  expect_range(speed, 0, 0.5, 1529, 0.5, "|velocity|");
  EXPECT_LE(std::max(-momentum.lo, momentum.hi), 393);  // "within about +-392"
  EXPECT_GE(std::max(-momentum.lo, momentum.hi), 391);
  for (const char* p : {"fsmach", "alpha", "re", "time"}) EXPECT_EQ(b.parameters.at(p), 0) << p;
  std::vector<double> speeds;
  for (const auto& v : b.vectors) speeds.push_back(v.norm());
  std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
  EXPECT_NEAR(speeds[speeds.size() / 2], 637, 0.5);  // the stated median
}

TEST(RealData, CarotidGzip) {
  const StructuredDataset d = read_vtk_legacy(kData + "carotid.vtk.gz");
  ASSERT_EQ(d.blocks.size(), 1u);
  const StructuredBlock& b = d.blocks[0];
  EXPECT_EQ(b.kind, Kind::uniform);
  EXPECT_EQ(b.dims, (std::array<int, 3>{76, 49, 45}));
  EXPECT_EQ(b.origin, Vec3(100, 80, 1));
  EXPECT_EQ(b.spacing, Vec3(1, 1, 1));
  ASSERT_EQ(b.point_count(), 167580u);
  EXPECT_EQ(b.vectors_name, "vectors");
  ASSERT_EQ(b.vectors.size(), 167580u);
  ASSERT_EQ(b.scalars.count("scalars"), 1u);
  Range s, c[3], speed;
  std::size_t nonzero = 0;
  for (std::size_t n = 0; n < b.point_count(); ++n) {
    s.add(b.scalars.at("scalars")[n]);
    for (int a = 0; a < 3; ++a) c[a].add(b.vectors[n][a]);
    speed.add(b.vectors[n].norm());
    nonzero += b.vectors[n] != Vec3::Zero();
  }
  expect_range(s, 0, 0.5, 580, 0.5, "scalars");
  expect_range(c[0], -11.6, 0.05, 16.6, 0.05, "vx");
  expect_range(c[1], -22.6, 0.05, 15.6, 0.05, "vy");
  expect_range(c[2], -17.5, 0.05, 9.8, 0.05, "vz");
  EXPECT_NEAR(speed.hi, 22.7, 0.05);
  EXPECT_EQ(nonzero, 167561u);
  EXPECT_EQ(b.point(75, 48, 44), Vec3(175, 128, 45));
}

TEST_F(ReadersTest, BadGzipIsAnErrorNamingTheFile) {
  const std::string gz = slurp(kData + "carotid.vtk.gz");
  const std::string cut = write("cut.vtk.gz", gz.substr(0, gz.size() / 2));
  std::string msg = io_error([&] { read_vtk_legacy(cut); });
  EXPECT_NE(msg.find(cut), std::string::npos) << msg;
  EXPECT_NE(msg.find("gzip"), std::string::npos) << msg;
  std::string bad = gz;
  for (std::size_t k = 1000; k < 1100; ++k) bad[k] = static_cast<char>(bad[k] ^ 0x5a);
  const std::string corrupt = write("corrupt.vtk.gz", bad);
  msg = io_error([&] { read_vtk_legacy(corrupt); });
  EXPECT_NE(msg.find(corrupt), std::string::npos) << msg;
}

// 80 MiB of blanks gzip to about 80 kB: beyond the 64 MiB floor and 256 times the compressed size,
// so the reader stops inflating and says why instead of filling memory. A VTK header in front
// makes it otherwise a file the reader would start on.
TEST_F(ReadersTest, GzipBombIsRefusedBeforeItFillsMemory) {
  const std::string path = (dir_ / "bomb.vtk.gz").string();
  gzFile gz = gzopen(path.c_str(), "wb9");
  ASSERT_NE(gz, nullptr);
  const std::string header = "# vtk DataFile Version 3.0\nbomb\nASCII\n";
  gzwrite(gz, header.data(), static_cast<unsigned>(header.size()));
  const std::string blanks(1 << 20, ' ');
  for (int k = 0; k < 80; ++k) gzwrite(gz, blanks.data(), static_cast<unsigned>(blanks.size()));
  ASSERT_EQ(gzclose(gz), Z_OK);
  const std::string msg = io_error([&] { read_vtk_legacy(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("gzip bomb"), std::string::npos) << msg;
  // The same content uncompressed is not refused for its size (it fails later, for its data).
  const std::string plain = write("plain.vtk", header + std::string(1 << 20, ' '));
  EXPECT_EQ(io_error([&] { read_vtk_legacy(plain); }).find("gzip bomb"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// VTK legacy fixtures

// A small grid with values exactly representable in float, and data per point.
struct VtkFixture {
  std::array<int, 3> dims{3, 2, 4};
  int n() const { return dims[0] * dims[1] * dims[2]; }
  Vec3 point(int p) const {
    const int i = p % dims[0], j = p / dims[0] % dims[1], k = p / (dims[0] * dims[1]);
    return Vec3(0.5 * i + 0.25 * j, 1.5 * j - 0.125 * k, 2.0 * k + 0.0625 * i);
  }
  // Deliberately not exactly representable (0.1): exercises float rounding.
  Vec3 vector(int p) const { return Vec3(0.1 * p, -0.25 * p + 1, 3.0 / (p + 1)); }
  double scalar(int p) const { return 100.0 - 7.3 * p; }
};

enum class VtkType { f32, f64 };

// Writes values in ASCII (round-trip precision) or big-endian binary.
class VtkWriter {
 public:
  VtkWriter(bool binary, VtkType type) : binary_(binary), type_(type) {}
  const char* type_name() const { return type_ == VtkType::f32 ? "float" : "double"; }
  void line(const std::string& s) { out_ += s + "\n"; }
  void values(const std::vector<double>& v) {
    if (binary_) {
      Binary b;
      for (double x : v) b.real(x, type_ == VtkType::f64);
      out_ += b.s + "\n";
      return;
    }
    char buf[64];
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (type_ == VtkType::f32) {
        std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v[k])));
      } else {
        std::snprintf(buf, sizeof buf, "%.17g", v[k]);
      }
      out_ += buf;
      out_ += (k % 9 == 8 || k + 1 == v.size()) ? "\n" : " ";
    }
  }
  double stored(double v) const {
    if (type_ == VtkType::f64) return v;
    volatile float f = static_cast<float>(v);  // see as_stored
    return f;
  }
  std::string str() const { return out_; }

 private:
  bool binary_;
  VtkType type_;
  std::string out_;
};

std::string vtk_fixture(const VtkFixture& f, Kind kind, bool binary, VtkType type,
                        bool field_vectors) {
  VtkWriter w(binary, type);
  w.line("# vtk DataFile Version 3.0");
  w.line("a test fixture");
  w.line(binary ? "BINARY" : "ASCII");
  const std::string dims =
      std::to_string(f.dims[0]) + " " + std::to_string(f.dims[1]) + " " + std::to_string(f.dims[2]);
  if (kind == Kind::uniform) {
    w.line("DATASET STRUCTURED_POINTS");
    w.line("DIMENSIONS " + dims);
    w.line("ORIGIN 100 -80.5 1.25");
    w.line("SPACING 0.5 2 0.125");
  } else if (kind == Kind::rectilinear) {
    w.line("DATASET RECTILINEAR_GRID");
    w.line("FIELD FieldData 1");  // dataset-level field data, skipped
    w.line("TIME 1 1 " + std::string(w.type_name()));
    w.values({2.5});
    w.line("DIMENSIONS " + dims);
    const char* names[] = {"X_COORDINATES", "Y_COORDINATES", "Z_COORDINATES"};
    for (int a = 0; a < 3; ++a) {
      std::vector<double> c;
      for (int i = 0; i < f.dims[a]; ++i) c.push_back(0.3 * i * i - a);
      w.line(std::string(names[a]) + " " + std::to_string(f.dims[a]) + " " + w.type_name());
      w.values(c);
    }
  } else {
    w.line("DATASET STRUCTURED_GRID");
    w.line("DIMENSIONS " + dims);
    w.line("POINTS " + std::to_string(f.n()) + " " + w.type_name());
    std::vector<double> xyz;
    for (int p = 0; p < f.n(); ++p) {
      for (int a = 0; a < 3; ++a) xyz.push_back(f.point(p)[a]);
    }
    w.values(xyz);
  }
  // Cell data first, skipped.
  const int cells = (f.dims[0] - 1) * (f.dims[1] - 1) * (f.dims[2] - 1);
  w.line("CELL_DATA " + std::to_string(cells));
  w.line("SCALARS cellscalars " + std::string(w.type_name()) + " 1");
  w.line("LOOKUP_TABLE default");
  w.values(std::vector<double>(static_cast<std::size_t>(cells), 7.0));
  w.line("POINT_DATA " + std::to_string(f.n()));
  std::vector<double> s, v;
  for (int p = 0; p < f.n(); ++p) {
    s.push_back(f.scalar(p));
    for (int a = 0; a < 3; ++a) v.push_back(f.vector(p)[a]);
  }
  w.line("SCALARS my%20scalar " + std::string(w.type_name()));
  w.line("LOOKUP_TABLE default");
  w.values(s);
  if (field_vectors) {
    w.line("FIELD FieldData 2");
    w.line("pressure 1 " + std::to_string(f.n()) + " " + w.type_name());
    std::vector<double> pr;
    for (int p = 0; p < f.n(); ++p) pr.push_back(0.5 * p);
    w.values(pr);
    w.line("flow 3 " + std::to_string(f.n()) + " " + w.type_name());
    w.values(v);
  } else {
    w.line("NORMALS normals " + std::string(w.type_name()));  // skipped
    w.values(std::vector<double>(static_cast<std::size_t>(3 * f.n()), 1.0));
    w.line("VECTORS velocity " + std::string(w.type_name()));
    w.values(v);
  }
  return w.str();
}

struct VtkCase {
  Kind kind;
  bool binary;
  VtkType type;
  bool field;
};

class VtkRoundTrip : public ReadersTest, public ::testing::WithParamInterface<VtkCase> {};

TEST_P(VtkRoundTrip, ReadsBackExactly) {
  const VtkCase c = GetParam();
  const VtkFixture f;
  const std::string path = write("f.vtk", vtk_fixture(f, c.kind, c.binary, c.type, c.field));
  const StructuredDataset d = read_vtk_legacy(path);
  ASSERT_EQ(d.blocks.size(), 1u);
  const StructuredBlock& b = d.blocks[0];
  const VtkWriter w(c.binary, c.type);
  EXPECT_EQ(b.kind, c.kind);
  EXPECT_EQ(b.dims, f.dims);
  ASSERT_EQ(b.point_count(), static_cast<std::size_t>(f.n()));
  switch (c.kind) {
    case Kind::uniform:
      EXPECT_EQ(b.origin, Vec3(100, -80.5, 1.25));
      EXPECT_EQ(b.spacing, Vec3(0.5, 2, 0.125));
      EXPECT_EQ(b.point(2, 1, 3), Vec3(101, -78.5, 1.625));
      break;
    case Kind::rectilinear:
      ASSERT_EQ(b.y_coords.size(), 2u);
      for (int i = 0; i < f.dims[0]; ++i) EXPECT_EQ(b.x_coords[i], w.stored(0.3 * i * i));
      EXPECT_EQ(b.z_coords[3], w.stored(0.3 * 9 - 2));
      break;
    case Kind::curvilinear:
      ASSERT_EQ(b.points.size(), static_cast<std::size_t>(f.n()));
      for (int p = 0; p < f.n(); ++p) EXPECT_EQ(b.points[p], f.point(p));
      break;
  }
  ASSERT_EQ(b.vectors.size(), static_cast<std::size_t>(f.n()));
  EXPECT_EQ(b.vectors_name, c.field ? "flow" : "velocity");
  ASSERT_EQ(b.scalars.count("my scalar"), 1u);
  EXPECT_EQ(b.scalars.count("cellscalars"), 0u);
  for (int p = 0; p < f.n(); ++p) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(b.vectors[p][a], w.stored(f.vector(p)[a])) << p;
    EXPECT_EQ(b.scalars.at("my scalar")[p], w.stored(f.scalar(p)));
    if (c.field) {
      EXPECT_EQ(b.scalars.at("pressure")[p], 0.5 * p);
    }
  }
  EXPECT_TRUE(b.iblank.empty());
}

std::vector<VtkCase> vtk_cases() {
  std::vector<VtkCase> cases;
  for (Kind k : {Kind::uniform, Kind::rectilinear, Kind::curvilinear}) {
    for (bool binary : {false, true}) {
      for (VtkType t : {VtkType::f32, VtkType::f64}) {
        for (bool field : {false, true}) cases.push_back({k, binary, t, field});
      }
    }
  }
  return cases;
}

std::string vtk_case_name(const ::testing::TestParamInfo<VtkCase>& info) {
  const VtkCase& c = info.param;
  const char* kind = c.kind == Kind::uniform       ? "StructuredPoints"
                     : c.kind == Kind::rectilinear ? "Rectilinear"
                                                   : "StructuredGrid";
  return std::string(kind) + (c.binary ? "Binary" : "Ascii") +
         (c.type == VtkType::f32 ? "Float" : "Double") + (c.field ? "Field" : "Vectors");
}

INSTANTIATE_TEST_SUITE_P(AllKinds, VtkRoundTrip, ::testing::ValuesIn(vtk_cases()), vtk_case_name);

const char* kSmallHeader =
    "# vtk DataFile Version 3.0\n"
    "small\n"
    "ASCII\n"
    "DATASET STRUCTURED_POINTS\n"
    "DIMENSIONS 2 1 1\n";

TEST_F(ReadersTest, VtkChoosesVectorsAndSkipsMetadata) {
  const std::string text = std::string("# vtk DataFile Version 5.1\nsmall\nASCII\n") +
                           "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n"
                           "POINT_DATA 2\n"
                           "FIELD FieldData 1\n"
                           "early 3 2 int\n1 2 3 4 5 6\n"
                           "METADATA\nINFORMATION 0\n\n"
                           "VECTORS v1 float\n0 0 1 0 0 2\n"
                           "METADATA\nCOMPONENT_NAMES\nx\ny\nz\n\n"
                           "VECTORS v2 double\n0 0 3 0 0 4\n"
                           "SCALARS s int 1\nLOOKUP_TABLE default\n7 8\n"
                           "LOOKUP_TABLE mytable 1\n0 0 0 1\n"
                           "TENSORS t float\n1 2 3 4 5 6 7 8 9 1 2 3 4 5 6 7 8 9\n";
  const std::string path = write("c.vtk", text);
  StructuredBlock b = read_vtk_legacy(path).blocks[0];
  EXPECT_EQ(b.vectors_name, "v1");  // the first VECTORS beats an earlier FIELD array
  EXPECT_EQ(b.vectors[1], Vec3(0, 0, 2));
  EXPECT_EQ(b.scalars.at("s")[1], 8);
  VtkReadOptions options;
  options.vectors = "v2";
  b = read_vtk_legacy(path, options).blocks[0];
  EXPECT_EQ(b.vectors_name, "v2");
  EXPECT_EQ(b.vectors[1], Vec3(0, 0, 4));
  options.vectors = "early";
  b = read_vtk_legacy(path, options).blocks[0];
  EXPECT_EQ(b.vectors[1], Vec3(4, 5, 6));
  options.vectors = "nonesuch";
  const std::string msg = io_error([&] { read_vtk_legacy(path, options); });
  EXPECT_NE(msg.find("nonesuch"), std::string::npos) << msg;
}

TEST_F(ReadersTest, VtkErrorsNameFilePlaceAndProblem) {
  struct Case {
    std::string text, expect1, expect2;
  };
  const std::string h = kSmallHeader;
  const std::vector<Case> cases = {
      {"", "not a VTK legacy file", "line 1"},
      {"hello world\n", "not a VTK legacy file", "line 1"},
      {"# vtk DataFile Version 3.0\ntitle\nTEXT\n", "ASCII or BINARY", "line 3"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET POLYDATA\n", "unsupported DATASET",
       "POLYDATA"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET FOO\n", "unknown DATASET type",
       "supported: STRUCTURED_POINTS"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONZ 1 1 1\n",
       "unknown keyword (a 10-character token", "line 5"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_POINTS\n", "no DIMENSIONS",
       "end of file"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 1 1\n"
       "POINTS 2 float\n0 0 0\n1 x 0\n",
       "bad number in POINTS", "line 8"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 1 1\n"
       "POINTS 3 float\n",
       "POINTS 3 does not match DIMENSIONS 2 1 1", "line 6"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 1 1\n",
       "no POINTS", "end of file"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 1 1\n"
       "X_COORDINATES 2 float\n0 1\nY_COORDINATES 1 float\n0\n",
       "no Z_COORDINATES", "end of file"},
      {h + "POINT_DATA 3\n", "POINT_DATA 3 does not match DIMENSIONS 2 1 1", "line 6"},
      {h + "POINT_DATA 2\nVECTORS v float\n0 0 0 1 1\n", "truncated",
       "VECTORS array 0 of POINT_DATA"},
      {h + "POINT_DATA 2\nVECTORS v float\n0 0 0 1 1 1 2\n", "unexpected number",
       "more values than the header declares"},
      {h + "POINT_DATA 2\nVECTORS v float\n0 0 0 nan 1 1\n", "non-finite", "line 8"},
      {h + "POINT_DATA 2\nVECTORS v float\n0 0 0 1e39 1 1\n", "non-finite", "line 8"},
      {h + "POINT_DATA 2\nSCALARS s float\n1 2\n", "expected LOOKUP_TABLE", "line 8"},
      {h + "POINT_DATA 2\nVECTORS v complex\n", "unsupported data type (a 7-character token",
       "line 7"},
      {h + "POINT_DATA 2\nSCALARS s int\nLOOKUP_TABLE default\n1 2.5\n",
       "non-integer value in SCALARS array 0", "line 9"},
      {h + "POINT_DATA 2\nFIELD f 1\na 1 3 float\n1 2 3\n", "3 tuples", "POINT_DATA has 2"},
      {h + "SPACING 1 0 1\n", "zero spacing", "line 6"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_POINTS\n"
       "DIMENSIONS 100000 100000 100000\n",
       "exceed", "line 5"},
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_POINTS\n"
       "DIMENSIONS 0 1 1\n",
       "out of range", "line 5"},
      // Absurd but representable sizes are caught before any allocation.
      {"# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET STRUCTURED_GRID\n"
       "DIMENSIONS 1000 1000 1000\nPOINTS 1000000000 float\n0 0 0\n",
       "truncated", "POINTS"},
      {"# vtk DataFile Version 3.0\ntitle\nBINARY\nDATASET STRUCTURED_GRID\n"
       "DIMENSIONS 1000 1000 1000\nPOINTS 1000000000 double\n\x01\x02",
       "truncated", "byte offset"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = write("e" + std::to_string(k) + ".vtk", cases[k].text);
    const std::string msg = io_error([&] { read_vtk_legacy(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
    EXPECT_NE(msg.find(cases[k].expect1), std::string::npos) << k << ": " << msg;
    EXPECT_NE(msg.find(cases[k].expect2), std::string::npos) << k << ": " << msg;
  }
  const std::string missing = file("missing.vtk");
  const std::string msg = io_error([&] { read_vtk_legacy(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
  EXPECT_NE(io_error([&] { read_vtk_legacy(dir_.string()); }).find("directory"), std::string::npos);
}

TEST_F(ReadersTest, VtkNonFiniteCanBeAllowed) {
  const std::string path = write(
      "nan.vtk", std::string(kSmallHeader) + "POINT_DATA 2\nVECTORS v float\n0 0 0 nan 1 1\n");
  VtkReadOptions options;
  options.allow_non_finite = true;
  const StructuredBlock b = read_vtk_legacy(path, options).blocks[0];
  EXPECT_TRUE(std::isnan(b.vectors[1].x()));
}

// Every prefix and many random corruptions of valid files: an IoError or a result, never a
// crash, a hang or another exception.
TEST_F(ReadersTest, VtkGarbageNeverCrashes) {
  const VtkFixture f;
  std::mt19937 rng(7);
  for (bool binary : {false, true}) {
    for (Kind kind : {Kind::uniform, Kind::rectilinear, Kind::curvilinear}) {
      const std::string good = vtk_fixture(f, kind, binary, VtkType::f32, kind == Kind::uniform);
      for (std::size_t len = 0; len < good.size(); len += 3) {
        const std::string path = write("p.vtk", good.substr(0, len));
        try {
          read_vtk_legacy(path);
        } catch (const IoError& e) {
          EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
      }
      for (int trial = 0; trial < 150; ++trial) {
        std::string bad = good;
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int k = 0; k < flips; ++k) bad[rng() % bad.size()] = static_cast<char>(rng());
        const std::string path = write("g.vtk", bad);
        try {
          read_vtk_legacy(path);
        } catch (const IoError& e) {
          EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// PLOT3D fixtures: a test-side writer of every variant

struct P3dBlock {
  std::array<int, 3> dims;
  std::vector<Vec3> xyz;
  std::vector<int> iblank;
  std::array<double, 4> params;
  std::vector<std::array<double, 5>> q;
};

// With markers, multi-block and float64, these dims give a 780-byte file that also fits a single
// block 4x2x4 without markers (read from the markers): the detection must prefer the markers.
std::vector<P3dBlock> p3d_blocks(bool multi) {
  std::vector<P3dBlock> blocks;
  const std::vector<std::array<int, 3>> all = {{3, 2, 4}, {2, 3, 1}};
  for (std::size_t b = 0; b < (multi ? all.size() : 1); ++b) {
    P3dBlock pb;
    pb.dims = all[b];
    const int n = pb.dims[0] * pb.dims[1] * pb.dims[2];
    for (int p = 0; p < n; ++p) {
      pb.xyz.emplace_back(0.5 * p + b, -0.25 * p, 1.0 / (p + 1));  // 1/3 is not exact in float
      pb.iblank.push_back(p % 7 == 3 ? 0 : p % 5 == 0 ? (p % 2 ? -1 : 2) : 1);
      pb.q.push_back({1.0 + 0.5 * (p % 4), 0.1 * p, -2.0 * p, 3.0, 2.5 + p});
    }
    pb.params = {2.95, 0.5 * static_cast<double>(b), 2.1e6, 1.3911};
    blocks.push_back(pb);
  }
  return blocks;
}

// Writes records with or without Fortran markers.
struct RecordWriter {
  Binary out;
  bool markers;
  std::size_t mark = 0;
  void begin() {
    if (!markers) return;
    mark = out.s.size();
    out.i32(0);
  }
  void end() {
    if (!markers) return;
    const auto length = static_cast<std::int32_t>(out.s.size() - mark - 4);
    Binary m{out.big, {}};
    m.i32(length);
    out.s.replace(mark, 4, m.s);
    out.i32(length);
  }
};

// The header both PLOT3D files share: the block count (multi-block only), then every block's dims.
RecordWriter p3d_header(const std::vector<P3dBlock>& blocks, const Plot3dFormat& f) {
  RecordWriter w{{f.big_endian, {}}, f.record_markers};
  if (f.multi_block) {
    w.begin();
    w.out.i32(static_cast<int>(blocks.size()));
    w.end();
  }
  w.begin();
  for (const auto& b : blocks) {
    for (int d : b.dims) w.out.i32(d);
  }
  w.end();
  return w;
}

std::string p3d_grid(const std::vector<P3dBlock>& blocks, const Plot3dFormat& f) {
  RecordWriter w = p3d_header(blocks, f);
  for (const auto& b : blocks) {
    w.begin();
    for (int a = 0; a < 3; ++a) {
      for (const auto& p : b.xyz) w.out.real(p[a], f.float64);
    }
    if (f.iblank) {
      for (int i : b.iblank) w.out.i32(i);
    }
    w.end();
  }
  return w.out.s;
}

std::string p3d_q(const std::vector<P3dBlock>& blocks, const Plot3dFormat& f) {
  RecordWriter w = p3d_header(blocks, f);
  for (const auto& b : blocks) {
    w.begin();
    for (double v : b.params) w.out.real(v, f.float64);
    w.end();
    w.begin();
    for (int a = 0; a < 5; ++a) {
      for (const auto& q : b.q) w.out.real(q[a], f.float64);
    }
    w.end();
  }
  return w.out.s;
}

// A value as stored in float32 or float64. Through a volatile float: GCC 12.2 at -O2/-O3 (SLP
// vectorisation) drops the double -> float -> double round trip of an inlined static_cast when
// three of them build an Eigen vector that is then divided, and the expectations came out
// unrounded.
double as_stored(double v, bool f64) {
  if (f64) return v;
  volatile float f = static_cast<float>(v);
  return f;
}

// The velocity the reader should give: momentum / density of the stored values.
Vec3 velocity_of(const P3dBlock& b, std::size_t p, bool f64) {
  const double rho = as_stored(b.q[p][0], f64);
  const Vec3 m(as_stored(b.q[p][1], f64), as_stored(b.q[p][2], f64), as_stored(b.q[p][3], f64));
  return m / rho;
}

class Plot3dRoundTrip : public ReadersTest, public ::testing::WithParamInterface<int> {
 protected:
  Plot3dFormat format() const {
    const int bits = GetParam();
    Plot3dFormat f;
    f.big_endian = bits & 1;
    f.record_markers = bits & 2;
    f.multi_block = bits & 4;
    f.float64 = bits & 8;
    f.iblank = bits & 16;
    return f;
  }
};

TEST_P(Plot3dRoundTrip, DetectsTheVariantAndReadsBackExactly) {
  const Plot3dFormat f = format();
  const auto blocks = p3d_blocks(f.multi_block);
  const std::string grid = write("g.xyz", p3d_grid(blocks, f));
  const std::string q = write("g.q", p3d_q(blocks, f));
  Plot3dFormats found;
  const StructuredDataset d = read_plot3d(grid, q, {}, &found);
  EXPECT_EQ(found.grid.describe(), f.describe());
  EXPECT_EQ(found.solution.describe(false), f.describe(false));
  ASSERT_EQ(d.blocks.size(), blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const StructuredBlock& r = d.blocks[b];
    const P3dBlock& w = blocks[b];
    EXPECT_EQ(r.kind, Kind::curvilinear);
    EXPECT_EQ(r.dims, w.dims);
    ASSERT_EQ(r.points.size(), w.xyz.size());
    ASSERT_EQ(r.vectors.size(), w.xyz.size());
    if (f.iblank) {
      EXPECT_EQ(r.iblank, w.iblank);
    } else {
      EXPECT_TRUE(r.iblank.empty());
    }
    for (std::size_t p = 0; p < w.xyz.size(); ++p) {
      for (int a = 0; a < 3; ++a) EXPECT_EQ(r.points[p][a], as_stored(w.xyz[p][a], f.float64));
      EXPECT_EQ(r.vectors[p], velocity_of(w, p, f.float64)) << p;
      EXPECT_EQ(r.scalars.at("Density")[p], as_stored(w.q[p][0], f.float64));
      EXPECT_EQ(r.scalars.at("StagnationEnergy")[p], as_stored(w.q[p][4], f.float64));
    }
    EXPECT_EQ(r.parameters.at("fsmach"), as_stored(2.95, f.float64));
    EXPECT_EQ(r.parameters.at("alpha"), 0.5 * static_cast<double>(b));
    EXPECT_EQ(r.parameters.at("re"), 2.1e6);
    EXPECT_EQ(r.parameters.at("time"), as_stored(1.3911, f.float64));
  }
  // Forcing the right format reads the same; the grid alone has no vectors.
  Plot3dOptions o;
  o.byte_order =
      f.big_endian ? Plot3dOptions::ByteOrder::big_endian : Plot3dOptions::ByteOrder::little_endian;
  o.precision = f.float64 ? Plot3dOptions::Precision::float64 : Plot3dOptions::Precision::float32;
  o.record_markers = f.record_markers ? Plot3dOptions::Choice::yes : Plot3dOptions::Choice::no;
  o.multi_block = f.multi_block ? Plot3dOptions::Choice::yes : Plot3dOptions::Choice::no;
  o.iblank = f.iblank ? Plot3dOptions::Choice::yes : Plot3dOptions::Choice::no;
  const StructuredDataset forced = read_plot3d(grid, "", o);
  ASSERT_EQ(forced.blocks.size(), blocks.size());
  EXPECT_EQ(forced.blocks[0].points, d.blocks[0].points);
  EXPECT_TRUE(forced.blocks[0].vectors.empty());
  // Forcing the wrong byte order is an error naming the file.
  o.byte_order =
      f.big_endian ? Plot3dOptions::ByteOrder::little_endian : Plot3dOptions::ByteOrder::big_endian;
  const std::string msg = io_error([&] { read_plot3d(grid, "", o); });
  EXPECT_NE(msg.find(grid), std::string::npos) << msg;
  EXPECT_NE(msg.find("fit no PLOT3D variant"), std::string::npos) << msg;
}

std::string p3d_case_name(const ::testing::TestParamInfo<int>& info) {
  const int bits = info.param;
  return std::string(bits & 1 ? "Big" : "Little") + (bits & 2 ? "Markers" : "Raw") +
         (bits & 4 ? "Multi" : "Single") + (bits & 8 ? "Double" : "Float") +
         (bits & 16 ? "Iblank" : "");
}

INSTANTIATE_TEST_SUITE_P(AllVariants, Plot3dRoundTrip, ::testing::Range(0, 32), p3d_case_name);

TEST_F(ReadersTest, Plot3dErrorsNameFileAndProblem) {
  Plot3dFormat f;  // big-endian float32 single block, as VTK's data
  const auto blocks = p3d_blocks(false);
  const std::string good_grid = p3d_grid(blocks, f);
  const std::string good_q = p3d_q(blocks, f);
  const std::string grid = write("g.xyz", good_grid);

  auto expect = [&](const std::string& grid_path, const std::string& q_path,
                    const std::string& named, std::vector<std::string> parts,
                    const Plot3dOptions& o = {}) {
    const std::string msg = io_error([&] { read_plot3d(grid_path, q_path, o); });
    EXPECT_NE(msg.find(named), std::string::npos) << msg;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " in: " << msg;
  };
  // Missing files.
  expect(file("none.xyz"), "", file("none.xyz"), {"No such file"});
  expect(grid, file("none.q"), file("none.q"), {"No such file"});
  // Truncated grid: says which candidate layout needs what, and where the file ends.
  const std::string cut = write("cut.xyz", good_grid.substr(0, good_grid.size() - 10));
  expect(cut, "", cut,
         {"fit no PLOT3D variant", "truncated", "big-endian, float32, single block",
          "3x2x4: needs " + std::to_string(good_grid.size()), "Z array of block 1"});
  // Garbage.
  expect(write("garbage.xyz", "this is not a PLOT3D file at all, just text\n"), "",
         file("garbage.xyz"), {"fit no PLOT3D variant"});
  expect(write("empty.xyz", ""), "", file("empty.xyz"), {"0 bytes fit no PLOT3D variant"});
  // Non-zero trailing bytes are not accepted; zero ones are (as in bluntfinq.bin).
  expect(write("tail.xyz", good_grid + "junk"), "", file("tail.xyz"), {"not all zero"});
  EXPECT_NO_THROW(read_plot3d(write("zeros.xyz", good_grid + std::string(9, '\0')), ""));
  // Q dimensions that do not match the grid.
  auto other = blocks;
  other[0].dims = {4, 2, 3};
  expect(grid, write("dims.q", p3d_q(other, f)), file("dims.q"),
         {"dimensions mismatch", "block 1 is 4x2x3 but 3x2x4", grid});
  // Block counts that do not match.
  Plot3dFormat multi = f;
  multi.multi_block = true;
  expect(grid, write("multi.q", p3d_q(p3d_blocks(true), multi)), file("multi.q"),
         {"2 block(s)", "has 1"});
  // Zero density: an error by default, blanked on request.
  auto zero = blocks;
  zero[0].q[7][0] = 0;
  const std::string zq = write("zero.q", p3d_q(zero, f));
  expect(grid, zq, zq, {"density 0", "point (1, 0, 1) of block 1", "byte offset"});
  Plot3dOptions blank;
  blank.bad_density = Plot3dOptions::BadDensity::blank;
  const StructuredBlock b = read_plot3d(grid, zq, blank).blocks[0];
  ASSERT_EQ(b.iblank.size(), b.point_count());
  EXPECT_EQ(b.iblank[7], 0);
  EXPECT_EQ(std::count(b.iblank.begin(), b.iblank.end(), 0), 1);
  EXPECT_FALSE(b.valid(7));
  EXPECT_TRUE(std::isnan(b.vectors[7].x()));
  EXPECT_EQ(b.vectors[8], velocity_of(blocks[0], 8, false));
  // Zero density at a point the grid blanks is no error: its velocity is NaN.
  Plot3dFormat fi = f;
  fi.iblank = true;
  const std::string gi = write("i.xyz", p3d_grid(blocks, fi));
  auto zero3 = blocks;
  zero3[0].q[3][0] = 0;  // iblank[3] is 0
  const StructuredBlock bi = read_plot3d(gi, write("zero3.q", p3d_q(zero3, f))).blocks[0];
  EXPECT_EQ(bi.iblank[3], 0);
  EXPECT_TRUE(std::isnan(bi.vectors[3].z()));
  EXPECT_EQ(bi.vectors[4], velocity_of(blocks[0], 4, false));
  // Non-finite coordinates name the point and byte offset.
  auto nan = blocks;
  nan[0].xyz[5].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string ng = write("nan.xyz", p3d_grid(nan, f));
  expect(ng, "", ng,
         {"non-finite Y at point (2, 1, 0) of block 1",
          "byte offset " + std::to_string(12 + 4 * (24 + 5))});
  Plot3dOptions allow;
  allow.allow_non_finite = true;
  EXPECT_TRUE(std::isnan(read_plot3d(ng, "", allow).blocks[0].points[5].y()));
}

// Every prefix and many random corruptions of valid PLOT3D files of several variants: an IoError
// naming a file or a result, never a crash, a hang or another exception.
TEST_F(ReadersTest, Plot3dGarbageNeverCrashes) {
  std::mt19937 rng(11);
  for (int bits : {0, 3, 7, 12, 31}) {
    Plot3dFormat f;
    f.big_endian = bits & 1;
    f.record_markers = bits & 2;
    f.multi_block = bits & 4;
    f.float64 = bits & 8;
    f.iblank = bits & 16;
    const auto blocks = p3d_blocks(f.multi_block);
    const std::string grid = p3d_grid(blocks, f), q = p3d_q(blocks, f);
    const std::string good_grid = write("good.xyz", grid);
    auto attempt = [&](const std::string& g, const std::string& s) {
      try {
        read_plot3d(g, s);
      } catch (const IoError& e) {
        const std::string msg = e.what();
        EXPECT_TRUE(msg.find(g) != std::string::npos || msg.find(s) != std::string::npos) << msg;
      }
    };
    for (std::size_t len = 0; len < grid.size(); len += 5) {
      attempt(write("p.xyz", grid.substr(0, len)), "");
    }
    for (std::size_t len = 0; len < q.size(); len += 5) {
      attempt(good_grid, write("p.q", q.substr(0, len)));
    }
    for (int trial = 0; trial < 100; ++trial) {
      std::string bg = grid, bq = q;
      for (int k = 0; k < 3; ++k) {
        bg[rng() % bg.size()] = static_cast<char>(rng());
        bq[rng() % bq.size()] = static_cast<char>(rng());
      }
      attempt(write("m.xyz", bg), write("m.q", bq));
    }
  }
}

TEST_F(ReadersTest, Plot3dTruncatedRealGridSaysWhere) {
  const std::string real = slurp(kData + "bluntfinxyz.bin");
  const std::string cut = write("bluntfinxyz.bin", real.substr(0, 400000));
  const std::string msg = io_error([&] { read_plot3d(cut, ""); });
  EXPECT_NE(msg.find(cut), std::string::npos) << msg;
  EXPECT_NE(msg.find("big-endian, float32, single block, no record markers, no IBLANK, 1 "
                     "block(s), the first 40x32x32: needs 491532 bytes (truncated: the file ends "
                     "at byte offset 400000, in the Z array of block 1)"),
            std::string::npos)
      << msg;
}

// ---------------------------------------------------------------------------------------------
// Messages never quote a data file's own text

// A scene can name any file the user can read, so every reader's message names the file and the
// place but copies none of the file's text (only words the format defines): a distinctive token
// put wherever each reader reads one (as a keyword, a number, a name, a type, an attribute value)
// must not reach the message.
TEST_F(ReadersTest, MessagesNeverQuoteTheFilesData) {
  const std::string x = "s3cr3t-Tok3n-XYZ";
  using Read = void (*)(const std::string&);
  const Read mesh = [](const std::string& p) { (void)read_mesh(p); };
  const Read legacy = [](const std::string& p) { (void)read_vtk_legacy(p); };
  const Read xml = [](const std::string& p) { (void)read_vtk_xml(p); };
  const Read dataset = [](const std::string& p) { (void)read_vtk_dataset(p); };
  const Read grid = [](const std::string& p) { (void)read_plot3d(p); };
  const Read pvd = [](const std::string& p) { (void)read_pvd(p); };
  struct Case {
    const char* ext;
    std::string text;
    Read read;
  };
  const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
  const std::string ply = "ply\nformat ascii 1.0\n";
  const std::string xyz =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string vtk = "# vtk DataFile Version 3.0\ntitle\nASCII\n";
  const std::string sp = vtk + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n";
  const std::string image =
      "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 0 0 0\"><Piece Extent=\"0 1 0 0 "
      "0 0\"><PointData>";
  const std::string image_end = "</PointData></Piece></ImageData></VTKFile>";
  const std::string vts =
      "<VTKFile type=\"StructuredGrid\"><StructuredGrid WholeExtent=\"0 1 0 0 0 0\"><Piece "
      "Extent=\"0 1 0 0 0 0\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" "
      "format=\"ascii\">";
  const std::string vts_end = "</DataArray></Points></Piece></StructuredGrid></VTKFile>";
  const std::string collection = "<VTKFile type=\"Collection\"><Collection>";
  const std::vector<Case> cases = {
      // OFF (the pre-check): first line, header line, counts, vertices, faces.
      {"off", x + "\n" + tri, mesh},
      {"off", "OFF " + x + "\n1 0 0\n", mesh},
      {"off", "OFF\n" + x + " 1 0\n", mesh},
      {"off", "OFF\n3 1 0\n0 " + x + " 0\n1 0 0\n0 1 0\n3 0 1 2\n", mesh},
      {"off", "OFF\n3 1 0\n" + tri + x + " 0 1 2\n", mesh},
      {"off", "OFF\n3 1 0\n" + tri + "3 0 1 " + x + "\n", mesh},
      {"off", "OFF\n3 1 0\n" + tri + "3 0 1 2 " + x + "\n", mesh},
      // OBJ (the pre-check, then OpenMesh).
      {"obj", x + "\n", mesh},
      {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + x + "\n", mesh},
      {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/" + x + "\n", mesh},
      {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9 " + x + "\n", mesh},
      // PLY: header keywords, format, element and property names and types, counts, values.
      {"ply", x + "\n", mesh},
      {"ply", "ply\nformat " + x + " 1.0\nend_header\n", mesh},
      {"ply", ply + x + " 1\nend_header\n", mesh},
      {"ply", ply + "element " + x + " 1\nproperty float x\nend_header\n", mesh},
      {"ply", ply + "element " + x + " 1\nproperty float x\nend_header\n" + x + "\n", mesh},
      {"ply", ply + "element vertex " + x + "\nend_header\n", mesh},
      {"ply", ply + "element vertex 1\nproperty " + x + " x\nend_header\n", mesh},
      {"ply", ply + "element vertex 1\nproperty float " + x + "\nend_header\n1\n", mesh},
      {"ply", ply + xyz + "property float " + x + "\nend_header\n0 0 0 " + x + "\n", mesh},
      {"ply", ply + xyz + "end_header\n0 0 0\n1 " + x + " 0\n", mesh},
      {"ply",
       ply + xyz + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + tri +
           "3 0 1 " + x + "\n",
       mesh},
      // VTK legacy: every line kind.
      {"vtk", x + "\n", legacy},
      {"vtk", "# vtk DataFile Version 3.0\ntitle\n" + x + "\n", legacy},
      {"vtk", vtk + x + "\n", legacy},
      {"vtk", vtk + "DATASET " + x + "\n", legacy},
      {"vtk", vtk + "DATASET STRUCTURED_POINTS\n" + x + " 1 1 1\n", legacy},
      {"vtk", vtk + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 " + x + " 1\n", legacy},
      {"vtk", vtk + "DATASET STRUCTURED_POINTS\nDIMENSIONS 100000 100000 " + x + "\n", legacy},
      {"vtk", sp + "ORIGIN 0 " + x + " 0\n", legacy},
      {"vtk", sp + "POINT_DATA " + x + "\n", legacy},
      {"vtk", sp + "POINT_DATA 2\n" + x + " v float\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nVECTORS v " + x + "\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nVECTORS " + x + " float\n0 0 0 1\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nVECTORS v float\n0 0 0 1 " + x + " 0\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nSCALARS " + x + " int\nLOOKUP_TABLE default\n1 2.5\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nSCALARS " + x + " float\n1 2\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nFIELD " + x + " 1\n" + x + " 1 3 float\n1 2 3\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nFIELD f 1\n" + x + " " + x + " 2 float\n1 2\n", legacy},
      {"vtk", sp + "POINT_DATA 2\nVECTORS v float\n0 0 0 1 1 1\n" + x + "\n", legacy},
      // VTK XML: elements, attribute values, array names and values.
      {"vti", x + "\n", xml},
      {"vti", "<" + x + "/>", xml},
      {"vti", "<VTKFile type=\"" + x + "\"/>", xml},
      {"vti", "<VTKFile type=\"ImageData\" byte_order=\"" + x + "\"/>", xml},
      {"vti", "<VTKFile type=\"ImageData\" header_type=\"" + x + "\"/>", xml},
      {"vti", "<VTKFile type=\"ImageData\" compressor=\"" + x + "\"/>", xml},
      {"vti", "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 " + x + "\"/></VTKFile>",
       xml},
      {"vti",
       "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 0 0 0\" Spacing=\"" + x +
           "\"/></VTKFile>",
       xml},
      {"vti", image + "<DataArray type=\"" + x + "\" Name=\"s\">1 2</DataArray>" + image_end, xml},
      {"vti",
       image + "<DataArray type=\"Float32\" format=\"" + x + "\">1 2</DataArray>" + image_end, xml},
      {"vti",
       image + "<DataArray type=\"Float32\" Name=\"" + x + "\">1 " + x + "</DataArray>" + image_end,
       xml},
      {"vti", image + "<DataArray type=\"Float32\" Name=\"" + x + "\">1</DataArray>" + image_end,
       xml},
      {"vti",
       image + "<DataArray type=\"Float32\" Name=\"" + x + "\" NumberOfComponents=\"" + x +
           "\">1 2</DataArray>" + image_end,
       xml},
      {"vti",
       image + "<DataArray type=\"Float32\" Name=\"" + x + "\" NumberOfTuples=\"" + x +
           "\">1 2</DataArray>" + image_end,
       xml},
      {"vti",
       image + "<DataArray type=\"Float32\" Name=\"" + x + "\" format=\"binary\">" + x +
           "</DataArray>" + image_end,
       xml},
      {"vti",
       image + "<DataArray type=\"Float32\" Name=\"" + x + "\" format=\"appended\" offset=\"" + x +
           "\"/>" + image_end,
       xml},
      {"vts", vts + "0 0 0 1 " + x + " 0" + vts_end, xml},
      {"vts", vts + "0 0 0 1 0 0 " + x + vts_end, dataset},
      {"vtm",
       "<VTKFile type=\"vtkMultiBlockDataSet\"><vtkMultiBlockDataSet><DataSet index=\"" + x +
           "\" file=\"missing.vti\"/></vtkMultiBlockDataSet></VTKFile>",
       xml},
      // PLOT3D: a text file as a grid (its bytes never become dimensions of a layout).
      {"xyz", x + "\n" + x + "\n" + x + "\n", grid},
      // .pvd: the root type, attribute names and values.
      {"pvd", "<VTKFile type=\"" + x + "\"/>", pvd},
      {"pvd", "<VTKFile " + x + "=" + x + "/>", pvd},
      {"pvd", "<VTKFile " + x + "=\"" + x + "/>", pvd},
      {"pvd", collection + "<DataSet timestep=\"" + x + "\" file=\"a.vtp\"/>", pvd},
      {"pvd", collection + "<DataSet part=\"" + x + "\" file=\"a.vtp\"/>", pvd},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = write("c" + std::to_string(k) + "." + cases[k].ext, cases[k].text);
    const std::string msg = io_error([&] { cases[k].read(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
    EXPECT_EQ(msg.find("s3cr3t"), std::string::npos) << k << ": " << msg;
    EXPECT_EQ(msg.find("Tok3n"), std::string::npos) << k << ": " << msg;
    // READERS_SHOW=1 prints every message, for review.
    if (std::getenv("READERS_SHOW")) std::fprintf(stderr, "%zu: %s\n", k, msg.c_str());
  }
}

// ...but the words the format defines are still named where they are what is wrong.
TEST_F(ReadersTest, MessagesNameTheFormatsOwnWords) {
  const std::string vtk = "# vtk DataFile Version 3.0\ntitle\nASCII\n";
  const std::string sp = vtk + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {vtk + "DATASET unstructured_grid\n", "unsupported DATASET type 'UNSTRUCTURED_GRID'"},
      // The format line missing: the DATASET line is read in its place.
      {"# vtk DataFile Version 3.0\ntitle\nDATASET STRUCTURED_POINTS\n",
       "expected ASCII or BINARY, found DATASET"},
      {sp + "POINTS 2 float\n", "keyword POINTS not expected in a STRUCTURED_POINTS dataset"},
      {sp + "POINT_DATA 2\nFIELD f 1\na 1 2 string\n", "unsupported data type 'string'"},
      {sp + "POINT_DATA 2\nVECTORS v float\n0 0 0 1 1 1\nDIMENSIONS 1 1 1\n",
       "keyword DIMENSIONS not expected in POINT_DATA"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = write("w" + std::to_string(k) + ".vtk", cases[k].first);
    const std::string msg = io_error([&] { (void)read_vtk_legacy(path); });
    EXPECT_NE(msg.find(cases[k].second), std::string::npos) << k << ": " << msg;
  }
  const std::string ply = write("w.ply",
                                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n0 0 q\n");
  EXPECT_NE(
      io_error([&] { (void)read_mesh(ply); }).find("vertex 0 property z is not a finite float"),
      std::string::npos);
  const std::string vti = write("w.vti", "<VTKFile type=\"PolyData\"/>");
  EXPECT_NE(io_error([&] { (void)read_vtk_xml(vti); }).find("unsupported type PolyData"),
            std::string::npos);
}

}  // namespace
}  // namespace bubbles::io
