// Tests of the field readers (io/vtk_legacy, io/plot3d) on the real datasets of data/real
// against SOURCES.md, gzip input, and what every reader's messages may quote. Each format's
// fixtures and error paths: vtk_legacy_test.cpp, plot3d_test.cpp.
#include "tests/io/readers_test_support.h"

namespace bubbles::io {
namespace {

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
