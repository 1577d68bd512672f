// The JSON key reader behind io::parse_scene (io/scene_json.h).
#include "io/scene_json.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>

#include "geometry/exceptions.h"

namespace bubbles::io::scene_detail {

// ---- Messages ----------------------------------------------------------------------------------

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string at(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string where(const std::string& path) {
  return path.empty() ? "(top level)" : path;
}

[[noreturn]] void fail(const Ctx& c, const std::string& path, const std::string& what) {
  throw InvalidInput("scene '" + c.file + "': " + where(path) + ": " + what);
}
[[noreturn]] void fail_io(const Ctx& c, const std::string& path, const std::string& what) {
  throw IoError("scene '" + c.file + "': " + where(path) + ": " + what);
}

// What the file holds there, for "expected X, got Y" (short: long values are cut).
std::string got(const json& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + text;
}

// "a, b or c" (or "a, b and c").
std::string list(const Keys& words, const char* last) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += i + 1 == words.size() ? last : ", ";
    out += words[i];
  }
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the closest option within a few edits, else "".
std::string did_you_mean(const std::string& word, const Keys& options) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& o : options) {
    const std::size_t d = edit_distance(word, o);
    if (d < best_d && d < std::max(word.size(), o.size())) {
      best_d = d;
      best = o;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// ---- Values ------------------------------------------------------------------------------------

double number(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_number()) fail(c, path, "expected a number, got " + got(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(c, path, "expected a finite number, got " + got(j));
  return v;
}

int integer(const Ctx& c, const json& j, const std::string& path) {
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v < -2147483647 || v > 2147483647) fail(c, path, "integer out of range: " + j.dump());
    return static_cast<int>(v);
  }
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 2147483647.0)
      return static_cast<int>(v);
  }
  fail(c, path, "expected an integer, got " + got(j));
}

bool boolean(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_boolean()) fail(c, path, "expected true or false, got " + got(j));
  return j.get<bool>();
}

std::string text(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_string()) fail(c, path, "expected a string, got " + got(j));
  return j.get<std::string>();
}

Vec3 vec3(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    fail(c, path, "expected an array of 3 numbers [x, y, z], got " + got(j));
  return Vec3(number(c, j[0], at(path, 0)), number(c, j[1], at(path, 1)),
              number(c, j[2], at(path, 2)));
}

// One of `options`, as its index.
std::size_t choice(const Ctx& c, const json& j, const std::string& path, const Keys& options,
                   const std::string& what) {
  const std::string s = text(c, j, path);
  for (std::size_t i = 0; i < options.size(); ++i)
    if (s == options[i]) return i;
  fail(c, path,
       "unknown " + what + " '" + s + "'" + did_you_mean(s, options) + "; expected " +
           list(options));
}

std::string show(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void require(const Ctx& c, const std::string& path, bool ok, const std::string& rule, double v) {
  if (!ok) fail(c, path, "out of range: must be " + rule + ", got " + show(v));
}
double positive(const Ctx& c, const json& j, const std::string& path) {
  const double v = number(c, j, path);
  require(c, path, v > 0, "> 0", v);
  return v;
}
double non_negative(const Ctx& c, const json& j, const std::string& path) {
  const double v = number(c, j, path);
  require(c, path, v >= 0, ">= 0", v);
  return v;
}
int int_at_least(const Ctx& c, const json& j, const std::string& path, int lo) {
  const int v = integer(c, j, path);
  require(c, path, v >= lo, ">= " + std::to_string(lo), v);
  return v;
}
int int_in(const Ctx& c, const json& j, const std::string& path, int lo, int hi) {
  const int v = integer(c, j, path);
  require(c, path, v >= lo && v <= hi, "in " + std::to_string(lo) + ".." + std::to_string(hi), v);
  return v;
}

Vec3 box_size(const Ctx& c, const json& j, const std::string& path) {
  if (j.is_number()) return Vec3::Constant(positive(c, j, path));
  const Vec3 size = vec3(c, j, path);
  for (std::size_t a = 0; a < 3; ++a) require(c, at(path, a), size[a] > 0, "> 0", size[a]);
  return size;
}

// A list of small integers in [0, hi], each once.
std::vector<int> index_list(const Ctx& c, const json& j, const std::string& path, int hi,
                            const std::string& what) {
  if (!j.is_array()) fail(c, path, "expected an array of " + what + ", got " + got(j));
  std::vector<int> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const int v = int_in(c, j[i], at(path, i), 0, hi);
    if (std::find(out.begin(), out.end(), v) != out.end())
      fail(c, at(path, i), "duplicate " + std::to_string(v));
    out.push_back(v);
  }
  return out;
}

