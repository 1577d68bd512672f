// libFuzzer target: io::read_plot3d on a grid (XYZ) and a solution (Q) file. The input is split
// in two: its first 4 bytes (little-endian) give the grid's length (clamped to what is left), the
// grid's bytes follow and the rest is the solution; an empty solution reads the grid alone.
// A bubbles::Error is an expected answer; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.h"
#include "geometry/exceptions.h"
#include "io/plot3d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  std::size_t grid_size = std::size_t{data[0]} | std::size_t{data[1]} << 8 |
                          std::size_t{data[2]} << 16 | std::size_t{data[3]} << 24;
  data += 4;
  size -= 4;
  if (grid_size > size) grid_size = size;
  const std::string grid = bubbles::fuzz::write_temp(data, grid_size, "grid", ".xyz");
  const std::string solution =
      size > grid_size
          ? bubbles::fuzz::write_temp(data + grid_size, size - grid_size, "solution", ".q")
          : std::string();
  bubbles::io::Plot3dOptions options;
  // The bad-density policy varies with the last byte, so that both paths are exercised.
  if (size > 0 && (data[size - 1] & 1u)) {
    options.bad_density = bubbles::io::Plot3dOptions::BadDensity::blank;
  }
  try {
    (void)bubbles::io::read_plot3d(grid, solution, options);
  } catch (const bubbles::Error&) {
  }
  return 0;
}
