#pragma once
// Streams a C-order NumPy .npy array (format 1.0) to disk entry by entry, so a 600k-entry
// codebook never has to be in memory at once. Written under a hidden partial name and renamed
// on close(): an interrupted run leaves no .npy that numpy would load as complete.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace binsynth {

class NpyWriter {
 public:
  // descr: NumPy type string ("|u1", "<f8", "<i4", "<f4"); shape[0] = number of entries.
  NpyWriter(const std::filesystem::path& file, const std::string& descr, std::vector<size_t> shape, size_t itemSize);
  ~NpyWriter();
  NpyWriter(const NpyWriter&) = delete;
  NpyWriter& operator=(const NpyWriter&) = delete;

  void append(const void* data, size_t bytes);  // whole entries, in order
  void close();                                  // checks the size, flushes, renames

 private:
  std::filesystem::path file_, tmp_;
  std::FILE* f_ = nullptr;
  size_t expected_ = 0, written_ = 0;
};

// The header bytes of a .npy file (for tests and readers).
std::string npyHeader(const std::string& descr, const std::vector<size_t>& shape);

}  // namespace binsynth
