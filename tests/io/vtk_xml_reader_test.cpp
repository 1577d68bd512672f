// Tests of io/vtk_xml_reader: fixtures written by VTK's own writers (tests/io/fixtures/vtk_xml,
// see make_fixtures.py there) read back against the field they sample, files built here in every
// layout, and the error paths (every message names the file, the place and the problem).
#include "io/vtk_xml_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flow/multiblock_field.h"
#include "geometry/exceptions.h"
#include "io/grid_fields.h"
#include "io/scene.h"
#include "tests/support/io_test_files.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;
using Kind = StructuredBlock::Kind;

const std::string kFixtures = std::string(BUBBLES_SOURCE_DIR) + "/tests/io/fixtures/vtk_xml/";

using bubbles::testing::io_error;
using bubbles::testing::slurp;

// The field the fixtures sample (make_fixtures.py).
Vec3 fixture_v(const Vec3& p) {
  return Vec3(p.x() + 2 * p.y(), p.y() - p.z(), 3 * p.z() + p.x() * p.y());
}
double fixture_s(const Vec3& p) {
  return p.x() - p.y() + 4 * p.z();
}

// Checks a block read from a fixture against the sampled field (computed by VTK in doubles from
// the same positions, so equal to rounding).
void expect_fixture_values(const StructuredBlock& b, const std::string& what) {
  ASSERT_EQ(b.vectors.size(), b.point_count()) << what;
  ASSERT_EQ(b.scalars.count("s"), 1u) << what;
  ASSERT_EQ(b.scalars.count("id"), 1u) << what;
  EXPECT_EQ(b.vectors_name, "v") << what;
  for (int k = 0; k < b.dims[2]; ++k) {
    for (int j = 0; j < b.dims[1]; ++j) {
      for (int i = 0; i < b.dims[0]; ++i) {
        const std::size_t n = b.index(i, j, k);
        const Vec3 p = b.point(i, j, k);
        EXPECT_LT((b.vectors[n] - fixture_v(p)).norm(), 1e-12) << what << " point " << n;
        EXPECT_NEAR(b.scalars.at("s")[n], fixture_s(p), 1e-12) << what << " point " << n;
        EXPECT_EQ(b.scalars.at("id")[n], static_cast<double>(n)) << what;
      }
    }
  }
}

TEST(VtkXmlReaderFixtures, ImageDataAppendedRawZlibAndLz4) {
  for (const char* name : {"image-appended-raw-zlib.vti", "image-appended-raw-lz4.vti"}) {
    const StructuredDataset d = read_vtk_xml(kFixtures + name);
    ASSERT_EQ(d.blocks.size(), 1u);
    const StructuredBlock& b = d.blocks[0];
    EXPECT_EQ(b.kind, Kind::uniform);
    EXPECT_EQ(b.dims, (std::array<int, 3>{3, 2, 2}));
    // Extent 1..3 on x: the first point is one spacing past the Origin.
    EXPECT_EQ(b.origin, Vec3(1.0, 0.0, -1.0));
    EXPECT_EQ(b.spacing, Vec3(0.5, 1.0, 2.0));
    expect_fixture_values(b, name);
  }
}

TEST(VtkXmlReaderFixtures, RectilinearBinaryLz4BigEndianUInt64) {
  const StructuredBlock b = read_vtk_xml(kFixtures + "rect-binary-lz4-u64-be.vtr").blocks[0];
  EXPECT_EQ(b.kind, Kind::rectilinear);
  EXPECT_EQ(b.x_coords, (std::vector<double>{0.0, 0.25, 1.0}));
  EXPECT_EQ(b.y_coords, (std::vector<double>{-1.0, 1.0}));
  EXPECT_EQ(b.z_coords, (std::vector<double>{0.0, 0.5}));
  expect_fixture_values(b, "vtr");
}

