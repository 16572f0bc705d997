#pragma once
// Backgrounds of the naive detector set: random crops of a user's photographs (the reference
// study used Pascal VOC) or, without a folder, procedural textures.
#include <filesystem>
#include <string>
#include <vector>

#include "core/rng.h"
#include "image/image.h"

namespace binsynth {

class BackgroundSource {
 public:
  // folder: the images in it (jpg, jpeg, png, bmp, tif, tiff, exr; sorted by name), or empty for
  // procedural textures. Throws InputError when the folder holds no image.
  BackgroundSource(std::filesystem::path folder, double minScale);
  // A W x H 8-bit RGB background. Photographs: a random file, a square-pixel crop of W:H aspect
  // whose side is U(minScale, 1) of the largest that fits, at a random place, resized bilinearly.
  // Procedural: a random pattern tiled at a random scale.
  ImageU8 draw(Rng& rng, int width, int height) const;
  size_t files() const { return files_.size(); }

 private:
  std::vector<std::filesystem::path> files_;
  double minScale_;
};

}  // namespace binsynth
