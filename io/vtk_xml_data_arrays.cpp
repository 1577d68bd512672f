#include "io/vtk_xml_data_arrays.h"

#include <lz4.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "geometry/exceptions.h"
#include "io/message_text.h"

namespace bubbles::io::vtk_xml_detail {
namespace {

[[noreturn]] void fail(const std::string& context, const std::string& what) {
  throw IoError(context + ": " + what);
}

// 0..63 for a base64 character, -1 for anything else.
int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f';
}

// Sequential reader of the encoded bytes of one array, raw or base64 (any concatenation of
// independently padded base64 strings, which is how VTK writes a compressed header and its
// blocks). Messages name the position: the file's byte offset when known, else the character
// of the element's text.
class ByteReader {
 public:
  ByteReader(const EncodedData& data, const std::string& context)
      : data_(data), context_(context) {}

  // An upper bound on the bytes still readable (exact for raw data).
  std::uint64_t max_left() const {
    const std::uint64_t chars = data_.bytes.size() - pos_;
    return data_.base64 ? pending_.size() - pending_pos_ + chars / 4 * 3 : chars;
  }

  // The next `n` bytes (a view valid until the next call); `what` names them for messages.
  std::string_view take(std::uint64_t n, const std::string& what) {
    if (n > max_left()) {
      fail(context_, "truncated at " + where() + ": " + what + " needs " + std::to_string(n) +
                         " bytes but at most " + std::to_string(max_left()) + " are left");
    }
    if (!data_.base64) {
      const std::string_view out = data_.bytes.substr(pos_, n);
      pos_ += n;
      return out;
    }
    // A 256-entry table of base64_value, built once (thread-safe static initialisation).
    static const std::array<signed char, 256> kValue = [] {
      std::array<signed char, 256> t{};
      for (int c = 0; c < 256; ++c)
        t[static_cast<std::size_t>(c)] =
            static_cast<signed char>(base64_value(static_cast<char>(c)));
      return t;
    }();
    if (n > scratch_size_) {  // grown, never zero-filled: every byte below n is written
      scratch_.reset(new char[n]);
      scratch_size_ = n;
    }
    char* out = scratch_.get();
    const char* text = data_.bytes.data();
    const std::size_t size = data_.bytes.size();
    std::size_t got = 0;
    while (got < n) {
      if (pending_pos_ < pending_.size()) {
        const std::size_t k = std::min<std::size_t>(pending_.size() - pending_pos_, n - got);
        std::memcpy(out + got, pending_.data() + pending_pos_, k);
        got += k;
        pending_pos_ += k;
        continue;
      }
      // Fast path: whole groups of 4 plain characters; whitespace, padding and bad characters
      // (and the group that ends the request inside itself) go through decode_group.
      while (n - got >= 3 && pos_ + 4 <= size) {
        const auto value = [&](std::size_t i) {
          return static_cast<int>(kValue[static_cast<unsigned char>(text[pos_ + i])]);
        };
        const int a = value(0), b = value(1), c = value(2), d = value(3);
        if ((a | b | c | d) < 0) break;
        const auto bits = static_cast<std::uint32_t>(a << 18 | b << 12 | c << 6 | d);
        out[got++] = static_cast<char>((bits >> 16) & 0xff);
        out[got++] = static_cast<char>((bits >> 8) & 0xff);
        out[got++] = static_cast<char>(bits & 0xff);
        pos_ += 4;
      }
      if (got == n) break;
      if (!decode_group(what)) {
        fail(context_, "truncated at " + where() + ": " + what + " needs " + std::to_string(n) +
                           " bytes but the base64 data ends after " + std::to_string(got));
      }
    }
    return std::string_view(scratch_.get(), n);
  }

  std::string where() const {
    if (data_.file_offset) return "byte offset " + std::to_string(*data_.file_offset + pos_);
    return data_.base64 ? "character " + std::to_string(pos_) + " of the base64 text"
                        : "byte " + std::to_string(pos_) + " of the data";
  }

