#include "io/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "geometry/exceptions.h"
#include "io/atomic_file.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLockName = ".bubbles-lock";
constexpr const char* kManifestName = ".bubbles-manifest";
constexpr const char* kManifestHeader =
    "# files written by a bubbles run; removed by the next run\n";

bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

void write_all(int fd, const std::string& what, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError("cannot write '" + what + "': " + std::strerror(errno));
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

RunDirectory::RunDirectory(fs::path dir) : dir_(std::move(dir)) {
  const std::string where = "output directory '" + dir_.string() + "'";
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_)) {
    throw IoError("cannot create " + where + ": " + (ec ? ec.message() : "not a directory"));
  }
  const std::string lock_path = (dir_ / kLockName).string();
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw IoError("cannot lock " + where + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char buf[64] = {0};
    const ssize_t n = ::pread(lock_fd_, buf, sizeof buf - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (error == EWOULDBLOCK) {
      std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw IoError(where + " is in use by another bubbles run" +
                    (holder.empty() ? std::string() : " (" + holder + ")") +
                    ": wait for it to finish or choose another --out");
    }
    throw IoError("cannot lock " + where + ": " + std::strerror(error));
  }
  const std::string holder = "pid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, holder.data(), holder.size(), 0) < 0) {
    throw IoError("cannot lock " + where + ": " + std::strerror(errno));
  }

  // The earlier run's files, as its manifest lists them (names only, inside the directory).
  const fs::path manifest = dir_ / kManifestName;
  if (fs::is_symlink(manifest, ec)) fs::remove(manifest, ec);
  {
    std::ifstream in(manifest);
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#' || !plain_name(line)) continue;
      if (line == kLockName || line == kManifestName) continue;
      const fs::path f = dir_ / line;
      if (fs::is_directory(fs::symlink_status(f, ec))) continue;
      if (fs::remove(f, ec)) ++removed_;
    }
  }
  removed_temporaries_ = remove_stale_temporaries(dir_.string());
  fs::remove(manifest, ec);
  manifest_fd_ = ::open(manifest.string().c_str(),
                        O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (manifest_fd_ < 0) {
    throw IoError("cannot write '" + manifest.string() + "': " + std::strerror(errno));
  }
  write_all(manifest_fd_, manifest.string(), kManifestHeader);
}

RunDirectory::~RunDirectory() {
  if (manifest_fd_ >= 0) ::close(manifest_fd_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

std::string RunDirectory::file(const std::string& name) {
  if (!plain_name(name) || name == kLockName || name == kManifestName) {
    throw InvalidInput("RunDirectory::file: '" + name + "' is not a plain file name");
  }
  const fs::path path = dir_ / name;
  if (recorded_.count(name) == 0) {
    // Whatever is there now, no run wrote (the earlier run's files are gone): a user's file, or
    // a run's from before runs kept a manifest. Never replaced, so never lost.
    std::error_code ec;
    if (fs::exists(fs::symlink_status(path, ec))) {
      throw IoError("'" + path.string() + "' exists and no earlier bubbles run wrote it (" +
                    kManifestName +
                    " does not list it): a run never replaces a file it did not write; move "
                    "it away or choose another --out");
    }
    recorded_.insert(name);
    write_all(manifest_fd_, (dir_ / kManifestName).string(), name + "\n");
  }
  return path.string();
}

RunEstimate available_resources(const fs::path& dir) {
  RunEstimate e;
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) e.memory_available = static_cast<std::uint64_t>(pages) * page;
  // MemAvailable counts reclaimable caches too, which the kernel gives back to a run.
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    std::uint64_t kb = 0;
    meminfo >> kb;
    if (key == "MemAvailable:") e.memory_available = kb * 1024;
    meminfo.ignore(64, '\n');
  }
  struct statvfs st {};
  if (::statvfs(dir.string().c_str(), &st) == 0) {
    e.disk_available = static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
  }
  return e;
}

}  // namespace bubbles::io
