#pragma once
// A test-side RFC 4648 base64 decoder, written independently of io/vtk_xml.cpp's encoder, for
// reading the inline binary arrays of the .vtp files back.
#include <cstdint>
#include <string>

namespace bubbles::testing {

/// The bytes `text` encodes (whitespace skipped). Sets *ok to false on a character outside the
/// alphabet, data after padding or a length that is not a multiple of 4.
inline std::string decode_base64(const std::string& text, bool* ok = nullptr) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  bool good = true;
  std::string clean;
  for (char c : text) {
    if (c != ' ' && c != '\n' && c != '\t' && c != '\r') clean += c;
  }
  if (clean.size() % 4 != 0) good = false;
  std::string out;
  bool padded = false;
  for (std::size_t i = 0; i + 4 <= clean.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      if (clean[i + k] == '=') {
        v[k] = 0;
        ++pad;
      } else {
        v[k] = value(clean[i + k]);
        if (v[k] < 0 || pad > 0 || padded) good = false;
        if (v[k] < 0) v[k] = 0;
      }
    }
    if (pad > 0) padded = true;
    const std::uint32_t w =
        (static_cast<std::uint32_t>(v[0]) << 18) | (static_cast<std::uint32_t>(v[1]) << 12) |
        (static_cast<std::uint32_t>(v[2]) << 6) | static_cast<std::uint32_t>(v[3]);
    out += static_cast<char>((w >> 16) & 255);
    if (pad < 2) out += static_cast<char>((w >> 8) & 255);
    if (pad < 1) out += static_cast<char>(w & 255);
  }
  if (ok) *ok = good;
  return out;
}

}  // namespace bubbles::testing
