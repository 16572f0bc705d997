#pragma once
// An advisory lock held by an open file (flock): what lets several processes (Slurm array tasks,
// two identical jobs) share one dataset folder, each making a scene no other live process is
// making. The kernel drops the lock when its holder exits, however it exits (SIGKILL included),
// so a dead process never holds a scene forever. NFS (v4, or v3 with lockd) carries flock
// locks between machines on Linux.
#include <filesystem>
#include <optional>

namespace binsynth {

class FileLock {
 public:
  // Creates `file` if needed and takes an exclusive lock on it without waiting; nullopt when
  // another process holds it. Throws when the file cannot be created.
  static std::optional<FileLock> tryLock(const std::filesystem::path& file);
  // The same, waiting for the lock (short critical sections: a dataset's root files).
  static FileLock lock(const std::filesystem::path& file);
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&&) = delete;
  FileLock(const FileLock&) = delete;
  // Removes the lock file, then releases the lock. A process that opened the file before the
  // removal and locks it afterwards notices (the name no longer leads to the file it holds) and
  // tries again; so at most one live process holds the lock of a name at any time.
  ~FileLock();

 private:
  static std::optional<FileLock> acquire(const std::filesystem::path& file, bool wait);
  FileLock(std::filesystem::path file, int fd) : file_(std::move(file)), fd_(fd) {}
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace binsynth
