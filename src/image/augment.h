#pragma once
// Photometric image augmentations of detector training images (the "naive" set, docs/naive.md),
// after imgaug's augmenters that the reference study used. Each operation is one small class
// behind ImageAugmentation; the pipeline applies them in the order given, each with its own
// probability, drawing from the image's random stream. Geometric crops are not here: the naive
// job turns them into a change of the camera intrinsics before rendering, so that masks, boxes
// and poses stay exact.
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "image/image.h"

namespace binsynth {

struct AugmentParams {
  std::string type;          // gaussian_blur, motion_blur, add, multiply, contrast, noise, coarse_dropout, invert
  double probability = 0.5;  // of applying it to an image
  double lo = 0, hi = 0;     // the operation's range (sigma, length, value, factor, alpha, ...)
  double perChannel = 0;     // probability of drawing the value per channel (add, multiply, contrast, noise)
  double size = 0.05;        // coarse_dropout: cell size as a fraction of the image's larger side
  double channelProbability = 0.2;  // invert: probability of inverting each channel
};

class ImageAugmentation {
 public:
  virtual ~ImageAugmentation() = default;
  // Changes `rgb` (8-bit, 3 channels) in place.
  virtual void apply(ImageU8& rgb, Rng& rng) const = 0;
};

// The known types, for error messages.
const std::vector<std::string>& augmentationTypes();
// Throws std::invalid_argument naming the problem for an unknown type or a range it cannot take.
std::unique_ptr<ImageAugmentation> makeAugmentation(const AugmentParams& p);

class AugmentationPipeline {
 public:
  AugmentationPipeline() = default;
  explicit AugmentationPipeline(const std::vector<AugmentParams>& ops);
  // Every operation draws its coin (and, when applied, its values) in order: the same stream
  // gives the same image whatever was applied before.
  void apply(ImageU8& rgb, Rng& rng) const;
  bool empty() const { return ops_.empty(); }

 private:
  std::vector<std::pair<double, std::shared_ptr<const ImageAugmentation>>> ops_;
};

}  // namespace binsynth