TEST(VtkXmlReaderFixtures, StructuredGridAsciiAndAppendedBase64AgreeExactly) {
  const StructuredBlock a = read_vtk_xml(kFixtures + "struct-ascii.vts").blocks[0];
  const StructuredBlock b = read_vtk_xml(kFixtures + "struct-appended-base64.vts").blocks[0];
  EXPECT_EQ(a.kind, Kind::curvilinear);
  ASSERT_EQ(a.points.size(), 12u);
  EXPECT_DOUBLE_EQ(a.points[5].x(), 3 * std::cos(0.5));
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.vectors, b.vectors);  // VTK writes ascii doubles round-trip
  EXPECT_EQ(a.scalars, b.scalars);
  expect_fixture_values(a, "vts ascii");
}

TEST(VtkXmlReaderFixtures, MultiBlockReadsBothBlocksIntoOneField) {
  const StructuredDataset d = read_vtk_xml(kFixtures + "two.vtm");
  ASSERT_EQ(d.blocks.size(), 2u);
  EXPECT_EQ(d.blocks[0].kind, Kind::uniform);
  EXPECT_EQ(d.blocks[1].kind, Kind::curvilinear);
  expect_fixture_values(d.blocks[0], "vtm block 0");
  expect_fixture_values(d.blocks[1], "vtm block 1");
  // The same dataset through the one entry for every VTK format, and as a flow field: at the
  // centre of the image block's first cell (the block listed first answers), where trilinear
  // interpolation of the field (linear plus a bilinear xy) is exact.
  const StructuredDataset e = read_vtk_dataset(kFixtures + "two.vtm");
  EXPECT_EQ(e.blocks[1].points, d.blocks[1].points);
  const auto field = make_field(e);
  const Vec3 p = d.blocks[0].origin + 0.5 * d.blocks[0].spacing;
  Vec3 v = Vec3::Zero();
  flow::Validity valid = flow::Validity::outside_domain;
  field->sample(&p, 1, &v, &valid);
  EXPECT_EQ(valid, flow::Validity::valid);
  EXPECT_LT((v - fixture_v(p)).norm(), 1e-12) << v.transpose();
}

TEST(VtkXmlReaderFixtures, SceneVtkFieldTakesAMultiBlockFile) {
  const Scene scene = parse_scene(
      R"({"field": {"type": "vtk", "file": "two.vtm", "vectors": "v"},
          "seeds": [{"type": "box", "name": "b", "centre": [1.5, 0.5, 0], "size": [0.2, 0.2, 0.2]}]})",
      "inline.json", kFixtures);
  const SceneObjects objects = build_scene(scene);
  const auto* multi = dynamic_cast<const flow::MultiBlockField*>(objects.field.get());
  ASSERT_NE(multi, nullptr);
  EXPECT_EQ(multi->block_count(), 2u);
  ASSERT_EQ(objects.seeds.size(), 1u);
  const Vec3 p(1.5, 0.5, 0.25);
  Vec3 v = Vec3::Zero();
  flow::Validity valid = flow::Validity::outside_domain;
  objects.field->sample(&p, 1, &v, &valid);
  EXPECT_EQ(valid, flow::Validity::valid);
  EXPECT_LT((v - fixture_v(p)).norm(), 1e-12);
}

TEST(VtkXmlReaderFixtures, ReadVtkDatasetDispatchesLegacyFiles) {
  const StructuredDataset d =
      read_vtk_dataset(std::string(BUBBLES_SOURCE_DIR) + "/data/real/carotid.vtk.gz");
  ASSERT_EQ(d.blocks.size(), 1u);
  EXPECT_GT(d.blocks[0].vectors.size(), 0u);
}

// ---------------------------------------------------------------------------------------------
// Files built here: one ImageData of 2x2x1 points with a Float64 vector array `v` and a
// Float32 scalar array `s`, in the layout asked for.

struct Layout {
  std::string format = "appended";  // ascii, binary or appended
  bool base64 = false;              // appended encoding
  int header = 4;                   // header_type bytes
  bool big = false;
  bool zlib = false;
};

const std::vector<double> kV = {1, 2, 3, 4, 5, 6, -1, -2, -3, 0.125, 1e-300, 7};
const std::vector<double> kS = {0.5, -1.5, 2.25, 3};

