#pragma once
// Internal to io/scene*.cpp: rethrowing a library error with the scene file and key path in
// front, keeping its type so that callers can still tell bad input from a failed read.
#include <string>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::io::scene_detail {

/// Runs fn(); a bubbles::Error it throws is rethrown as the same class with the message
/// "scene '<file>': <key>: <original message>".
template <class Fn>
void with_key(const std::string& file, const std::string& key, Fn&& fn) {
  with_prefix("scene '" + file + "': " + key + ": ", std::forward<Fn>(fn));
}

}  // namespace bubbles::io::scene_detail
