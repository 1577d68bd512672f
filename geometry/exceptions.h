#pragma once
// The project's error hierarchy (after pmp-library's exceptions.h). Every message names the
// input (file or argument), the place and what is wrong.
#include <stdexcept>
#include <string>

namespace bubbles {

/// Base of every error the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A caller passed a value that is out of range or malformed (bad depth, bad option).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// A hexahedral cell that cannot carry a bubble: degenerate, inverted or self-intersecting.
class InvalidCell : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// A file could not be read or written, or its content is not what was expected.
class IoError : public Error {
 public:
  using Error::Error;
};

/// Runs fn(); a bubbles::Error it throws is rethrown as the same class with `prefix` in front
/// of its message, so that callers can still tell bad input from a failed read.
template <class Fn>
void with_prefix(const std::string& prefix, Fn&& fn) {
  try {
    fn();
  } catch (const InvalidCell& e) {
    throw InvalidCell(prefix + e.what());
  } catch (const InvalidInput& e) {
    throw InvalidInput(prefix + e.what());
  } catch (const IoError& e) {
    throw IoError(prefix + e.what());
  } catch (const Error& e) {
    throw Error(prefix + e.what());
  }
}

}  // namespace bubbles
