#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace binsynth {
namespace fs = std::filesystem;

fs::path partialPathFor(const fs::path& finalPath) {
  static std::atomic<uint64_t> counter{0};
  return finalPath.parent_path() /
         ("." + finalPath.filename().string() + "." + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".partial");
}

// Flushes the file to disk; a failure (ENOSPC, EIO: data the kernel could not store) or an empty
// file is an error, so that the caller never renames a file that is not what was written.
static void fsyncFile(const fs::path& p, const fs::path& finalPath) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot reopen " + p.string() + ": " + std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int err = errno;
  const off_t size = ::lseek(fd, 0, SEEK_END);
  ::close(fd);
  if (!synced) throw std::runtime_error("writing " + finalPath.string() + " failed (disk full?): " + std::strerror(err));
  if (size <= 0) throw std::runtime_error("writing " + finalPath.string() + " failed (disk full?): the file is empty");
}

void writeAtomically(const fs::path& finalPath, const std::function<void(const fs::path&)>& write) {
  const fs::path tmp = partialPathFor(finalPath);
  try {
    write(tmp);
    fsyncFile(tmp, finalPath);
    std::error_code ec;
    fs::rename(tmp, finalPath, ec);
    if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + finalPath.string() + ": " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void writeTextFileAtomically(const fs::path& finalPath, const std::string& text) {
  writeAtomically(finalPath, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.string() + " for writing: " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) throw std::runtime_error("writing " + finalPath.string() + " failed (disk full?): " + std::strerror(errno));
  });
}

void ensureDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir.string() + ": " + ec.message());
}

}  // namespace binsynth
