#include "image/image_io.h"

#include <fmt/format.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <cstring>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"

namespace binsynth {
namespace fs = std::filesystem;
using namespace OIIO;

// Every byte, or an error naming the file.
static void writeBytes(const fs::path& tmp, const fs::path& file, const std::vector<unsigned char>& bytes) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + file.string() + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error("writing " + file.string() + " failed (disk full?): " + std::strerror(n < 0 ? err : ENOSPC));
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) throw std::runtime_error("closing " + file.string() + " failed (disk full?): " + std::strerror(errno));
}

template <class T>
static void writeWith(const fs::path& file, const char* format, const Image<T>& img, TypeDesc type,
                      const std::vector<std::pair<std::string, int>>& intAttrs, const char* compression) {
  if (img.width <= 0 || img.height <= 0) throw std::runtime_error("refusing to write an empty image to " + file.string());
  writeAtomically(file, [&](const fs::path& tmp) {
    auto out = ImageOutput::create(format);
    if (!out) throw std::runtime_error(std::string("OpenImageIO has no ") + format + " writer: " + OIIO::geterror());
    ImageSpec spec(img.width, img.height, img.channels, type);
    for (const auto& [k, v] : intAttrs) spec.attribute(k, v);
    if (compression) spec.attribute("compression", compression);
    // The same pixels must give the same bytes: OpenImageIO's EXR writer stamps the current
    // time (capDate) unless DateTime is set, so it is set to a fixed, obviously synthetic value.
    if (std::string(format) == "openexr" || std::string(format) == "tiff") spec.attribute("DateTime", "1970:01:01 00:00:00");
    // Encoded in memory, then written with checked system calls: a writer that writes through
    // stdio can lose a full disk's error at fclose and leave an empty file that looks complete.
    const bool inMemory = out->supports("ioproxy");
    OIIO::Filesystem::IOVecOutput memory;
    if (inMemory && !out->set_ioproxy(&memory)) throw std::runtime_error("cannot write " + file.string() + ": " + out->geterror());
    if (!out->open(inMemory ? file.filename().string() : tmp.string(), spec))
      throw std::runtime_error("cannot write " + file.string() + ": " + out->geterror());
    if (!out->write_image(type, img.pixels.data())) throw std::runtime_error("writing " + file.string() + " failed (disk full?): " + out->geterror());
    if (!out->close()) throw std::runtime_error("closing " + file.string() + " failed (disk full?): " + out->geterror());
    if (inMemory) writeBytes(tmp, file, memory.buffer());
  });
}

void writePng(const fs::path& file, const ImageU8& image, int compressionLevel) {
  writeWith(file, "png", image, TypeDesc::UINT8, {{"png:compressionLevel", compressionLevel}}, nullptr);
}
void writeMaskPng(const fs::path& file, const ImageU8& mask) {
  constexpr int kPngFilterNone = 0x08;  // libpng's PNG_FILTER_NONE
  writeWith(file, "png", mask, TypeDesc::UINT8, {{"png:compressionLevel", 1}, {"png:filter", kPngFilterNone}}, nullptr);
}
void writePng16(const fs::path& file, const ImageU16& image) { writeWith(file, "png", image, TypeDesc::UINT16, {{"png:compressionLevel", 6}}, nullptr); }
void writeJpeg(const fs::path& file, const ImageU8& image, int quality) {
  writeWith(file, "jpeg", image, TypeDesc::UINT8, {{"CompressionQuality", quality}}, nullptr);
}
void writeTiff(const fs::path& file, const ImageU8& image) { writeWith(file, "tiff", image, TypeDesc::UINT8, {}, "zip"); }
void writeTiff16(const fs::path& file, const ImageU16& image) { writeWith(file, "tiff", image, TypeDesc::UINT16, {}, "zip"); }
void writeExr(const fs::path& file, const ImageF& image) { writeWith(file, "openexr", image, TypeDesc::FLOAT, {}, "zip"); }

template <class T>
static Image<T> readAs(const fs::path& file, TypeDesc type, bool exactType = false) {
  auto in = ImageInput::open(file.string());
  if (!in) {
    const std::string why = OIIO::geterror();
    throw InputError(file.string() + ": cannot read image: " + why.substr(0, why.find('\n')));
  }
  const ImageSpec& spec = in->spec();
  // A header may claim any size: refuse what no real image is before allocating for it.
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || double(spec.width) * spec.height > 1.0e9 || spec.nchannels > 64)
    throw InputError(file.string() + fmt::format(": the header claims {} x {} pixels, {} channels; refused (at most 10^9 pixels)", spec.width,
                                                 spec.height, spec.nchannels));
  if (exactType && spec.format != type)
    throw InputError(file.string() + ": expected a " + std::string(type.c_str()) + " image, the file holds " + spec.format.c_str());
  Image<T> img(spec.width, spec.height, spec.nchannels);
  // A truncated JPEG decodes "successfully" with grey rows, but leaves an error behind.
  if (!in->read_image(0, 0, 0, spec.nchannels, type, img.pixels.data()) || in->has_error()) {
    const std::string why = in->geterror();
    throw InputError(file.string() + ": cannot decode image (truncated or damaged?): " + why.substr(0, why.find('\n')));
  }
  in->close();
  return img;
}

namespace {

// stderr to /dev/null while at least one decode check runs.
class QuietStderr {
 public:
  QuietStderr() {
    std::lock_guard<std::mutex> lock(mutex());
    if (count()++ == 0) {
      std::fflush(stderr);
      saved() = ::dup(STDERR_FILENO);
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) ::dup2(null, STDERR_FILENO), ::close(null);
    }
  }
  ~QuietStderr() {
    std::lock_guard<std::mutex> lock(mutex());
    if (--count() == 0 && saved() >= 0) {
      std::fflush(stderr);
      ::dup2(saved(), STDERR_FILENO);
      ::close(saved());
      saved() = -1;
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& count() {
    static int n = 0;
    return n;
  }
  static int& saved() {
    static int fd = -1;
    return fd;
  }
};

}  // namespace

std::string imageDecodeProblem(const fs::path& file) {
  QuietStderr quiet;
  try {
    readImageFloat(file);
  } catch (const std::exception& e) {
    std::string s = e.what();
    return s.substr(0, s.find('\n'));
  }
  return {};
}

std::string imageHeaderProblem(const fs::path& file) {
  auto in = ImageInput::open(file.string());
  if (!in) {
    const std::string why = OIIO::geterror();
    return "cannot read image: " + why.substr(0, why.find('\n'));
  }
  if (in->spec().width <= 0 || in->spec().height <= 0) return "empty image";
  if (double(in->spec().width) * in->spec().height > 1.0e9) return fmt::format("the header claims {} x {} pixels (at most 10^9)", in->spec().width, in->spec().height);
  return {};
}

ImageF readImageFloat(const fs::path& file) { return readAs<float>(file, TypeDesc::FLOAT); }
ImageU8 readImageU8(const fs::path& file) { return readAs<uint8_t>(file, TypeDesc::UINT8, true); }
ImageU16 readImageU16(const fs::path& file) { return readAs<uint16_t>(file, TypeDesc::UINT16, true); }

uint8_t linearToSrgb8(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(s * 255.0f));
}

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

}  // namespace binsynth
