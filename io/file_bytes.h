#pragma once
// Whole-file input for the field readers, with transparent gzip decompression.
#include <cstdint>
#include <string>

namespace bubbles::io {

/// The whole content of `path`, decompressed through zlib when the file is gzip-compressed
/// (recognised by its magic bytes 1f 8b, whatever its name, e.g. `carotid.vtk.gz`).
/// Throws IoError naming the file when it cannot be opened or read, when the gzip stream is
/// corrupt or truncated, or when the (decompressed) content exceeds `max_bytes`, and when gzip
/// content inflates to more than 64 MiB and more than 256 times the compressed file (a bomb).
std::string read_file_bytes(const std::string& path, std::uint64_t max_bytes);

}  // namespace bubbles::io
