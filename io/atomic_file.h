#pragma once
// Whole-or-nothing file output: content goes to a temporary file in the target's folder, which
// is renamed over the target only once it is complete.
#include <string>

namespace bubbles::io {

/// Writes `content` to `path` atomically. Throws IoError naming the path on failure and leaves
/// neither a partial `path` nor the temporary file behind.
void write_file_atomically(const std::string& path, const std::string& content);

/// A temporary name next to `path` (same folder, unique to this process and call).
std::string temporary_name_for(const std::string& path);

}  // namespace bubbles::io
