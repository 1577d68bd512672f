#pragma once
// Shared by the libFuzzer targets: the readers that take a path get the input through a temporary
// file of the right extension, one per process (libFuzzer runs one input at a time per process).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace bubbles::fuzz {

/// Writes `size` bytes to /tmp/bubbles-fuzz-<pid>-<tag><ext> (replacing it) and returns the path.
/// Aborts if the file cannot be written: that is a broken setup, not a finding.
inline std::string write_temp(const std::uint8_t* data, std::size_t size, const std::string& tag,
                              const std::string& ext) {
  const std::string path = "/tmp/bubbles-fuzz-" + std::to_string(::getpid()) + "-" + tag + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  if (std::fclose(f) != 0) std::abort();
  return path;
}

}  // namespace bubbles::fuzz
