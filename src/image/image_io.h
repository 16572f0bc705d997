#pragma once
// Image files through OpenImageIO. Every write is atomic (hidden temporary name, then rename),
// so an interrupted run never leaves a truncated image under its final name.
#include <filesystem>
#include <string>

#include "image/image.h"

namespace binsynth {

// compressionLevel: zlib level 0-9; binary masks compress well at 1, which is ~3x faster than 6.
void writePng(const std::filesystem::path& file, const ImageU8& image, int compressionLevel = 6);
void writePng16(const std::filesystem::path& file, const ImageU16& image);
// Binary 0/255 masks: fast deflate and no row filters (their long runs compress well as they
// are; libpng's per-row filter search was most of the time of writing 300 masks per image).
void writeMaskPng(const std::filesystem::path& file, const ImageU8& mask);
void writeJpeg(const std::filesystem::path& file, const ImageU8& image, int quality = 95);
// TIFF, deflate-compressed (8 or 16-bit, any channel count; the BOP-Industrial grey and depth images).
void writeTiff(const std::filesystem::path& file, const ImageU8& image);
void writeTiff16(const std::filesystem::path& file, const ImageU16& image);
void writeExr(const std::filesystem::path& file, const ImageF& image);  // float32, zip compression

// Opens the file's header only: empty when it is a readable image, else why not.
std::string imageHeaderProblem(const std::filesystem::path& file);
// Decodes the whole file (and drops it): empty when it is a readable image, else one line of
// why not. libpng's and libjpeg's own messages to stderr are silenced meanwhile (thread-safe:
// stderr goes back when the last concurrent call returns).
std::string imageDecodeProblem(const std::filesystem::path& file);

// Reads any format OpenImageIO knows as float; 8/16-bit values are scaled to [0, 1].
ImageF readImageFloat(const std::filesystem::path& file);
// Reads raw integer values of an 8-bit (readImageU8) or 16-bit (readImageU16) file; a file of
// another bit depth is an InputError (no silent rescaling).
ImageU8 readImageU8(const std::filesystem::path& file);
ImageU16 readImageU16(const std::filesystem::path& file);

// Linear -> sRGB 8-bit (with clamping), and the inverse.
uint8_t linearToSrgb8(float v);
float srgbToLinear(float v);

}  // namespace binsynth
