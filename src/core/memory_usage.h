#pragma once
// This process's resident memory (Linux /proc/self/status): now and its peak so far.
namespace binsynth {

struct MemoryUsage {
  double residentMiB = 0;  // VmRSS
  double peakMiB = 0;      // VmHWM
};

MemoryUsage currentMemoryUsage();  // zeros where /proc is unavailable

}  // namespace binsynth
