#include "viewer/image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "geometry/exceptions.h"
#include "io/atomic_file.h"

namespace bubbles::viewer {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void no_flush(png_structp) {}

// libpng reports errors through longjmp by default; an error callback that throws keeps C++
// stack unwinding intact (libpng allows it when no C frames need cleanup beyond png_destroy).
[[noreturn]] void throw_error(png_structp png, png_const_charp message) {
  const auto* where = static_cast<const std::string*>(png_get_error_ptr(png));
  throw IoError("png " + (where ? *where : std::string()) + ": " + message);
}
void ignore_warning(png_structp, png_const_charp) {}

}  // namespace

std::string encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != 4 * static_cast<std::size_t>(image.width) * image.height) {
    throw InvalidInput("encode_png: image of " + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                       " bytes");
  }
  const std::string where = "encoder";
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&where),
                                            throw_error, ignore_warning);
  if (!png) throw IoError("png encoder: out of memory");
  png_infop info = png_create_info_struct(png);
  std::string out;
  try {
    if (!info) throw IoError("png encoder: out of memory");
    png_set_write_fn(png, &out, append_bytes, no_flush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
      png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
    }
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const std::string& path, const Image& image) {
  io::write_file_atomically(path, encode_png(image));
}

Image read_png(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!file) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    throw IoError("cannot read '" + path + "': not a PNG file");
  }
  const std::string where = "'" + path + "'";
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&where),
                                           throw_error, ignore_warning);
  if (!png) throw IoError("cannot read '" + path + "': out of memory");
  png_infop info = png_create_info_struct(png);
  Image image;
  try {
    if (!info) throw IoError("cannot read '" + path + "': out of memory");
    png_init_io(png, file.get());
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    // Normalise every colour type to RGBA8.
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    image.width = static_cast<int>(png_get_image_width(png, info));
    image.height = static_cast<int>(png_get_image_height(png, info));
    image.rgba.resize(4 * static_cast<std::size_t>(image.width) * image.height);
    std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) {
      rows[y] = image.rgba.data() + 4 * static_cast<std::size_t>(y) * image.width;
    }
    png_read_image(png, rows.data());
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace bubbles::viewer