 private:
  // Decodes the next group of 4 characters (skipping whitespace) into pending_; false at the end.
  bool decode_group(const std::string& what) {
    char group[4];
    int n = 0;
    std::size_t start = pos_;
    while (n < 4 && pos_ < data_.bytes.size()) {
      const char c = data_.bytes[pos_];
      if (is_space(c)) {
        ++pos_;
        if (n == 0) start = pos_;
        continue;
      }
      if (c != '=' && base64_value(c) < 0) {
        // Not the character itself: a message never copies the file's bytes.
        fail(context_,
             "bad base64 character (not A-Z, a-z, 0-9, +, / or =) at " + where() + " in " + what);
      }
      group[n++] = c;
      ++pos_;
    }
    if (n == 0) return false;
    const auto bad_group = [&] {
      const std::size_t end = pos_;
      pos_ = start;
      const std::string at = where();
      pos_ = end;
      fail(context_, "bad base64 group at " + at + " in " + what +
                         (n < 4 ? " (the text ends inside a group of 4 characters)"
                                : " (misplaced '=' padding)"));
    };
    if (n < 4) bad_group();
    int pad = 0;
    if (group[3] == '=') pad = group[2] == '=' ? 2 : 1;
    for (int k = 0; k < 4 - pad; ++k) {
      if (group[k] == '=') bad_group();
    }
    std::uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      bits = (bits << 6) | static_cast<std::uint32_t>(k < 4 - pad ? base64_value(group[k]) : 0);
    }
    pending_.clear();
    pending_pos_ = 0;
    pending_.push_back(static_cast<char>((bits >> 16) & 0xff));
    if (pad < 2) pending_.push_back(static_cast<char>((bits >> 8) & 0xff));
    if (pad < 1) pending_.push_back(static_cast<char>(bits & 0xff));
    return true;
  }

  const EncodedData& data_;
  const std::string& context_;
  std::size_t pos_ = 0;  // into data_.bytes
  std::string pending_;  // decoded bytes of the current base64 group
  std::size_t pending_pos_ = 0;
  std::unique_ptr<char[]> scratch_;
  std::size_t scratch_size_ = 0;
};

std::uint64_t load_uint(const unsigned char* p, int bytes, bool big_endian) {
  std::uint64_t u = 0;
  for (int b = 0; b < bytes; ++b) {
    const int shift = 8 * (big_endian ? bytes - 1 - b : b);
    u |= static_cast<std::uint64_t>(p[b]) << shift;
  }
  return u;
}

// Values of `type` from `count * size` bytes in the file's byte order.
std::vector<double> to_doubles(const unsigned char* p, std::uint64_t count, ScalarType type,
                               bool big_endian) {
  const int size = scalar_size(type);
  std::vector<double> out(count);
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::uint64_t u = load_uint(p + n * static_cast<std::uint64_t>(size), size, big_endian);
    double v = 0;
    switch (type) {
      case ScalarType::int8:
        v = static_cast<std::int8_t>(static_cast<std::uint8_t>(u));
        break;
      case ScalarType::uint8:
        v = static_cast<double>(u);
        break;
      case ScalarType::int16:
        v = static_cast<std::int16_t>(static_cast<std::uint16_t>(u));
        break;
      case ScalarType::uint16:
        v = static_cast<double>(u);
        break;
      case ScalarType::int32:
        v = static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
        break;
      case ScalarType::uint32:
        v = static_cast<double>(u);
        break;
      case ScalarType::int64:
        v = static_cast<double>(static_cast<std::int64_t>(u));
        break;
      case ScalarType::uint64:
        v = static_cast<double>(u);
        break;
      case ScalarType::float32: {
        const auto u32 = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &u32, 4);
        v = f;
        break;
      }
      case ScalarType::float64:
        std::memcpy(&v, &u, 8);
        break;
    }
    out[n] = v;
  }
  return out;
}

void inflate_block(Compressor compressor, std::string_view in, unsigned char* out,
                   std::uint64_t out_size, const std::string& context, const std::string& what) {
  if (compressor == Compressor::zlib) {
    uLongf got = static_cast<uLongf>(out_size);
    const int r = uncompress(out, &got, reinterpret_cast<const Bytef*>(in.data()),
                             static_cast<uLong>(in.size()));
    if (r != Z_OK || got != out_size) {
      fail(context, what + " is not zlib data that inflates to its declared " +
                        std::to_string(out_size) + " bytes (" +
                        (r == Z_OK          ? "it gives " + std::to_string(got)
                         : r == Z_BUF_ERROR ? std::string("it is truncated or larger")
                                            : std::string("corrupt data")) +
                        ")");
    }
    return;
  }
  constexpr auto kIntMax = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (in.size() > kIntMax || out_size > kIntMax) {
    fail(context, what + " exceeds the 2 GiB block size of lz4");
  }
  const int got = LZ4_decompress_safe(in.data(), reinterpret_cast<char*>(out),
                                      static_cast<int>(in.size()), static_cast<int>(out_size));
  if (got < 0 || static_cast<std::uint64_t>(got) != out_size) {
    fail(context,
         what + " is not lz4 data that decompresses to its declared " + std::to_string(out_size) +
             " bytes (" +
             (got < 0 ? std::string("corrupt or larger") : "it gives " + std::to_string(got)) +
             ")");
  }
}

