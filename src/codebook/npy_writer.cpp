#include "codebook/npy_writer.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/atomic_file.h"

namespace binsynth {

std::string npyHeader(const std::string& descr, const std::vector<size_t>& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) dict += std::to_string(shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  dict += "), }";
  // magic (6) + version (2) + header length (2) + dict + padding + '\n', a multiple of 64.
  const size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string h = "\x93NUMPY";
  h += '\x01';
  h += '\x00';
  const uint16_t len = static_cast<uint16_t>(dict.size());
  h += static_cast<char>(len & 0xff);
  h += static_cast<char>(len >> 8);
  return h + dict;
}

NpyWriter::NpyWriter(const std::filesystem::path& file, const std::string& descr, std::vector<size_t> shape, size_t itemSize)
    : file_(file), tmp_(partialPathFor(file)) {
  expected_ = itemSize;
  for (size_t d : shape) expected_ *= d;
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot write " + tmp_.string() + ": " + std::strerror(errno));
  const std::string h = npyHeader(descr, shape);
  if (std::fwrite(h.data(), 1, h.size(), f_) != h.size()) throw std::runtime_error("writing " + file.string() + " failed (disk full?)");
}

NpyWriter::~NpyWriter() {
  if (f_) {
    std::fclose(f_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);  // not closed explicitly: incomplete, never renamed
  }
}

void NpyWriter::append(const void* data, size_t bytes) {
  if (written_ + bytes > expected_) throw std::logic_error("npy: more data than the declared shape for " + file_.string());
  if (std::fwrite(data, 1, bytes, f_) != bytes) throw std::runtime_error("writing " + file_.string() + " failed (disk full?): " + std::strerror(errno));
  written_ += bytes;
}

void NpyWriter::close() {
  if (written_ != expected_) throw std::logic_error("npy: " + file_.string() + " has " + std::to_string(written_) + " of " + std::to_string(expected_) + " bytes");
  if (std::fflush(f_) != 0 || std::fclose(f_) != 0) {
    f_ = nullptr;
    throw std::runtime_error("closing " + file_.string() + " failed (disk full?)");
  }
  f_ = nullptr;
  std::error_code ec;
  std::filesystem::rename(tmp_, file_, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp_.string() + ": " + ec.message());
}

}  // namespace binsynth
