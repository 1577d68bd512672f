// libFuzzer target: io::parse_scene on scene text, with relative paths resolving in data/scenes
// (so the bundled data files and cell corner files can be named). A bubbles::Error is an expected
// answer; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "geometry/exceptions.h"
#include "io/scene.h"

#ifndef BUBBLES_SOURCE_DIR
#error "BUBBLES_SOURCE_DIR must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bubbles::io::parse_scene(text, "fuzz.json", BUBBLES_SOURCE_DIR "/data/scenes");
  } catch (const bubbles::Error&) {
  }
  return 0;
}
