// libFuzzer target: io::read_mesh on a file of extension BUBBLES_FUZZ_MESH_EXT (".off", ".ply",
// ".obj" or ".stl": one target each, fuzz_off ... fuzz_stl), OpenMesh's readers as the project
// calls them. A bubbles::Error is an expected answer to bad input; anything else (crash,
// sanitizer report, other exception, hang, memory blow-up) is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.h"
#include "geometry/exceptions.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = bubbles::fuzz::write_temp(data, size, "mesh", BUBBLES_FUZZ_MESH_EXT);
  try {
    (void)bubbles::io::read_mesh(path);
  } catch (const bubbles::Error&) {
  }
  return 0;
}
