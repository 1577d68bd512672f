// The PLOT3D reader (io/plot3d): a test-side writer of every variant, read back exactly with the
// variant detected, and its error paths.
#include "tests/io/readers_test_support.h"
#include "tests/support/plot3d_writer.h"

namespace bubbles::io {
namespace {

// ---------------------------------------------------------------------------------------------
// PLOT3D fixtures: a test-side writer of every variant

using P3dBlock = bubbles::testing::Plot3dBlockData;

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
  const std::string grid = write("g.xyz", bubbles::testing::plot3d_grid_bytes(blocks, f));
  const std::string q = write("g.q", bubbles::testing::plot3d_q_bytes(blocks, f));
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
  const std::string good_grid = bubbles::testing::plot3d_grid_bytes(blocks, f);
  const std::string good_q = bubbles::testing::plot3d_q_bytes(blocks, f);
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
  expect(grid, write("dims.q", bubbles::testing::plot3d_q_bytes(other, f)), file("dims.q"),
         {"dimensions mismatch", "block 1 is 4x2x3 but 3x2x4", grid});
  // Block counts that do not match.
  Plot3dFormat multi = f;
  multi.multi_block = true;
  expect(grid, write("multi.q", bubbles::testing::plot3d_q_bytes(p3d_blocks(true), multi)),
         file("multi.q"), {"2 block(s)", "has 1"});
  // Zero density: an error by default, blanked on request.
  auto zero = blocks;
  zero[0].q[7][0] = 0;
  const std::string zq = write("zero.q", bubbles::testing::plot3d_q_bytes(zero, f));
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
  const std::string gi = write("i.xyz", bubbles::testing::plot3d_grid_bytes(blocks, fi));
  auto zero3 = blocks;
  zero3[0].q[3][0] = 0;  // iblank[3] is 0
  const StructuredBlock bi =
      read_plot3d(gi, write("zero3.q", bubbles::testing::plot3d_q_bytes(zero3, f))).blocks[0];
  EXPECT_EQ(bi.iblank[3], 0);
  EXPECT_TRUE(std::isnan(bi.vectors[3].z()));
  EXPECT_EQ(bi.vectors[4], velocity_of(blocks[0], 4, false));
  // Non-finite coordinates name the point and byte offset.
  auto nan = blocks;
  nan[0].xyz[5].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string ng = write("nan.xyz", bubbles::testing::plot3d_grid_bytes(nan, f));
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
    const std::string grid = bubbles::testing::plot3d_grid_bytes(blocks, f),
                      q = bubbles::testing::plot3d_q_bytes(blocks, f);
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

}  // namespace
}  // namespace bubbles::io
