#pragma once
// Internal to io/scene*.cpp (not installed): the JSON key reader behind io::parse_scene. Every
// message it throws has the form "scene '<file>': <key path>: <what is wrong>" (docs/scenes.md,
// "Rules that hold everywhere"); wrong types, unknown keys and values out of range are
// InvalidInput, a missing or unreadable file is IoError. Tests compare the messages byte for byte.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "geometry/types.h"

namespace bubbles::io {
struct SceneSeed;
}

namespace bubbles::io::scene_detail {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Keys = std::vector<std::string>;
using geometry::Vec3;

// ---- Messages ----------------------------------------------------------------------------------

struct Ctx {
  std::string file;  // the scene, as named in messages
  fs::path dir;      // relative paths resolve here
};

/// "path.key" ("key" at the top level).
std::string join(const std::string& path, const std::string& key);
/// "path[i]".
std::string at(const std::string& path, std::size_t i);
/// The path as a message names it: "(top level)" when empty.
std::string where(const std::string& path);

/// Throws InvalidInput "scene '<file>': <path>: <what>".
[[noreturn]] void fail(const Ctx& c, const std::string& path, const std::string& what);
/// Throws IoError "scene '<file>': <path>: <what>".
[[noreturn]] void fail_io(const Ctx& c, const std::string& path, const std::string& what);

/// What the file holds there, for "expected X, got Y": the JSON type and its text, cut to 40
/// characters.
std::string got(const json& j);
/// "a, b or c" (or, with last = " and ", "a, b and c").
std::string list(const Keys& words, const char* last = " or ");
/// Case-insensitive Levenshtein distance.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// " (did you mean 'x'?)" for the closest option within a few edits, else "".
std::string did_you_mean(const std::string& word, const Keys& options);
/// A number as messages show it (17 significant digits).
std::string show(double v);

// ---- Values: each returns the value at `path` or throws InvalidInput naming it ----------------

/// A finite number.
double number(const Ctx& c, const json& j, const std::string& path);
/// An integer within +-2147483647, written 3 or 3.0.
int integer(const Ctx& c, const json& j, const std::string& path);
/// true or false.
bool boolean(const Ctx& c, const json& j, const std::string& path);
/// A string.
std::string text(const Ctx& c, const json& j, const std::string& path);
/// An array of 3 finite numbers [x, y, z].
Vec3 vec3(const Ctx& c, const json& j, const std::string& path);
/// One of `options` (a string), as its index; `what` names it in the message ("unknown <what>").
std::size_t choice(const Ctx& c, const json& j, const std::string& path, const Keys& options,
                   const std::string& what);

/// Throws "out of range: must be <rule>, got <v>" unless `ok`.
void require(const Ctx& c, const std::string& path, bool ok, const std::string& rule, double v);
/// A number > 0.
double positive(const Ctx& c, const json& j, const std::string& path);
/// A number >= 0.
double non_negative(const Ctx& c, const json& j, const std::string& path);
/// An integer >= lo.
int int_at_least(const Ctx& c, const json& j, const std::string& path, int lo);
/// An integer in lo..hi.
int int_in(const Ctx& c, const json& j, const std::string& path, int lo, int hi);
/// A box's edge lengths: one number > 0 (a cube) or 3 numbers > 0.
Vec3 box_size(const Ctx& c, const json& j, const std::string& path);
/// An array of distinct integers in 0..hi; `what` names them in the message ("corners (0..7)").
std::vector<int> index_list(const Ctx& c, const json& j, const std::string& path, int hi,
                            const std::string& what);
/// A rotation given as {"axis": [x, y, z], "degrees": a} (the axis not zero) or as a 3x3 matrix,
/// row by row, that is a rotation: orthonormal rows to 1e-9 and determinant > 0.
Eigen::Matrix3d rotation_matrix(const Ctx& c, const json& j, const std::string& path);
/// A switch: true / false, or an object of options (enabled unless its "enabled" says false).
/// Sets `enabled` and returns the object to read the options from, or null for a bool.
const json* switch_section(const Ctx& c, const json& j, const std::string& path, bool& enabled);

/// A file the scene refers to: absolute (relative paths against the scene's directory) and
/// normalised. A non-string or empty name is InvalidInput; a file that is missing, a directory or
/// not a regular file is IoError.
fs::path file_path(const Ctx& c, const json& j, const std::string& path);

// ---- Objects -----------------------------------------------------------------------------------

/// An object whose keys must all be in `known`, checked on construction (first, so that a typo is
/// reported as such rather than as the missing key it was meant to be); `context` ("for a box
/// seed") goes into the unknown-key message. Holds references: `c` and `j` must outlive it.
class Obj {
 public:
  Obj(const Ctx& c, const json& j, std::string path, Keys known, const std::string& context = "");

  /// The value of `key`, or null when absent.
  const json* find(const std::string& key) const;
  bool has(const std::string& key) const { return find(key) != nullptr; }
  /// The value of `key`; throws "missing key (<why>)" when absent.
  const json& need(const std::string& key, const std::string& why = "") const;
  /// The key path of `k` in this object.
  std::string key(const std::string& k) const { return join(path_, k); }
  const std::string& path() const { return path_; }

  /// Optional values: `fn(json, path)` when present, else `fallback`.
  template <class T, class Fn>
  T get(const std::string& k, T fallback, Fn&& fn) const {
    const json* p = find(k);
    return p ? fn(*p, key(k)) : fallback;
  }
  // The typed readers above, for an optional key.
  double num(const std::string& k, double fallback) const;
  double pos(const std::string& k, double fallback) const;
  double nonneg(const std::string& k, double fallback) const;
  int int_min(const std::string& k, int fallback, int lo) const;
  int int_range(const std::string& k, int fallback, int lo, int hi) const;
  bool flag(const std::string& k, bool fallback) const;
  std::string str(const std::string& k, std::string fallback) const;
  Vec3 v3(const std::string& k, const Vec3& fallback) const;

 private:
  const Ctx& c_;
  const json& j_;
  std::string path_;
  Keys known_;
};

/// The "type" of a polymorphic object, as an index into `types`: throws when `j` is not an
/// object, when "type" is missing (listing `types`) or is not one of them.
std::size_t type_of(const Ctx& c, const json& j, const std::string& path, const Keys& types,
                    const std::string& what);

// ---- Sections read in their own files ---------------------------------------------------------

/// One entry of "seeds" at `path` (io/scene_seeds.cpp; docs/scenes.md, seeds), a "cell" or
/// "cells" seed's corner file read: throws like the readers above.
SceneSeed parse_seed(const Ctx& c, const json& j, const std::string& path);

// ---- JSON syntax -------------------------------------------------------------------------------

/// The scene's text as JSON, `//` and `/* */` comments allowed. A key given twice in one object
/// (the JSON library would keep the last silently) is InvalidInput naming its key path; a syntax
/// error is IoError "scene '<file>': JSON syntax error at line L, column C: <what>", other library
/// errors IoError "scene '<file>': JSON error: <what>".
json parse_json(const Ctx& c, const std::string& text);

}  // namespace bubbles::io::scene_detail
