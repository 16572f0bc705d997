#include "core/memory_usage.h"

#include <fstream>
#include <sstream>
#include <string>

namespace binsynth {

MemoryUsage currentMemoryUsage() {
  MemoryUsage m;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    double kib = 0;
    fields >> key >> kib;
    if (key == "VmRSS:") m.residentMiB = kib / 1024;
    if (key == "VmHWM:") m.peakMiB = kib / 1024;
  }
  return m;
}

}  // namespace binsynth
