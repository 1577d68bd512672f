#pragma once
// Whole-or-nothing file output: content goes to a temporary file in the target's folder, created
// exclusively (O_CREAT | O_EXCL | O_NOFOLLOW, so a planted file or symlink is never written
// through), written, fsync'd, and renamed over the target only once it is complete.
#include <string>
#include <string_view>

namespace bubbles::io {

/// Writes `content` to `path` atomically. Throws IoError naming the path and the system's reason
/// (for example "No space left on device") on failure, and leaves neither a partial `path` nor
/// the temporary file behind. Thread-safe (each call has its own temporary name).
void write_file_atomically(const std::string& path, std::string_view content);

/// The marker in every temporary name: `<path>` + kTemporaryMarker + `<pid>-<n>`.
inline constexpr std::string_view kTemporaryMarker = ".bubbles-tmp-";

/// A temporary name next to `path` (same folder, unique to this process and call).
std::string temporary_name_for(const std::string& path);

/// Removes the temporary files that a killed process left in `folder` (names with
/// kTemporaryMarker whose process no longer runs). Returns how many were removed. Never throws
/// for a file it cannot remove (it is left); throws IoError when the folder cannot be listed.
int remove_stale_temporaries(const std::string& folder);

/// A file that grows step by step in time linear in its final size (a series' .pvd, summary.csv,
/// events.jsonl): created atomically with its initial content, then written in place. Each
/// append() or rewrite_from() is one write() call of the whole text, so an interrupted run leaves
/// every earlier call's text complete. Not thread-safe; movable, not copyable.
class GrowingFile {
 public:
  /// Creates `path` atomically holding `initial` (replacing a file or symlink there, never
  /// writing through one), then opens it. Throws IoError naming the path and the reason.
  GrowingFile(std::string path, std::string_view initial);
  GrowingFile(GrowingFile&&) noexcept;
  GrowingFile& operator=(GrowingFile&&) noexcept;
  GrowingFile(const GrowingFile&) = delete;
  GrowingFile& operator=(const GrowingFile&) = delete;
  ~GrowingFile();
  /// Appends `text`. Throws IoError naming the path and the system's reason.
  void append(std::string_view text);
  /// Replaces everything from byte `offset` on with `text` (offset <= size()).
  void rewrite_from(std::size_t offset, std::string_view text);
  std::size_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::size_t size_ = 0;
};

}  // namespace bubbles::io
