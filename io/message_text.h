// Internal to io/: how the readers speak in their messages of what they found in a data file.
//
// A scene can name any file the user can read (as an obstacle mesh, a field, a grid), and the
// messages reach terminals, logs and CI output. So a message names the file, the place (line,
// byte offset, element, item) and what was expected, and never copies the file's own text: a
// token is quoted only once it has been checked to be one of the words the format defines at that
// place (a keyword, a type name), and anything else is described by its kind and length.
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

namespace bubbles::io::detail {

/// True when `t` is one of `words` (ignoring ASCII case with `ignore_case`).
inline bool is_known_word(std::string_view t, std::initializer_list<std::string_view> words,
                          bool ignore_case = false) {
  for (const std::string_view w : words) {
    if (w.size() != t.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < w.size() && same; ++i) {
      const auto a = static_cast<unsigned char>(w[i]), b = static_cast<unsigned char>(t[i]);
      same = ignore_case ? std::tolower(a) == std::tolower(b) : a == b;
    }
    if (same) return true;
  }
  return false;
}

/// What kind of token `t` is, without any of its text: "an empty value", "an integer", "an
/// integer out of range", "a number", "a number out of range", "a non-finite number", "a
/// 12-character token that is not a number" or "a 12-byte token with unprintable bytes".
inline std::string describe_token(std::string_view t) {
  if (t.empty()) return "an empty value";
  std::string_view n = t;
  if (n[0] == '+' || n[0] == '-') n.remove_prefix(1);
  if (!n.empty() && n.find_first_not_of("0123456789") == std::string_view::npos) {
    long long v = 0;
    std::string_view s = t[0] == '+' ? t.substr(1) : t;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() ? "an integer" : "an integer out of range";
  }
  double d = 0;
  const std::string_view s = t[0] == '+' ? t.substr(1) : t;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), d);
  if (r.ptr == s.data() + s.size() && r.ec == std::errc::result_out_of_range) {
    return "a number out of range";
  }
  if (r.ptr == s.data() + s.size() && r.ec == std::errc()) {
    return std::isfinite(d) ? "a number" : "a non-finite number";
  }
  bool printable = true;
  for (const char c : t) printable = printable && std::isprint(static_cast<unsigned char>(c)) != 0;
  const std::string size = std::to_string(t.size());
  return printable ? "a " + size + "-character token that is not a number"
                   : "a " + size + "-byte token with unprintable bytes";
}

/// `t` in quotes when it is one of `words` (the format's own vocabulary at this place), else
/// described by describe_token.
inline std::string known_word_or_kind(std::string_view t,
                                      std::initializer_list<std::string_view> words,
                                      bool ignore_case = false) {
  if (is_known_word(t, words, ignore_case)) return "'" + std::string(t) + "'";
  return describe_token(t);
}

}  // namespace bubbles::io::detail
