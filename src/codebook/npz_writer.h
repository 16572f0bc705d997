#pragma once
// Joins .npy arrays, written in pieces (by chunks of work, by shards), into one array: a NumPy
// .npz (a zip of stored, uncompressed NAME.npy entries, what np.savez writes) or a plain .npy.
// Streaming: the pieces' bodies are copied in order behind a new header, so nothing is held in
// memory whatever the size; zip64 where an entry passes 4 GiB. Atomic (a hidden partial name,
// renamed when complete), and the zip's bytes depend only on the arrays (no time stamps).
#include <filesystem>
#include <string>
#include <vector>

namespace binsynth {

struct NpyPieces {
  std::string name;                          // entry name in the .npz, without ".npy"
  std::string descr;                         // "|u1", "|b1", "<f4", "<f8"
  std::vector<size_t> shape;                 // of the joined array
  size_t itemSize = 1;
  std::vector<std::filesystem::path> pieces; // .npy files whose bodies are concatenated, in order
};

void writeNpz(const std::filesystem::path& file, const std::vector<NpyPieces>& arrays);
void writeJoinedNpy(const std::filesystem::path& file, const NpyPieces& array);

// Bytes of the data of a .npy file (after its header); throws on anything but a .npy v1/v2.
size_t npyDataOffset(const std::filesystem::path& file);

}  // namespace binsynth
