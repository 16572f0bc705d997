#include "core/disk_space.h"

#include <sys/statvfs.h>

namespace binsynth {
namespace fs = std::filesystem;

std::optional<uint64_t> freeBytesFor(const fs::path& path) {
  fs::path p = fs::absolute(path);
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  struct statvfs s {};
  if (::statvfs(p.c_str(), &s) != 0) return std::nullopt;
  return static_cast<uint64_t>(s.f_bavail) * static_cast<uint64_t>(s.f_frsize);
}

}  // namespace binsynth