Eigen::Matrix3d rotation_matrix(const Ctx& c, const json& j, const std::string& path) {
  Eigen::Matrix3d r;
  if (j.is_object()) {
    const Obj o(c, j, path, {"axis", "degrees"}, "for an axis-angle orientation");
    const Vec3 axis = vec3(c, o.need("axis"), o.key("axis"));
    if (!(axis.norm() > 0)) fail(c, o.key("axis"), "out of range: the axis must not be zero");
    const double degrees = number(c, o.need("degrees"), o.key("degrees"));
    r = Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
    return r;
  }
  if (!j.is_array() || j.size() != 3)
    fail(c, path,
         "expected {\"axis\": [x, y, z], \"degrees\": a} or a 3x3 rotation matrix (3 rows of 3 "
         "numbers), got " +
             got(j));
  for (std::size_t row = 0; row < 3; ++row) {
    const Vec3 v = vec3(c, j[row], at(path, row));
    r.row(static_cast<Eigen::Index>(row)) = v.transpose();
  }
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (!(orthogonality <= 1e-9))
    fail(c, path,
         "out of range: not a rotation (R^T R differs from the identity by " + show(orthogonality) +
             "; the rows must be orthonormal to 1e-9)");
  if (!(r.determinant() > 0))
    fail(c, path, "out of range: a reflection (determinant -1), not a rotation");
  return r;
}

const json* switch_section(const Ctx& c, const json& j, const std::string& path, bool& enabled) {
  if (j.is_boolean()) {
    enabled = j.get<bool>();
    return nullptr;
  }
  if (!j.is_object()) fail(c, path, "expected true, false or an object of options, got " + got(j));
  enabled = true;
  return &j;
}

// A file the scene refers to: absolute (relative paths against the scene's directory), and it
// must exist as a file.
fs::path file_path(const Ctx& c, const json& j, const std::string& path) {
  const std::string s = text(c, j, path);
  if (s.empty()) fail(c, path, "expected a file name, got an empty string");
  fs::path p(s);
  if (p.is_relative()) p = c.dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::exists(p, ec)) fail_io(c, path, "file not found: '" + p.string() + "'");
  if (fs::is_directory(p, ec)) fail_io(c, path, "'" + p.string() + "' is a directory, not a file");
  if (!fs::is_regular_file(p, ec)) {
    fail_io(c, path, "'" + p.string() + "' is not a regular file (a FIFO, socket or device)");
  }
  return p;
}

// ---- Objects -----------------------------------------------------------------------------------

