#include "io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "geometry/exceptions.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

std::string reason(int error) {
  return std::strerror(error);
}

// Closes the descriptor and removes the temporary file unless released.
class TemporaryFile {
 public:
  TemporaryFile(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(name_.c_str());
  }
  int fd() const { return fd_; }
  // Closes the descriptor; returns 0 or the errno of close().
  int close() {
    const int r = ::close(fd_);
    fd_ = -1;
    return r == 0 ? 0 : errno;
  }
  void release() { released_ = true; }
  const std::string& name() const { return name_; }

 private:
  int fd_;
  std::string name_;
  bool released_ = false;
};

}  // namespace

std::string temporary_name_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + std::string(kTemporaryMarker) + std::to_string(::getpid()) + "-" +
         std::to_string(counter++);
}

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::string fail = "cannot write '" + path + "': ";
  int fd = -1;
  std::string tmp;
  // A name that exists already (planted, or left by a process with a reused pid) is skipped.
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = temporary_name_for(path);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) throw IoError(fail + reason(errno));
  }
  if (fd < 0) throw IoError(fail + "no free temporary name next to it");
  TemporaryFile file(fd, tmp);
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(file.fd(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(fail + reason(errno));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(file.fd()) != 0) throw IoError(fail + reason(errno));
  if (const int e = file.close(); e != 0) throw IoError(fail + reason(e));
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    throw IoError(fail + "rename of the temporary file failed: " + reason(errno));
  }
  file.release();
}

namespace {
void write_all_at(int fd, const std::string& path, std::size_t offset, std::string_view text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::pwrite(fd, data, left, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError("cannot write '" + path + "': " + reason(errno));
    }
    data += n;
    offset += static_cast<std::size_t>(n);
    left -= static_cast<std::size_t>(n);
  }
}
}  // namespace

GrowingFile::GrowingFile(std::string path, std::string_view initial) : path_(std::move(path)) {
  write_file_atomically(path_, initial);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ < 0) throw IoError("cannot write '" + path_ + "': " + reason(errno));
  size_ = initial.size();
}

GrowingFile::GrowingFile(GrowingFile&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), size_(o.size_) {
  o.fd_ = -1;
}

GrowingFile& GrowingFile::operator=(GrowingFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    size_ = o.size_;
    o.fd_ = -1;
  }
  return *this;
}

GrowingFile::~GrowingFile() {
  if (fd_ >= 0) ::close(fd_);
}

void GrowingFile::append(std::string_view text) {
  rewrite_from(size_, text);
}

void GrowingFile::rewrite_from(std::size_t offset, std::string_view text) {
  if (offset > size_) throw InvalidInput("GrowingFile '" + path_ + "': offset past the end");
  write_all_at(fd_, path_, offset, text);
  const std::size_t end = offset + text.size();
  if (end < size_ && ::ftruncate(fd_, static_cast<off_t>(end)) != 0) {
    throw IoError("cannot write '" + path_ + "': " + reason(errno));
  }
  size_ = end;
}

int remove_stale_temporaries(const std::string& folder) {
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw IoError("cannot list '" + folder + "': " + ec.message());
  int removed = 0;
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    const std::size_t at = name.rfind(kTemporaryMarker);
    if (at == std::string::npos) continue;
    const std::string rest = name.substr(at + kTemporaryMarker.size());
    const std::size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0) continue;
    bool digits = true;
    for (std::size_t i = 0; i < dash; ++i) digits = digits && rest[i] >= '0' && rest[i] <= '9';
    if (!digits || dash > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(rest.substr(0, dash)));
    const bool running = pid == ::getpid() || ::kill(pid, 0) == 0 || errno == EPERM;
    if (running) continue;
    if (fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace bubbles::io
