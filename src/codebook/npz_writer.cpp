#include "codebook/npz_writer.h"

#include <zip.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "codebook/npy_writer.h"
#include "core/atomic_file.h"

namespace binsynth {
namespace fs = std::filesystem;

size_t npyDataOffset(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[12] = {};
  in.read(reinterpret_cast<char*>(h), sizeof(h));
  if (!in || std::memcmp(h, "\x93NUMPY", 6) != 0) throw std::runtime_error(file.string() + ": not a .npy file");
  if (h[6] == 1) return 10 + (size_t(h[8]) | size_t(h[9]) << 8);
  if (h[6] == 2 || h[6] == 3) return 12 + (size_t(h[8]) | size_t(h[9]) << 8 | size_t(h[10]) << 16 | size_t(h[11]) << 24);
  throw std::runtime_error(file.string() + ": unknown .npy version");
}

namespace {

size_t expectedBytes(const NpyPieces& a) {
  size_t n = a.itemSize;
  for (size_t d : a.shape) n *= d;
  return n;
}

// Calls sink(data, bytes) with the new header, then every piece's body; checks the total.
void streamArray(const NpyPieces& a, const std::function<void(const void*, size_t)>& sink) {
  const std::string header = npyHeader(a.descr, a.shape);
  sink(header.data(), header.size());
  std::vector<char> buf(1 << 20);
  size_t total = 0;
  for (const fs::path& p : a.pieces) {
    const size_t offset = npyDataOffset(p);
    std::FILE* f = std::fopen(p.c_str(), "rb");
    if (!f) throw std::runtime_error("cannot read " + p.string());
    std::fseek(f, static_cast<long>(offset), SEEK_SET);
    size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
      sink(buf.data(), n);
      total += n;
    }
    std::fclose(f);
  }
  if (total != expectedBytes(a))
    throw std::runtime_error(a.name + ": the pieces hold " + std::to_string(total) + " bytes, the shape needs " + std::to_string(expectedBytes(a)));
}

}  // namespace

void writeNpz(const fs::path& file, const std::vector<NpyPieces>& arrays) {
  writeAtomically(file, [&](const fs::path& tmp) {
    zipFile z = zipOpen64(tmp.c_str(), APPEND_STATUS_CREATE);
    if (!z) throw std::runtime_error("cannot write " + tmp.string());
    try {
      for (const NpyPieces& a : arrays) {
        zip_fileinfo info{};  // all-zero time stamp and attributes: bytes depend on the data only
        const bool zip64 = expectedBytes(a) + 4096 >= 0xffffffffull;
        const std::string name = a.name + ".npy";
        if (zipOpenNewFileInZip64(z, name.c_str(), &info, nullptr, 0, nullptr, 0, nullptr, 0 /* stored */, 0, zip64 ? 1 : 0) != ZIP_OK)
          throw std::runtime_error("cannot add " + name + " to " + file.string());
        streamArray(a, [&](const void* d, size_t n) {
          if (zipWriteInFileInZip(z, d, static_cast<unsigned>(n)) != ZIP_OK)
            throw std::runtime_error("writing " + file.string() + " failed (disk full?)");
        });
        if (zipCloseFileInZip(z) != ZIP_OK) throw std::runtime_error("writing " + file.string() + " failed (disk full?)");
      }
    } catch (...) {
      zipClose(z, nullptr);
      throw;
    }
    if (zipClose(z, nullptr) != ZIP_OK) throw std::runtime_error("closing " + file.string() + " failed (disk full?)");
  });
}

void writeJoinedNpy(const fs::path& file, const NpyPieces& a) {
  writeAtomically(file, [&](const fs::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    try {
      streamArray(a, [&](const void* d, size_t n) {
        if (std::fwrite(d, 1, n, f) != n) throw std::runtime_error("writing " + file.string() + " failed (disk full?)");
      });
    } catch (...) {
      std::fclose(f);
      throw;
    }
    if (std::fflush(f) != 0 || std::fclose(f) != 0) throw std::runtime_error("closing " + file.string() + " failed (disk full?)");
  });
}

}  // namespace binsynth
