#include "core/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace binsynth {
namespace fs = std::filesystem;

std::optional<FileLock> FileLock::tryLock(const fs::path& file) { return acquire(file, false); }

FileLock FileLock::lock(const fs::path& file) { return std::move(*acquire(file, true)); }

std::optional<FileLock> FileLock::acquire(const fs::path& file, bool wait) {
  for (;;) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot create lock file " + file.string() + ": " + std::strerror(errno));
    if (::flock(fd, wait ? LOCK_EX : LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK) return std::nullopt;
      throw std::runtime_error("cannot lock " + file.string() + ": " + std::strerror(err));
    }
    // The holder before us may have removed the file between our open and our lock: then we hold
    // a lock on a file nobody else can find, and must lock the one now under that name.
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(file.c_str(), &named) == 0 && held.st_dev == named.st_dev && held.st_ino == named.st_ino)
      return FileLock(file, fd);
    ::close(fd);
  }
}

FileLock::FileLock(FileLock&& other) noexcept : file_(std::move(other.file_)), fd_(other.fd_) { other.fd_ = -1; }

FileLock::~FileLock() {
  if (fd_ < 0) return;
  std::error_code ignored;
  fs::remove(file_, ignored);  // while still held: see tryLock
  ::close(fd_);                // closing the last descriptor releases the lock
}

}  // namespace binsynth
