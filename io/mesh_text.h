#pragma once
// Text cursors shared by the mesh readers and their pre-checks (io/mesh_io.cpp, io/ply_read.cpp,
// io/mesh_checks.cpp): tokens of a line, a line cursor and a token cursor that know their line
// for messages. Internal to io/.
#include <cctype>
#include <charconv>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/exceptions.h"

namespace bubbles::io::detail {

inline std::string quoted(const std::string& path) {
  return "'" + path + "'";
}

using Tokens = std::vector<std::string_view>;

inline Tokens split_tokens(std::string_view line) {
  Tokens t;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) t.push_back(line.substr(b, i - b));
  }
  return t;
}

inline bool to_int(std::string_view s, long long& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

class LineChecker {
 public:
  LineChecker(const std::string& path, const std::string& text) : path_(path), text_(text) {}
  // The next line's tokens; false at the end of the text.
  bool next(Tokens& t) {
    if (pos_ >= text_.size()) return false;
    std::size_t e = text_.find('\n', pos_);
    if (e == std::string::npos) e = text_.size();
    last_ = std::string_view(text_).substr(pos_, e - pos_);
    t = split_tokens(last_);
    pos_ = e + 1;
    ++line_;
    return true;
  }
  // The next line that is neither empty nor a '#' comment.
  bool next_content(Tokens& t) {
    while (next(t)) {
      if (!t.empty() && t[0][0] != '#') return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("cannot read " + quoted(path_) + ": line " + std::to_string(line_) + ": " + what);
  }
  std::size_t size() const { return text_.size(); }
  // The offset of the next line (the text's size after the last line).
  std::size_t position() const { return std::min(pos_, text_.size()); }
  std::size_t line() const { return line_; }            // the number of the last line read
  std::string_view last_line() const { return last_; }  // the text of the last line read

 private:
  const std::string& path_;
  const std::string& text_;
  std::size_t pos_ = 0, line_ = 0;
  std::string_view last_;
};

// A cursor over whitespace-separated tokens, the way operator>> reads them (newlines are blanks),
// that knows its line for messages.
class TextTokens {
 public:
  TextTokens(const std::string& path, const std::string& text, std::size_t pos, std::size_t line)
      : path_(path), text_(text), pos_(pos), line_(line) {}
  bool token(std::string_view& t) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    t = std::string_view(text_).substr(b, pos_ - b);
    return !t.empty();
  }
  // True when only blanks are left on the current line (then skipped).
  bool line_is_done() {
    std::size_t p = pos_;
    while (p < text_.size() && text_[p] != '\n') {
      if (!std::isspace(static_cast<unsigned char>(text_[p]))) return false;
      ++p;
    }
    rest_of_line();
    return true;
  }
  void rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("cannot read " + quoted(path_) + ": line " + std::to_string(line_) + ": " + what);
  }

 private:
  const std::string& path_;
  const std::string& text_;
  std::size_t pos_, line_;
};

}  // namespace bubbles::io::detail
