#include "io/plot3d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "io/file_bytes.h"

namespace bubbles::io {

std::string Plot3dFormat::describe(bool grid) const {
  std::string s = big_endian ? "big-endian" : "little-endian";
  s += float64 ? ", float64" : ", float32";
  s += multi_block ? ", multi-block" : ", single block";
  s += record_markers ? ", record markers" : ", no record markers";
  if (grid) s += iblank ? ", IBLANK" : ", no IBLANK";
  return s;
}

namespace {

using Options = Plot3dOptions;
constexpr std::uint64_t kMaxPoints = std::numeric_limits<int>::max();  // per block
constexpr std::uint64_t kMaxTotalPoints = std::uint64_t{1} << 40;

struct BlockLayout {
  std::array<int, 3> dims{};
  std::uint64_t points = 0;
  std::uint64_t params = 0;  // Q: offset of the 4 header reals
  std::uint64_t data = 0;    // offset of the first array
};

struct Layout {
  Plot3dFormat format;
  std::vector<BlockLayout> blocks;
  std::uint64_t end = 0;  // bytes the layout accounts for
};

class Bytes {
 public:
  Bytes(const std::string& bytes, bool big) : b_(bytes), big_(big) {}
  std::uint64_t size() const { return b_.size(); }
  std::uint64_t u(std::uint64_t at, int n) const {
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k) {
      const auto byte = static_cast<unsigned char>(b_[at + (big_ ? k : n - 1 - k)]);
      v = (v << 8) | byte;
    }
    return v;
  }
  bool i32(std::uint64_t at, std::int64_t& out) const {
    if (at + 4 > b_.size()) return false;
    out = static_cast<std::int32_t>(static_cast<std::uint32_t>(u(at, 4)));
    return true;
  }
  double real(std::uint64_t at, bool float64) const {
    if (float64) {
      const std::uint64_t v = u(at, 8);
      double d;
      std::memcpy(&d, &v, 8);
      return d;
    }
    const auto v = static_cast<std::uint32_t>(u(at, 4));
    float f;
    std::memcpy(&f, &v, 4);
    return f;
  }

 private:
  const std::string& b_;
  bool big_;
};

// The layout of a grid (`grid`) or Q file under `format`, or nullopt when its header does not
// read as one (markers that do not match, absurd counts). The layout may end past the file.
std::optional<Layout> layout(const std::string& bytes, const Plot3dFormat& format, bool grid) {
  const Bytes in(bytes, format.big_endian);
  const bool m = format.record_markers;
  const std::uint64_t real = format.float64 ? 8 : 4;
  Layout out;
  out.format = format;
  std::uint64_t pos = 0;
  std::int64_t v = 0;
  // A record of `length` bytes at pos: checks its leading marker, and its trailing one if the
  // file reaches it; returns the offset of its content.
  auto record = [&](std::uint64_t length, std::uint64_t& content) -> bool {
    if (!m) {
      content = pos;
      pos += length;
      return true;
    }
    if (length > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max())) {
      return false;
    }
    if (!in.i32(pos, v) || static_cast<std::uint64_t>(v) != length) return false;
    content = pos + 4;
    pos += 8 + length;
    std::int64_t tail = 0;
    if (pos <= in.size() && (!in.i32(pos - 4, tail) || tail != v)) return false;
    return true;
  };
  std::uint64_t at = 0;
  std::int64_t nblocks = 1;
  if (format.multi_block) {
    if (!record(4, at) || !in.i32(at, nblocks)) return std::nullopt;
    if (nblocks < 1 || static_cast<std::uint64_t>(nblocks) > in.size() / 12) return std::nullopt;
  }
  const auto nb = static_cast<std::uint64_t>(nblocks);
  if (!record(12 * nb, at) || at + 12 * nb > in.size()) return std::nullopt;
  std::uint64_t total = 0;
  out.blocks.resize(nb);
  for (std::uint64_t b = 0; b < nb; ++b) {
    std::uint64_t n = 1;
    for (int a = 0; a < 3; ++a) {
      in.i32(at + 12 * b + 4 * static_cast<std::uint64_t>(a), v);
      if (v < 1 || static_cast<std::uint64_t>(v) > kMaxPoints) return std::nullopt;
      out.blocks[b].dims[static_cast<std::size_t>(a)] = static_cast<int>(v);
      n *= static_cast<std::uint64_t>(v);
      if (n > kMaxPoints) return std::nullopt;
    }
    out.blocks[b].points = n;
    total += n;
    // A bound against overflow below; nothing is allocated before a layout fits the file.
    if (total > kMaxTotalPoints) return std::nullopt;
  }
  for (auto& block : out.blocks) {
    if (grid) {
      const std::uint64_t length = block.points * (3 * real + (format.iblank ? 4 : 0));
      if (!record(length, block.data)) return std::nullopt;
    } else {
      if (!record(4 * real, block.params)) return std::nullopt;
      if (!record(5 * real * block.points, block.data)) return std::nullopt;
    }
  }
  out.end = pos;
  return out;
}

