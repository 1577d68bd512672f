#pragma once
// A run owns its output directory (docs/architecture.md, "Output directory"): one run at a time
// (a lock), and a manifest of every file the run writes, so that the next run into the same
// directory removes exactly the earlier run's files and nothing else.
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

namespace bubbles::io {

/// Exclusive use of an output directory for one run. Not thread-safe.
class RunDirectory {
 public:
  /// Creates `dir` (and parents) if needed and takes its lock (`.bubbles-lock`, flock: released
  /// by the kernel when the process ends in any way). Then removes the files the previous run's
  /// manifest (`.bubbles-manifest`) lists and temporary files of killed processes
  /// (io/atomic_file.h), and starts an empty manifest. Files the manifest does not list are
  /// never touched. Throws IoError naming the directory: it cannot be created or is not a
  /// directory, or another process holds the lock ("in use by another bubbles run (pid N)").
  explicit RunDirectory(std::filesystem::path dir);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  /// `name` (a plain file name) inside the directory, recorded in the manifest before it is
  /// returned, so a file is listed before it exists. Throws InvalidInput for a name with a
  /// separator or "..", IoError when the manifest cannot be written or when something that no
  /// run wrote already has that name (a user's file, or a run's from before manifests): a run
  /// never replaces a file it did not write.
  std::string file(const std::string& name);

  const std::filesystem::path& path() const { return dir_; }
  /// Files of the earlier run removed by the constructor, and stale temporaries.
  int removed_files() const { return removed_; }
  int removed_temporaries() const { return removed_temporaries_; }
  /// Every name recorded so far.
  const std::set<std::string>& files() const { return recorded_; }

 private:
  std::filesystem::path dir_;
  int lock_fd_ = -1;
  int manifest_fd_ = -1;
  std::set<std::string> recorded_;
  int removed_ = 0, removed_temporaries_ = 0;
};

/// The estimated memory and disk a run needs, for a clear message before it starts.
struct RunEstimate {
  std::uint64_t memory_bytes = 0;  ///< surfaces and per-bubble state at the largest population
  std::uint64_t disk_bytes = 0;    ///< all output step files
  std::uint64_t memory_available = 0, disk_available = 0;  ///< 0 when unknown
};

/// Memory and disk available to a run writing into `dir` (sysconf and statvfs); the bytes needed
/// are the caller's (they depend on the scene). Never throws.
RunEstimate available_resources(const std::filesystem::path& dir);

}  // namespace bubbles::io
