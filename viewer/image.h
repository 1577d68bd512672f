#pragma once
// RGBA8 images and PNG files (libpng). No OpenGL here.
#include <cstdint>
#include <string>
#include <vector>

namespace bubbles::viewer {

/// Top row first, 4 bytes per pixel (R, G, B, A).
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * width + x);
  }
};

/// Encodes `image` as an 8-bit RGBA PNG in memory.
std::string encode_png(const Image& image);
/// Writes the PNG atomically (io::write_file_atomically). Throws IoError naming the path.
void write_png(const std::string& path, const Image& image);
/// Reads an 8-bit or 16-bit PNG of any colour type, converted to RGBA8. Throws IoError naming the
/// path when it cannot be read or is not a PNG.
Image read_png(const std::string& path);

}  // namespace bubbles::viewer