Obj::Obj(const Ctx& c, const json& j, std::string path, Keys known, const std::string& context)
    : c_(c), j_(j), path_(std::move(path)), known_(std::move(known)) {
  if (!j.is_object()) fail(c, path_, "expected an object, got " + got(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
    fail(c, join(path_, it.key()),
         "unknown key" + (context.empty() ? "" : " " + context) + did_you_mean(it.key(), known_) +
             "; known keys: " + list(known_, " and "));
  }
}

const json* Obj::find(const std::string& key) const {
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

const json& Obj::need(const std::string& key, const std::string& why) const {
  const json* p = find(key);
  if (!p) fail(c_, join(path_, key), "missing key" + (why.empty() ? "" : " (" + why + ")"));
  return *p;
}

double Obj::num(const std::string& k, double fallback) const {
  return get(k, fallback, [&](const json& j, const std::string& p) { return number(c_, j, p); });
}
double Obj::pos(const std::string& k, double fallback) const {
  return get(k, fallback, [&](const json& j, const std::string& p) { return positive(c_, j, p); });
}
double Obj::nonneg(const std::string& k, double fallback) const {
  return get(k, fallback,
             [&](const json& j, const std::string& p) { return non_negative(c_, j, p); });
}
int Obj::int_min(const std::string& k, int fallback, int lo) const {
  return get(k, fallback,
             [&](const json& j, const std::string& p) { return int_at_least(c_, j, p, lo); });
}
int Obj::int_range(const std::string& k, int fallback, int lo, int hi) const {
  return get(k, fallback,
             [&](const json& j, const std::string& p) { return int_in(c_, j, p, lo, hi); });
}
bool Obj::flag(const std::string& k, bool fallback) const {
  return get(k, fallback, [&](const json& j, const std::string& p) { return boolean(c_, j, p); });
}
std::string Obj::str(const std::string& k, std::string fallback) const {
  return get(k, fallback, [&](const json& j, const std::string& p) { return text(c_, j, p); });
}
Vec3 Obj::v3(const std::string& k, const Vec3& fallback) const {
  return get(k, fallback, [&](const json& j, const std::string& p) { return vec3(c_, j, p); });
}

std::size_t type_of(const Ctx& c, const json& j, const std::string& path, const Keys& types,
                    const std::string& what) {
  if (!j.is_object()) fail(c, path, "expected an object, got " + got(j));
  const auto it = j.find("type");
  if (it == j.end())
    fail(c, join(path, "type"), "missing key (the " + what + ": " + list(types) + ")");
  return choice(c, *it, join(path, "type"), types, what);
}

// ---- JSON syntax -------------------------------------------------------------------------------

namespace {

// Rejects a key given twice in one object (the JSON library would keep the last silently),
// naming its key path. Runs as the parser's callback.
class DuplicateKeys {
 public:
  explicit DuplicateKeys(const Ctx& c) : c_(c) {}
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames_.push_back({event == json::parse_event_t::array_start, child_path(), {}, "", -1});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.last_key = parsed.get<std::string>();
        if (!f.keys.insert(f.last_key).second)
          fail(c_, join(f.path, f.last_key), "duplicate key (given twice in the same object)");
        break;
      }
      case json::parse_event_t::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::string path;
    std::set<std::string> keys;
    std::string last_key;
    long index;
  };
  // The path of a container that starts now, as the current frame's next element.
  std::string child_path() {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    if (f.array) return at(f.path, static_cast<std::size_t>(++f.index));
    return join(f.path, f.last_key);
  }
  const Ctx& c_;
  std::vector<Frame> frames_;
};

}  // namespace

json parse_json(const Ctx& c, const std::string& text) {
  try {
    return json::parse(text, DuplicateKeys(c), /*allow_exceptions=*/true,
                       /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    // Line and column of the byte where the parser stopped.
    const std::size_t stop = std::min<std::size_t>(e.byte, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < stop; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const std::size_t colon = what.find(": ");  // drop the library's own position prefix
    if (colon != std::string::npos) what = what.substr(colon + 2);
    // The library quotes what it last read ("last read: '...'"): not repeated, a message names
    // the place but never shows a file's contents.
    const std::size_t quoted = what.find("; last read:");
    if (quoted != std::string::npos) what = what.substr(0, quoted);
    throw IoError("scene '" + c.file + "': JSON syntax error at line " + std::to_string(line) +
                  ", column " + std::to_string(column) + ": " + what);
  } catch (const json::exception& e) {
    // E.g. out_of_range 406, a number too large for a double (found by fuzz/fuzz_scene.cpp);
    // the library gives no position for these.
    std::string what = e.what();
    const std::size_t end = what.find("] ");  // drop the library's "[json.exception...] "
    if (end != std::string::npos) what = what.substr(end + 2);
    throw IoError("scene '" + c.file + "': JSON error: " + what);
  }
}

}  // namespace bubbles::io::scene_detail