std::string type_label(std::uint64_t count, ScalarType type) {
  return std::to_string(count) + " values of " + std::to_string(scalar_size(type)) + " bytes";
}

}  // namespace

std::optional<ScalarType> scalar_type(std::string_view name) {
  static const std::array<std::pair<std::string_view, ScalarType>, 10> kTypes = {{
      {"Int8", ScalarType::int8},
      {"UInt8", ScalarType::uint8},
      {"Int16", ScalarType::int16},
      {"UInt16", ScalarType::uint16},
      {"Int32", ScalarType::int32},
      {"UInt32", ScalarType::uint32},
      {"Int64", ScalarType::int64},
      {"UInt64", ScalarType::uint64},
      {"Float32", ScalarType::float32},
      {"Float64", ScalarType::float64},
  }};
  for (const auto& [n, t] : kTypes) {
    if (n == name) return t;
  }
  return std::nullopt;
}

int scalar_size(ScalarType type) {
  switch (type) {
    case ScalarType::int8:
    case ScalarType::uint8:
      return 1;
    case ScalarType::int16:
    case ScalarType::uint16:
      return 2;
    case ScalarType::int32:
    case ScalarType::uint32:
    case ScalarType::float32:
      return 4;
    case ScalarType::int64:
    case ScalarType::uint64:
    case ScalarType::float64:
      return 8;
  }
  return 8;
}

bool is_float(ScalarType type) {
  return type == ScalarType::float32 || type == ScalarType::float64;
}

