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

}  // namespace bubbles