bool all_zero(const std::string& bytes, std::uint64_t from) {
  for (std::uint64_t k = from; k < bytes.size(); ++k) {
    if (bytes[k] != 0) return false;
  }
  return true;
}

std::string dims_text(const std::array<int, 3>& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

// Where `offset` lies in a layout (for truncation messages).
std::string place_in(const Layout& l, std::uint64_t offset, bool grid) {
  const std::uint64_t real = l.format.float64 ? 8 : 4;
  for (std::size_t b = 0; b < l.blocks.size(); ++b) {
    const BlockLayout& bl = l.blocks[b];
    const std::uint64_t start = grid ? bl.data : bl.params;
    const std::uint64_t arrays = grid ? (l.format.iblank ? 4 : 3) : 5;
    const std::uint64_t end = bl.data + bl.points * real * arrays;
    if (offset >= start && offset < end + (l.format.record_markers ? 4 : 0)) {
      if (offset < bl.data) return "the header reals of block " + std::to_string(b + 1);
      const std::uint64_t k = (offset - bl.data) / (bl.points * real);
      static const char* grid_names[] = {"X", "Y", "Z", "IBLANK"};
      static const char* q_names[] = {"density", "x momentum", "y momentum", "z momentum",
                                      "energy"};
      if (k >= arrays) return "the record end of block " + std::to_string(b + 1);
      return std::string("the ") + (grid ? grid_names[k] : q_names[k]) + " array of block " +
             std::to_string(b + 1);
    }
  }
  return "the header";
}

Layout detect(const std::string& path, const std::string& bytes, const Options& options,
              bool grid) {
  const char* what = grid ? "grid" : "solution (Q)";
  std::vector<Layout> exact, zero_tail;
  std::vector<std::pair<double, std::string>> tried;  // (how far from the size, description)
  for (int big = 1; big >= 0; --big) {
    if (options.byte_order == Options::ByteOrder::big_endian && !big) continue;
    if (options.byte_order == Options::ByteOrder::little_endian && big) continue;
    for (int markers = 0; markers < 2; ++markers) {
      if (options.record_markers == Options::Choice::yes && !markers) continue;
      if (options.record_markers == Options::Choice::no && markers) continue;
      for (int multi = 0; multi < 2; ++multi) {
        if (options.multi_block == Options::Choice::yes && !multi) continue;
        if (options.multi_block == Options::Choice::no && multi) continue;
        for (int f64 = 0; f64 < 2; ++f64) {
          if (options.precision == Options::Precision::float32 && f64) continue;
          if (options.precision == Options::Precision::float64 && !f64) continue;
          for (int ib = 0; ib < (grid ? 2 : 1); ++ib) {
            if (grid && options.iblank == Options::Choice::yes && !ib) continue;
            if (grid && options.iblank == Options::Choice::no && ib) continue;
            Plot3dFormat format;
            format.big_endian = big != 0;
            format.record_markers = markers != 0;
            format.multi_block = multi != 0;
            format.float64 = f64 != 0;
            format.iblank = ib != 0;
            auto l = layout(bytes, format, grid);
            if (!l) continue;
            if (l->end == bytes.size()) {
              exact.push_back(std::move(*l));
              continue;
            }
            std::string d = format.describe(grid) + ", " + std::to_string(l->blocks.size()) +
                            " block(s), the first " + dims_text(l->blocks[0].dims) + ": needs " +
                            std::to_string(l->end) + " bytes";
            if (l->end > bytes.size()) {
              d += " (truncated: the file ends at byte offset " + std::to_string(bytes.size()) +
                   ", in " + place_in(*l, bytes.size(), grid) + ")";
            } else if (all_zero(bytes, l->end)) {
              zero_tail.push_back(std::move(*l));
              continue;
            } else {
              d += " (then " + std::to_string(bytes.size() - l->end) +
                   " trailing bytes that are not all zero)";
            }
            const double ratio =
                static_cast<double>(l->end) / static_cast<double>(bytes.size() + 1);
            tried.emplace_back(std::abs(std::log(ratio)), d);
          }
        }
      }
    }
  }
  auto ambiguous = [&](const std::vector<Layout>& fits) {
    std::string s = "cannot read PLOT3D " + std::string(what) + " file '" + path + "': its " +
                    std::to_string(bytes.size()) + " bytes fit several PLOT3D variants:";
    for (const auto& l : fits) s += " [" + l.format.describe(grid) + "]";
    throw IoError(s + "; choose one through Plot3dOptions");
  };
  // Several fits: a layout whose record markers all match its records is strong evidence (a
  // layout without markers has no internal check), so a single such layout is taken.
  auto choose = [&](std::vector<Layout>& fits) -> std::optional<Layout> {
    if (fits.empty()) return std::nullopt;
    if (fits.size() == 1) return std::move(fits[0]);
    std::vector<Layout> marked;
    for (auto& l : fits) {
      if (l.format.record_markers) marked.push_back(l);
    }
    if (marked.size() == 1) return std::move(marked[0]);
    ambiguous(fits);
    return std::nullopt;
  };
  if (auto l = choose(exact)) return std::move(*l);
  if (auto l = choose(zero_tail)) return std::move(*l);
  std::string s = "cannot read PLOT3D " + std::string(what) + " file '" + path + "': its " +
                  std::to_string(bytes.size()) +
                  " bytes fit no PLOT3D variant (3D, single or multi-block, either byte order, "
                  "float32 or float64, with or without record markers" +
                  (grid ? ", with or without IBLANK" : "") + ", as allowed by the options)";
  if (tried.empty()) {
    s += "; no header reads as block dimensions in any of them";
  } else {
    std::stable_sort(tried.begin(), tried.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    s += "; the headers that read as dimensions give (closest first):";
    for (std::size_t k = 0; k < tried.size() && k < 6; ++k) {
      s += (k ? "; " : " ") + tried[k].second;
    }
    if (tried.size() > 6) s += "; and " + std::to_string(tried.size() - 6) + " more";
  }
  throw IoError(s);
}

struct Reader {
  const std::string& path;
  const std::string& bytes;
  const Layout& layout;
  const Options& options;
  const char* what;

  std::string point_text(std::size_t b, const BlockLayout& bl, std::uint64_t n) const {
    const auto ni = static_cast<std::uint64_t>(bl.dims[0]);
    const auto nj = static_cast<std::uint64_t>(bl.dims[1]);
    return "point (" + std::to_string(n % ni) + ", " + std::to_string(n / ni % nj) + ", " +
           std::to_string(n / (ni * nj)) + ") of block " + std::to_string(b + 1);
  }
  [[noreturn]] void fail(std::uint64_t offset, const std::string& message) const {
    throw IoError("cannot read PLOT3D " + std::string(what) + " file '" + path + "': byte offset " +
                  std::to_string(offset) + ": " + message);
  }
  // Array `k` (0-based) of block b, checked finite unless allowed.
  std::vector<double> array(std::size_t b, int k, const char* name) const {
    const BlockLayout& bl = layout.blocks[b];
    const Bytes in(bytes, layout.format.big_endian);
    const std::uint64_t real = layout.format.float64 ? 8 : 4;
    const std::uint64_t start = bl.data + static_cast<std::uint64_t>(k) * bl.points * real;
    std::vector<double> out(bl.points);
    for (std::uint64_t n = 0; n < bl.points; ++n) {
      out[n] = in.real(start + n * real, layout.format.float64);
      if (!std::isfinite(out[n]) && !options.allow_non_finite) {
        fail(start + n * real, "non-finite " + std::string(name) + " at " + point_text(b, bl, n));
      }
    }
    return out;
  }
};

}  // namespace

StructuredDataset read_plot3d(const std::string& grid_path, const std::string& solution_path,
                              const Plot3dOptions& options, Plot3dFormats* formats) {
  const std::string grid_bytes = read_file_bytes(grid_path, options.max_bytes);
  const Layout grid = detect(grid_path, grid_bytes, options, true);
  const Reader gr{grid_path, grid_bytes, grid, options, "grid"};
  StructuredDataset dataset;
  dataset.blocks.resize(grid.blocks.size());
  for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
    const BlockLayout& bl = grid.blocks[b];
    StructuredBlock& block = dataset.blocks[b];
    block.dims = bl.dims;
    block.kind = StructuredBlock::Kind::curvilinear;
    const auto x = gr.array(b, 0, "X");
    const auto y = gr.array(b, 1, "Y");
    const auto z = gr.array(b, 2, "Z");
    block.points.resize(bl.points);
    for (std::uint64_t n = 0; n < bl.points; ++n) block.points[n] = Vec3(x[n], y[n], z[n]);
    if (grid.format.iblank) {
      const Bytes in(grid_bytes, grid.format.big_endian);
      const std::uint64_t start = bl.data + 3 * bl.points * (grid.format.float64 ? 8 : 4);
      block.iblank.resize(bl.points);
      for (std::uint64_t n = 0; n < bl.points; ++n) {
        std::int64_t v = 0;
        in.i32(start + 4 * n, v);
        block.iblank[n] = static_cast<int>(v);
      }
    }
  }
  if (formats != nullptr) formats->grid = grid.format;
  if (solution_path.empty()) return dataset;

  const std::string q_bytes = read_file_bytes(solution_path, options.max_bytes);
  const Layout q = detect(solution_path, q_bytes, options, false);
  const Reader qr{solution_path, q_bytes, q, options, "solution (Q)"};
  if (q.blocks.size() != grid.blocks.size()) {
    throw IoError("cannot read PLOT3D solution (Q) file '" + solution_path + "': it has " +
                  std::to_string(q.blocks.size()) + " block(s) but the grid '" + grid_path +
                  "' has " + std::to_string(grid.blocks.size()));
  }
  for (std::size_t b = 0; b < q.blocks.size(); ++b) {
    if (q.blocks[b].dims != grid.blocks[b].dims) {
      throw IoError("cannot read PLOT3D solution (Q) file '" + solution_path +
                    "': dimensions mismatch: block " + std::to_string(b + 1) + " is " +
                    dims_text(q.blocks[b].dims) + " but " + dims_text(grid.blocks[b].dims) +
                    " in the grid '" + grid_path + "'");
    }
  }
  const Bytes in(q_bytes, q.format.big_endian);
  const std::uint64_t real = q.format.float64 ? 8 : 4;
  for (std::size_t b = 0; b < q.blocks.size(); ++b) {
    const BlockLayout& bl = q.blocks[b];
    StructuredBlock& block = dataset.blocks[b];
    static const char* names[] = {"fsmach", "alpha", "re", "time"};
    for (std::uint64_t k = 0; k < 4; ++k) {
      const double v = in.real(bl.params + k * real, q.format.float64);
      if (!std::isfinite(v) && !options.allow_non_finite) {
        qr.fail(bl.params + k * real,
                "non-finite " + std::string(names[k]) + " of block " + std::to_string(b + 1));
      }
      block.parameters[names[k]] = v;
    }
    auto rho = qr.array(b, 0, "density");
    const auto mx = qr.array(b, 1, "x momentum");
    const auto my = qr.array(b, 2, "y momentum");
    const auto mz = qr.array(b, 3, "z momentum");
    auto energy = qr.array(b, 4, "energy");
    block.vectors.resize(bl.points);
    block.vectors_name = "Velocity";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::uint64_t n = 0; n < bl.points; ++n) {
      if (rho[n] > 0) {
        block.vectors[n] = Vec3(mx[n], my[n], mz[n]) / rho[n];
        continue;
      }
      if (!block.valid(n)) {  // blanked by the grid: no data expected
        block.vectors[n] = Vec3::Constant(nan);
        continue;
      }
      if (options.bad_density == Options::BadDensity::error) {
        qr.fail(bl.data + n * real,
                "density " + std::to_string(rho[n]) + " at " + qr.point_text(b, bl, n) +
                    ": velocity = momentum / density is undefined (Plot3dOptions::bad_density = "
                    "blank marks such points invalid instead)");
      }
      if (block.iblank.empty()) block.iblank.assign(bl.points, 1);
      block.iblank[n] = 0;
      block.vectors[n] = Vec3::Constant(nan);
    }
    // Pressure as vtkMultiBlockPLOT3DReader computes it (its ComputePressure, with its
    // arithmetic: a zero density taken as 1, v = m * (1 / d)): p = (gamma - 1) (E - d |v|^2 / 2).
    std::vector<double> pressure(bl.points);
    std::vector<Vec3> momentum(bl.points);
    for (std::uint64_t n = 0; n < bl.points; ++n) {
      const double d = rho[n] != 0.0 ? rho[n] : 1.0;
      const double rr = 1.0 / d;
      const double u = mx[n] * rr, v = my[n] * rr, w = mz[n] * rr;
      const double v2 = u * u + v * v + w * w;
      pressure[n] = (options.gamma - 1.0) * (energy[n] - 0.5 * d * v2);
      momentum[n] = Vec3(mx[n], my[n], mz[n]);
    }
    block.scalars["Density"] = std::move(rho);
    block.scalars["StagnationEnergy"] = std::move(energy);
    block.scalars["Pressure"] = std::move(pressure);
    block.vector_arrays["Momentum"] = std::move(momentum);
  }
  if (formats != nullptr) formats->solution = q.format;
  return dataset;
}

}  // namespace bubbles::io
