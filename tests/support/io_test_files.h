#pragma once
// Helpers shared by the reader tests (tests/io/readers_test.cpp, tests/io/vtk_xml_reader_test.cpp):
// reading a file back whole, and the message of the IoError a call throws (their per-test
// directory is tests/support/temp_dir_test.h's).
#include <gtest/gtest.h>

#include <exception>
#include <fstream>
#include <ios>
#include <sstream>
#include <string>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::testing {

/// The whole content of `path` (empty if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The message of the exception of type E that `f` throws (fails the test if it throws nothing
/// or another type).
template <class E, class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not the expected exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception";
  return {};
}

/// The message of the IoError `f` throws (fails the test if it throws nothing or another type).
template <class F>
std::string io_error(F&& f) {
  return error_message<IoError>(std::forward<F>(f));
}

}  // namespace bubbles::testing
