// libFuzzer target: io::read_vtk_legacy (ASCII, BINARY and gzip input alike; the reader detects
// gzip by content). A bubbles::Error is an expected answer; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.h"
#include "geometry/exceptions.h"
#include "io/vtk_legacy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = bubbles::fuzz::write_temp(data, size, "vtk", ".vtk");
  bubbles::io::VtkReadOptions options;
  // Non-finite values are also accepted in half the runs, so that the reader goes on past them.
  options.allow_non_finite = size > 0 && (data[size - 1] & 1u);
  try {
    (void)bubbles::io::read_vtk_legacy(path, options);
  } catch (const bubbles::Error&) {
  }
  return 0;
}