std::string encode(const std::vector<double>& values, bool f32, const Layout& l) {
  std::string raw;
  for (const double d : values) {
    unsigned char b[8];
    std::uint64_t u = 0;
    int n = 8;
    if (f32) {
      const float f = static_cast<float>(d);
      std::uint32_t u32;
      std::memcpy(&u32, &f, 4);
      u = u32;
      n = 4;
    } else {
      std::memcpy(&u, &d, 8);
    }
    for (int k = 0; k < n; ++k) b[l.big ? n - 1 - k : k] = static_cast<unsigned char>(u >> (8 * k));
    raw.append(reinterpret_cast<char*>(b), static_cast<std::size_t>(n));
  }
  const auto header_int = [&](std::uint64_t v) {
    std::string h(static_cast<std::size_t>(l.header), '\0');
    for (int k = 0; k < l.header; ++k) {
      h[static_cast<std::size_t>(l.big ? l.header - 1 - k : k)] = static_cast<char>(v >> (8 * k));
    }
    return h;
  };
  if (!l.zlib) return header_int(raw.size()) + raw;
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
            static_cast<uLong>(raw.size()), 6);
  z.resize(size);
  return header_int(1) + header_int(raw.size()) + header_int(raw.size()) + header_int(z.size()) + z;
}

std::string base64(const std::string& s) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < s.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(s[i]) << 16;
    if (i + 1 < s.size()) v |= static_cast<unsigned char>(s[i + 1]) << 8;
    if (i + 2 < s.size()) v |= static_cast<unsigned char>(s[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < s.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < s.size() ? k[v & 63] : '=';
  }
  return out;
}

std::string ascii(const std::vector<double>& values) {
  std::ostringstream s;
  s.precision(17);
  for (const double d : values) s << d << ' ';
  return s.str();
}

