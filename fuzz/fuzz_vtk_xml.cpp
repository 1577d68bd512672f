// libFuzzer target: io::read_vtk_xml (.vti/.vtr/.vts in every encoding, and .vtm multiblocks,
// whose block files resolve next to the temporary file). A bubbles::Error is an expected answer;
// anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.h"
#include "geometry/exceptions.h"
#include "io/vtk_xml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = bubbles::fuzz::write_temp(data, size, "vtk-xml", ".vti");
  bubbles::io::VtkReadOptions options;
  // Non-finite values are also accepted in half the runs, so that the reader goes on past them.
  options.allow_non_finite = size > 0 && (data[size - 1] & 1u);
  // Decoded arrays of up to 64 MiB each: a legitimate file may hold more, but the fuzzer's
  // inputs (1.1 MB) must not reach the 2 GB memory limit through many legitimate arrays.
  options.max_bytes = std::uint64_t{1} << 26;
  try {
    (void)bubbles::io::read_vtk_xml(path, options);
  } catch (const bubbles::Error&) {
  }
  return 0;
}
