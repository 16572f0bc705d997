#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;

static const std::string& hostName() {
  static const std::string name = [] {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == 0) return std::string("host");
    std::string s(buf);
    for (char& ch : s)
      if (ch == '/' || ch == '.') ch = '_';
    return s;
  }();
  return name;
}

fs::path partialPathFor(const fs::path& finalPath) {
  static std::atomic<uint64_t> counter{0};
  return finalPath.parent_path() / ("." + finalPath.filename().string() + "." + hostName() + "." + std::to_string(::getpid()) + "-" +
                                    std::to_string(counter++) + ".partial");
}

int removeStalePartials(const fs::path& dir, bool all) {
  int removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const std::string suffix = ".partial";
    if (name.size() < suffix.size() + 2 || name[0] != '.' || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    bool stale = all;
    if (!all) {
      // ".final.HOST.PID-N.partial": ours when HOST matches and PID no longer runs.
      const std::string core = name.substr(0, name.size() - suffix.size());
      const size_t dash = core.rfind('-'), dot = core.rfind('.', dash);
      if (dash == std::string::npos || dot == std::string::npos || dot == 0) continue;
      const size_t hostDot = core.rfind('.', dot - 1);
      if (hostDot == std::string::npos || core.substr(hostDot + 1, dot - hostDot - 1) != hostName()) continue;
      const long pid = std::strtol(core.c_str() + dot + 1, nullptr, 10);
      stale = pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    }
    std::error_code rm;
    if (stale && fs::remove(e.path(), rm)) ++removed;
  }
  return removed;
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

static std::string readAll(const fs::path& p, bool& ok) {
  std::ifstream in(p, std::ios::binary);
  ok = bool(in);
  std::ostringstream s;
  if (ok) s << in.rdbuf();
  return s.str();
}

bool fileAbsentOrHolds(const fs::path& finalPath, const std::string& bytes) {
  std::error_code ec;
  if (!fs::exists(finalPath, ec)) return true;
  bool ok = false;
  const std::string have = readAll(finalPath, ok);
  return ok && have == bytes;
}

std::string readFileBytes(const fs::path& file) {
  bool ok = false;
  std::string bytes = readAll(file, ok);
  if (!ok) throw InputError(file.string() + ": cannot read the file");
  return bytes;
}

static void requireSame(const fs::path& finalPath, const std::string& bytes) {
  if (!fileAbsentOrHolds(finalPath, bytes))
    throw InputError(finalPath.string() + " already exists with other content: the folder holds the output of another config or version; "
                     "use a new --out, or remove the folder");
}

bool writeFileOnce(const fs::path& finalPath, const std::string& bytes) {
  std::error_code ec;
  if (fs::exists(finalPath, ec)) {
    requireSame(finalPath, bytes);
    return false;
  }
  const fs::path tmp = partialPathFor(finalPath);
  bool linked = false;
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("cannot open " + tmp.string() + " for writing: " + std::strerror(errno));
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.flush();
      if (!out) throw std::runtime_error("writing " + finalPath.string() + " failed (disk full?): " + std::strerror(errno));
    }
    fsyncFile(tmp, finalPath);
    if (::link(tmp.c_str(), finalPath.c_str()) == 0) linked = true;
    else if (errno != EEXIST) throw std::runtime_error("cannot link " + tmp.string() + " to " + finalPath.string() + ": " + std::strerror(errno));
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  fs::remove(tmp, ec);
  if (!linked) requireSame(finalPath, bytes);  // another writer was first
  return linked;
}

void ensureDirectory(const fs::path& dir) {
  std::error_code ec;
  // What the user named wrongly is input (exit 2): a file, a dangling link, a read-only place.
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    const fs::file_status ls = fs::symlink_status(p, ec);
    if (ec || !fs::exists(ls)) {
      if (p == p.parent_path()) break;
      continue;
    }
    if (fs::is_symlink(ls) && !fs::exists(fs::status(p, ec)))
      throw InputError(p.string() + ": is a symbolic link to " + fs::read_symlink(p, ec).string() + ", which does not exist");
    if (!fs::is_directory(fs::status(p, ec))) throw InputError(p.string() + ": is a file, not a folder");
    break;
  }
  fs::create_directories(dir, ec);
  if (ec == std::errc::read_only_file_system || ec == std::errc::permission_denied)
    throw InputError("cannot create folder " + dir.string() + ": " + ec.message());
  if (ec) throw std::runtime_error("cannot create folder " + dir.string() + ": " + ec.message());
}

}  // namespace binsynth