std::string image_file(const Layout& l, const std::string& image_attrs = "") {
  const std::string v = encode(kV, false, l), s = encode(kS, true, l);
  // Inline and appended-base64 data: header and compressed data encoded separately, as VTK does.
  const auto text = [&](const std::vector<double>& values, bool f32) {
    if (l.format == "ascii") return ascii(values);
    const std::string bin = encode(values, f32, l);
    if (!l.zlib) return base64(bin);
    const std::size_t h = static_cast<std::size_t>(4 * l.header);
    return base64(bin.substr(0, h)) + base64(bin.substr(h));
  };
  const bool appended = l.format == "appended";
  const std::string vdata = appended ? (l.base64 ? text(kV, false) : v) : text(kV, false);
  const std::string sdata = appended ? (l.base64 ? text(kS, true) : s) : text(kS, true);
  std::string out =
      std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\"") +
      " byte_order=\"" + (l.big ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
      (l.header == 8 ? "UInt64" : "UInt32") + "\"" +
      (l.zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n" +
      "<ImageData WholeExtent=\"0 1 0 1 0 0\" Origin=\"1 2 3\" Spacing=\"0.5 0.5 1\"" +
      image_attrs + ">\n<Piece Extent=\"0 1 0 1 0 0\">\n<PointData Vectors=\"v\">\n";
  const auto array = [&](const char* type, const char* name, int comps, const std::string& data,
                         std::size_t offset) {
    out += std::string("<DataArray type=\"") + type + "\" Name=\"" + name +
           "\" NumberOfComponents=\"" + std::to_string(comps) + "\" format=\"" + l.format + "\"";
    if (appended) {
      out += " offset=\"" + std::to_string(offset) + "\"/>\n";
    } else {
      out += ">\n" + data + "\n</DataArray>\n";
    }
  };
  array("Float64", "v", 3, vdata, 0);
  array("Float32", "s", 1, sdata, vdata.size());
  out += "</PointData>\n</Piece>\n</ImageData>\n";
  if (appended) {
    out += std::string("<AppendedData encoding=\"") + (l.base64 ? "base64" : "raw") + "\">\n_" +
           vdata + sdata + "\n</AppendedData>\n";
  }
  return out + "</VTKFile>\n";
}

// An ascii ImageData of 2x2x1 points in two pieces of two points each; `s` = 10 i + j.
std::string pieces(const std::string& extent0, const std::string& extent1) {
  const auto piece = [](const std::string& extent, const std::string& values) {
    return "<Piece Extent=\"" + extent +
           "\"><PointData><DataArray type=\"Float64\" Name=\"s\" format=\"ascii\">" + values +
           "</DataArray></PointData></Piece>";
  };
  const bool along_x = extent1 == "1 1 0 1 0 0";
  return "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 1 0 0\">" +
         piece(extent0, "0 10") + piece(extent1, along_x ? "10 11" : "0 1") +
         "</ImageData></VTKFile>";
}

class VtkXmlReaderTest : public bubbles::testing::TempDirTest {};

TEST_F(VtkXmlReaderTest, EveryLayoutReadsBackExactly) {
  int n = 0;
  for (const std::string format : {"ascii", "binary", "appended"}) {
    for (const bool b64 : {false, true}) {
      for (const int header : {4, 8}) {
        for (const bool big : {false, true}) {
          for (const bool zlib : {false, true}) {
            if (format != "appended" && b64) continue;
            const Layout l{format, b64, header, big, zlib};
            const std::string path = write("l" + std::to_string(n++) + ".vti", image_file(l));
            const StructuredBlock b = read_vtk_xml(path).blocks[0];
            ASSERT_EQ(b.vectors.size(), 4u) << path;
            for (std::size_t p = 0; p < 4; ++p) {
              EXPECT_EQ(b.vectors[p], Vec3(kV[3 * p], kV[3 * p + 1], kV[3 * p + 2])) << path;
              EXPECT_EQ(b.scalars.at("s")[p], static_cast<double>(static_cast<float>(kS[p])));
            }
            EXPECT_EQ(b.origin, Vec3(1, 2, 3));
            EXPECT_EQ(b.point(1, 1, 0), Vec3(1.5, 2.5, 3));
          }
        }
      }
    }
  }
  EXPECT_EQ(n, 32);  // 8 each: ascii, binary, appended raw, appended base64
}

TEST_F(VtkXmlReaderTest, VectorsChosenByNameThenAttributeThenFirst) {
  const std::string three =
      "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 0 0 0 0 0\"><Piece Extent=\"0 0 0 0 "
      "0 0\"><PointData ACTIVE><DataArray type=\"Float32\" Name=\"a\" NumberOfComponents=\"3\" "
      "format=\"ascii\">1 2 3</DataArray><DataArray type=\"Int8\" Name=\"b\" "
      "NumberOfComponents=\"3\" format=\"ascii\">-4 5 6</DataArray><DataArray type=\"String\" "
      "Name=\"names\" format=\"ascii\">104 105 0</DataArray></PointData></Piece></ImageData>"
      "</VTKFile>";
  const auto with = [&](const std::string& active) {
    std::string t = three;
    t.replace(t.find("ACTIVE"), 6, active);
    return t;
  };
  EXPECT_EQ(read_vtk_xml(write("f.vti", with(""))).blocks[0].vectors_name, "a");
  const StructuredBlock b = read_vtk_xml(write("g.vti", with("Vectors=\"b\""))).blocks[0];
  EXPECT_EQ(b.vectors_name, "b");
  EXPECT_EQ(b.vectors[0], Vec3(-4, 5, 6));
  EXPECT_TRUE(b.scalars.empty());  // the String array is skipped
  VtkReadOptions options;
  options.vectors = "a";
  EXPECT_EQ(read_vtk_xml(write("h.vti", with("Vectors=\"b\"")), options).blocks[0].vectors[0],
            Vec3(1, 2, 3));
  options.vectors = "nonesuch";
  EXPECT_NE(io_error([&] { read_vtk_xml(file("h.vti"), options); }).find("'nonesuch'"),
            std::string::npos);
}

TEST_F(VtkXmlReaderTest, ErrorsNameFilePlaceAndProblem) {
  struct Case {
    std::string text, expect1, expect2;
  };
  const Layout raw;
  const std::string good = image_file(raw);
  const auto replaced = [](std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  };
  Layout b64;
  b64.format = "binary";
  Layout zlib;
  zlib.zlib = true;
  const std::string zgood = image_file(zlib);
  const std::size_t zdata = zgood.find("\n_") + 2;
  std::string zcorrupt = zgood;
  zcorrupt[zdata + 16 + 4] ^= 0x55;  // inside v's compressed block, past the 16-byte header
  const std::string big_extent =
      "<VTKFile type=\"ImageData\" compressor=\"vtkZLibDataCompressor\"><ImageData WholeExtent=\"0 "
      "1023 0 1023 0 255\"><Piece Extent=\"0 1023 0 1023 0 255\"><PointData><DataArray "
      "type=\"Float64\" Name=\"s\" format=\"appended\" offset=\"0\"/></PointData></Piece>"
      "</ImageData><AppendedData encoding=\"raw\">_";
  std::string bomb = big_extent;
  // 2048 blocks of 1 MiB (2 GiB, the extent's 268 million doubles) from 20 bytes each.
  std::vector<std::uint32_t> header = {2048u, 1u << 20, 0u};
  header.resize(3 + 2048, 20u);
  bomb.append(reinterpret_cast<const char*>(header.data()), 4 * header.size());
  bomb += std::string(2048 * 20, 'x') + "</AppendedData></VTKFile>";

  const std::vector<Case> cases = {
      {"", "malformed XML", "line 1"},
      {"<VTKFile type=\"ImageData\"><ImageData>", "malformed XML", "line 1"},
      {"<?xml version=\"1.0\"?>\n<!DOCTYPE x [<!ENTITY a \"b\">]><VTKFile/>", "DOCTYPE", "line 2"},
      {"<NotVTK/>", "not a VTK XML file", "line 1, column 1"},
      {"<VTKFile type=\"PolyData\"/>", "unsupported type", "ImageData, RectilinearGrid"},
      {"<VTKFile type=\"PImageData\"/>", "parallel", "line 1"},
      {replaced(good, "LittleEndian", "MiddleEndian"), "unknown byte_order", "line 2"},
      {replaced(good, "UInt32", "UInt16"), "unknown header_type", "line 2"},
      {replaced(good, "<VTKFile", "<VTKFile compressor=\"vtkLZMADataCompressor\""),
       "unsupported compressor", "vtkLZ4DataCompressor"},
      {replaced(good, "WholeExtent=\"0 1 0 1 0 0\"", "WholeExtent=\"0 1 0 1\""), "WholeExtent",
       "6 numbers"},
      {replaced(good, "WholeExtent=\"0 1 0 1 0 0\"", "WholeExtent=\"0 1 3 1 0 0\""),
       "empty range on axis y", "line 3"},
      {replaced(good, "Spacing=\"0.5 0.5 1\"", "Spacing=\"0.5 -0.5 1\""),
       "Spacing must be positive", "line 3"},
      {replaced(good, "Origin=\"1 2 3\"", "Direction=\"0 1 0 1 0 0 0 0 1\""), "Direction",
       "line 3"},
      {replaced(good, "Piece Extent=\"0 1 0 1 0 0\"", "Piece Extent=\"0 1 0 0 0 0\""),
       "gives 16 bytes", "2 values of 4 bytes take 8"},
      {pieces("0 1 0 0 0 0", "0 0 0 1 0 0"), "uncovered", "point (1, 1, 0)"},
      {pieces("0 1 0 0 0 0", "0 2 0 1 0 0"), "truncated", "6 values expected"},
      {replaced(good, "Float64", "Float128"), "unsupported type", "line 6"},
      {replaced(good, "format=\"appended\"", "format=\"hex\""), "unknown format", "line 6"},
      {replaced(good, "NumberOfComponents=\"3\"", "NumberOfComponents=\"0\""), "NumberOfComponents",
       "line 6"},
      {replaced(good, "offset=\"0\"", "offset=\"100000\""), "beyond", "appended data"},
      {replaced(good, "encoding=\"raw\"", "encoding=\"hex\""), "unknown encoding", "line 11"},
      {replaced(good, "\n_", "\nX"), "'_' marker", "byte offset"},
      {replaced(good, "</PointData>", "</PointData><AppendedData/>"), "AppendedData",
       "byte offset"},
      // The header says 95 bytes, 4 vectors of Float64 take 96.
      {replaced(good, std::string("\x60\0\0\0", 4), std::string("\x5f\0\0\0", 4)), "gives 95 bytes",
       "take 96"},
      // Cut 3 bytes into the values of `s` (after v's 4 + 96 bytes and its own 4-byte header).
      {good.substr(0, good.find("\n_") + 2 + 100 + 4 + 3), "truncated at byte offset",
       "needs 16 bytes but at most 3"},
      {zcorrupt, "not zlib data", "block 0"},
      {bomb, "compression bomb", "line 1"},
      {replaced(image_file(b64), "format=\"binary\">\n", "format=\"binary\">\n!"),
       "bad base64 character", "line 6"},
      {replaced(image_file(b64), "format=\"binary\">\n", "format=\"binary\">\nA==="),
       "bad base64 group", "line 6"},
      {replaced(image_file(Layout{"ascii"}), "0.125", "0.125 x"), "bad number", "line 6"},
      {replaced(image_file(Layout{"ascii"}), "0.125", "nan"), "non-finite", "value 9"},
      {replaced(image_file(Layout{"ascii"}), "0.125", ""), "truncated", "11"},
      {replaced(image_file(Layout{"ascii"}), "0.125", "0.125 8"), "more than the 12 values",
       "line 6"},
      {"<VTKFile type=\"RectilinearGrid\"><RectilinearGrid WholeExtent=\"0 1 0 0 0 0\"><Piece "
       "Extent=\"0 1 0 0 0 0\"><Coordinates><DataArray type=\"Float32\" format=\"ascii\">1 "
       "0</DataArray><DataArray type=\"Float32\" format=\"ascii\">0</DataArray><DataArray "
       "type=\"Float32\" format=\"ascii\">0</DataArray></Coordinates></Piece></RectilinearGrid>"
       "</VTKFile>",
       "strictly increasing", "x coordinates"},
      {"<VTKFile type=\"RectilinearGrid\"><RectilinearGrid WholeExtent=\"0 1 0 0 0 0\"><Piece "
       "Extent=\"0 1 0 0 0 0\"><Coordinates/></Piece></RectilinearGrid></VTKFile>",
       "3 DataArrays", "line 1"},
      {"<VTKFile type=\"StructuredGrid\"><StructuredGrid WholeExtent=\"0 1 0 0 0 0\"><Piece "
       "Extent=\"0 1 0 0 0 0\"></Piece></StructuredGrid></VTKFile>",
       "exactly one <Points>", "line 1"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = write("e" + std::to_string(k) + ".vti", cases[k].text);
    const std::string msg = io_error([&] { read_vtk_xml(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
    EXPECT_NE(msg.find(cases[k].expect1), std::string::npos) << k << ": " << msg;
    EXPECT_NE(msg.find(cases[k].expect2), std::string::npos) << k << ": " << msg;
  }
}

TEST_F(VtkXmlReaderTest, PiecesAreAssembledIntoTheWholeExtent) {
  // Pieces (0..1, 0) and (1, 0..1) share the point (1, 0); (0, 1) is in neither.
  std::string msg =
      io_error([&] { read_vtk_xml(write("p.vti", pieces("0 1 0 0 0 0", "1 1 0 1 0 0"))); });
  EXPECT_NE(msg.find("point (0, 1, 0)"), std::string::npos) << msg;
  std::string three = pieces("0 1 0 0 0 0", "1 1 0 1 0 0");
  three.insert(three.find("</ImageData>"),
               "<Piece Extent=\"0 0 1 1 0 0\"><PointData><DataArray type=\"Float64\" Name=\"s\" "
               "format=\"ascii\">1</DataArray></PointData></Piece>");
  const StructuredBlock b = read_vtk_xml(write("q.vti", three)).blocks[0];
  EXPECT_EQ(b.dims, (std::array<int, 3>{2, 2, 1}));
  EXPECT_EQ(b.scalars.at("s"), (std::vector<double>{0, 10, 1, 11}));
}

TEST_F(VtkXmlReaderTest, NonFiniteCanBeAllowed) {
  Layout l{"ascii"};
  std::string text = image_file(l);
  text.replace(text.find("0.125"), 5, "nan");
  const std::string path = write("nan.vti", text);
  VtkReadOptions options;
  options.allow_non_finite = true;
  EXPECT_TRUE(std::isnan(read_vtk_xml(path, options).blocks[0].vectors[3].x()));
}

TEST_F(VtkXmlReaderTest, MissingDirectoryFifoAndBadBlocksAreRefused) {
  const std::string missing = file("missing.vti");
  std::string msg = io_error([&] { read_vtk_dataset(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  EXPECT_NE(io_error([&] { read_vtk_xml(dir_.string()); }).find("directory"), std::string::npos);
  const std::string fifo = file("fifo.vti");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(io_error([&] { read_vtk_xml(fifo); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(io_error([&] { read_vtk_dataset(fifo); }).find("not a regular file"),
            std::string::npos);

  write("poly.vtp", "<VTKFile type=\"PolyData\"><PolyData/></VTKFile>");
  write("bad.vti",
        "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 0 0 0 0 0\"><Piece "
        "Extent=\"0 0 0 0 0 0\"><PointData><DataArray type=\"Float32\" format=\"ascii\">"
        "1 2</DataArray></PointData></Piece></ImageData></VTKFile>");
  const auto vtm = [&](const std::string& name, const std::string& block) {
    return write(name,
                 "<VTKFile type=\"vtkMultiBlockDataSet\">\n<vtkMultiBlockDataSet>\n"
                 "<Block index=\"0\"><DataSet index=\"7\" file=\"" +
                     block + "\"/></Block>\n</vtkMultiBlockDataSet></VTKFile>");
  };
  const std::string a = vtm("a.vtm", "poly.vtp");
  msg = io_error([&] { read_vtk_xml(a); });
  EXPECT_NE(msg.find(a), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("poly.vtp"), std::string::npos) << msg;
  EXPECT_NE(msg.find("in a .vtm block"), std::string::npos) << msg;
  msg = io_error([&] { read_vtk_xml(vtm("b.vtm", "b.vtm")); });  // itself: refused, no recursion
  EXPECT_NE(msg.find("unsupported type"), std::string::npos) << msg;
  msg = io_error([&] { read_vtk_xml(vtm("c.vtm", "nonesuch.vti")); });
  EXPECT_NE(msg.find("nonesuch.vti"), std::string::npos) << msg;
  EXPECT_NE(msg.find("DataSet index 7"), std::string::npos) << msg;
  msg = io_error([&] { read_vtk_xml(vtm("d.vtm", "bad.vti")); });
  EXPECT_NE(msg.find("more than the 1 values"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.vti"), std::string::npos) << msg;
}

// Every prefix of the fixtures and many random corruptions: an IoError or a result, never a
// crash, a hang or another exception (the fuzz target goes further: fuzz/fuzz_vtk_xml.cpp).
TEST_F(VtkXmlReaderTest, GarbageNeverCrashes) {
  std::mt19937 rng(11);
  int results = 0, errors = 0;
  for (const char* name :
       {"image-appended-raw-zlib.vti", "image-appended-raw-lz4.vti", "rect-binary-lz4-u64-be.vtr",
        "struct-appended-base64.vts", "struct-ascii.vts"}) {
    const std::string original = slurp(kFixtures + name);
    ASSERT_FALSE(original.empty()) << name;
    for (int trial = 0; trial < 120; ++trial) {
      std::string s = original;
      if (trial < 40) {
        s.resize(rng() % s.size());
      } else {
        for (int flips = 1 + static_cast<int>(rng() % 4); flips > 0; --flips) {
          s[rng() % s.size()] = static_cast<char>(rng());
        }
      }
      const std::string path = write("g.vti", s);
      try {
        (void)read_vtk_xml(path);
        ++results;
      } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        ++errors;
      }
    }
  }
  EXPECT_GT(errors, 400);  // most of the 600 corruptions are caught
  EXPECT_GT(results, 0);   // some touch only values or attributes VTK's reader ignores too
}

}  // namespace
}  // namespace bubbles::io