std::vector<double> decode_binary(const EncodedData& data, const BinaryLayout& layout,
                                  ScalarType type, std::uint64_t count,
                                  const std::string& context) {
  ByteReader in(data, context);
  const int hb = layout.header_bytes;
  const auto header_int = [&](const std::string& what) {
    const std::string_view b = in.take(static_cast<std::uint64_t>(hb), "the header's " + what);
    return load_uint(reinterpret_cast<const unsigned char*>(b.data()), hb, layout.big_endian);
  };
  const std::uint64_t expected = count * static_cast<std::uint64_t>(scalar_size(type));
  // The values become doubles: 8 bytes each whatever the type.
  if (count > layout.max_bytes / 8) {
    fail(context, type_label(count, type) + " exceed the limit of " +
                      std::to_string(layout.max_bytes) + " bytes once decoded");
  }

  if (layout.compressor == Compressor::none) {
    const std::string at = in.where();
    const std::uint64_t n = header_int("byte count");
    if (n != expected) {
      fail(context, "the header at " + at + " gives " + std::to_string(n) + " bytes but " +
                        type_label(count, type) + " take " + std::to_string(expected));
    }
    const std::string_view bytes = in.take(n, type_label(count, type));
    return to_doubles(reinterpret_cast<const unsigned char*>(bytes.data()), count, type,
                      layout.big_endian);
  }

  const std::string at = in.where();
  const std::uint64_t blocks = header_int("number of blocks");
  const std::uint64_t block_size = header_int("block size");
  const std::uint64_t last_size = header_int("last block size");
  const auto mismatch = [&](const std::string& why) {
    fail(context, "the compression header at " + at + " (" + std::to_string(blocks) +
                      " blocks of " + std::to_string(block_size) + " bytes, last " +
                      std::to_string(last_size) + ") " + why);
  };
  if (blocks == 0) {
    if (expected != 0) mismatch("holds no data but " + type_label(count, type) + " are expected");
    return {};
  }
  if (block_size == 0) mismatch("has a zero block size");
  if (last_size > block_size) mismatch("has a last block larger than the block size");
  // The blocks' total, with no overflow: more blocks than `expected` needs is a mismatch anyway.
  if (blocks - 1 > expected / block_size) {
    mismatch("declares more data than the " + std::to_string(expected) + " bytes of " +
             type_label(count, type));
  }
  const std::uint64_t total = (blocks - 1) * block_size + (last_size != 0 ? last_size : block_size);
  if (total != expected) {
    mismatch("declares " + std::to_string(total) + " bytes but " + type_label(count, type) +
             " take " + std::to_string(expected));
  }
  if (blocks > in.max_left() / static_cast<std::uint64_t>(hb)) {
    mismatch("lists more block sizes than the data holds");
  }
  std::vector<std::uint64_t> sizes(blocks);
  std::uint64_t compressed = 0;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    sizes[b] = header_int("compressed size of block " + std::to_string(b));
    if (sizes[b] > in.max_left()) {
      mismatch("gives block " + std::to_string(b) + " " + std::to_string(sizes[b]) +
               " compressed bytes, more than the data holds");
    }
    compressed += sizes[b];  // each at most the file's size: no overflow
  }
  if (compressed > in.max_left()) {
    mismatch("gives " + std::to_string(compressed) + " compressed bytes in all, but at most " +
             std::to_string(in.max_left()) + " are left");
  }
  const std::uint64_t ratio_limit = std::max(kInflationFloorBytes, kMaxInflationRatio * compressed);
  if (expected > ratio_limit) {
    mismatch("inflates " + std::to_string(compressed) + " compressed bytes to " +
             std::to_string(expected) + " (more than " + std::to_string(kMaxInflationRatio) +
             " times beyond " + std::to_string(kInflationFloorBytes >> 20) +
             " MiB; a compression bomb?)");
  }
  if (expected > layout.max_bytes) {
    mismatch("inflates to " + std::to_string(expected) + " bytes, beyond the limit of " +
             std::to_string(layout.max_bytes));
  }
  // Not zero-filled: every byte is written by its block's decompression, which must give all.
  std::unique_ptr<unsigned char[]> raw(new unsigned char[expected]);
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t size = b + 1 == blocks && last_size != 0 ? last_size : block_size;
    const std::string what = "block " + std::to_string(b) + " at " + in.where();
    const std::string_view z = in.take(sizes[b], what);
    inflate_block(layout.compressor, z, raw.get() + b * block_size, size, context, what);
  }
  return to_doubles(raw.get(), count, type, layout.big_endian);
}

std::vector<double> decode_ascii(std::string_view text, ScalarType type, std::uint64_t count,
                                 const std::string& context) {
  // Every value takes at least two characters (a digit and a separator) but the last.
  if (count > text.size() / 2 + 1) {
    fail(context, "truncated: " + std::to_string(count) + " values expected but the text is only " +
                      std::to_string(text.size()) + " characters");
  }
  std::vector<double> out(count);
  std::size_t pos = 0;
  const auto next_token = [&]() -> std::string_view {
    while (pos < text.size() && is_space(text[pos])) ++pos;
    const std::size_t start = pos;
    while (pos < text.size() && !is_space(text[pos])) ++pos;
    return text.substr(start, pos - start);
  };
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::string_view token = next_token();
    if (token.empty()) {
      fail(context, "truncated: " + std::to_string(count) +
                        " values expected, the text ends after " + std::to_string(n));
    }
    const char* b = token.data();
    const char* e = b + token.size();
    if (*b == '+') ++b;
    double v = 0;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) {
      fail(context, "bad number (value " + std::to_string(n) + " of " + std::to_string(count) +
                        "): expected a number, found " + detail::describe_token(token));
    }
    if (!is_float(type) && v != std::floor(v)) {
      fail(context, "non-integer value " + std::to_string(n) + " in an integer array");
    }
    if (type == ScalarType::float32 && std::isfinite(v)) {
      // Rounded as binary data would hold it; beyond float's range (where the conversion is
      // undefined) it becomes infinite, and the caller's finiteness check names it.
      v = std::fabs(v) > std::numeric_limits<float>::max()
              ? std::copysign(std::numeric_limits<double>::infinity(), v)
              : static_cast<double>(static_cast<float>(v));
    }
    out[n] = v;
  }
  if (!next_token().empty()) {
    fail(context, "more than the " + std::to_string(count) + " values expected");
  }
  return out;
}

}  // namespace bubbles::io::vtk_xml_detail
