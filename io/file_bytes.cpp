#include "io/file_bytes.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include "geometry/exceptions.h"

namespace bubbles::io {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

[[noreturn]] void too_large(const std::string& path, std::uint64_t max_bytes) {
  throw IoError("cannot read '" + path + "': its content exceeds the limit of " +
                std::to_string(max_bytes) + " bytes");
}

// A gzip bomb (a megabyte that inflates to a gigabyte of zeros) must not take the machine's
// memory: deflate's ratio tops out near 1032:1, real CFD exports (floats, ASCII numbers) compress
// a few to one (the bundled carotid file 1.5:1). So beyond a floor that any small file may fill,
// the content may grow to at most kMaxGzipRatio times the compressed file. (A real file that is
// mostly zeros beyond 64 MiB is refused too: decompress it first.)
constexpr std::uint64_t kMaxGzipRatio = 256;
constexpr std::uint64_t kGzipFloorBytes = std::uint64_t{64} << 20;

std::string read_gzip(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  const std::uint64_t compressed = std::filesystem::file_size(path, ec);
  if (ec) throw IoError("cannot read '" + path + "': " + ec.message());
  const std::uint64_t ratio_limit = std::max(kGzipFloorBytes, kMaxGzipRatio * compressed);
  gzFile gz = gzopen(path.c_str(), "rb");
  if (gz == nullptr) throw IoError("cannot open '" + path + "': " + std::strerror(errno));
  gzbuffer(gz, 1u << 17);
  std::string out;
  char chunk[1 << 16];
  for (;;) {
    const int n = gzread(gz, chunk, sizeof chunk);
    if (n < 0) break;  // the error is reported below
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      gzclose(gz);
      too_large(path, max_bytes);
    }
    if (out.size() + static_cast<std::size_t>(n) > ratio_limit) {
      gzclose(gz);
      throw IoError("cannot read '" + path + "': its " + std::to_string(compressed) +
                    " gzip-compressed bytes inflate to more than " + std::to_string(ratio_limit) +
                    " bytes (more than " + std::to_string(kMaxGzipRatio) + " times; a gzip bomb?)");
    }
    out.append(chunk, static_cast<std::size_t>(n));
  }
  int err = Z_OK;
  const char* message = gzerror(gz, &err);
  const std::string why = message != nullptr ? message : "";
  const int close = gzclose(gz);
  if (err != Z_OK || close != Z_OK) {
    throw IoError("cannot read '" + path + "': bad gzip data after " + std::to_string(out.size()) +
                  " decompressed bytes: " +
                  (err != Z_OK ? why
                               : std::string(close == Z_BUF_ERROR ? "unexpected end of file"
                                                                  : "error on close")));
  }
  return out;
}

}  // namespace

std::string read_file_bytes(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError("cannot read '" + path + "': it is a directory");
  }
  // A FIFO, socket or device would be read forever (or block): only regular files are input.
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw IoError("cannot read '" + path + "': not a regular file (a FIFO, socket or device)");
  }
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw IoError("cannot open '" + path + "': " + std::strerror(errno));
  unsigned char magic[2] = {0, 0};
  const std::size_t got = std::fread(magic, 1, 2, f.get());
  if (got == 2 && magic[0] == 0x1f && magic[1] == 0x8b) {
    f.reset();
    return read_gzip(path, max_bytes);
  }
  if (std::fseek(f.get(), 0, SEEK_END) != 0) {
    throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  }
  const long size = std::ftell(f.get());
  if (size < 0) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  if (static_cast<std::uint64_t>(size) > max_bytes) too_large(path, max_bytes);
  std::rewind(f.get());
  std::string out(static_cast<std::size_t>(size), '\0');
  if (size > 0 && std::fread(out.data(), 1, out.size(), f.get()) != out.size()) {
    throw IoError("cannot read '" + path + "': read failed after " +
                  std::to_string(std::ftell(f.get())) + " bytes");
  }
  return out;
}

}  // namespace bubbles::io
