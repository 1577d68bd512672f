// The legacy VTK reader (io/vtk_legacy): procedural fixtures of every variant read back
// exactly, the choice of vectors, and its error paths.
#include "tests/io/readers_test_support.h"

namespace bubbles::io {
namespace {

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

}  // namespace
}  // namespace bubbles::io
