#include "dataset/encode.h"

#include <algorithm>
#include <cmath>

#include "image/image_io.h"

namespace binsynth {

uint16_t encodeDepthValue(double zMm, double depthScale) {
  return static_cast<uint16_t>(std::clamp(std::round(zMm / depthScale), 0.0, 65535.0));
}

ImageU16 encodeDepth16(const GroundTruth& gt, double depthScale) {
  ImageU16 img(gt.width, gt.height, 1, 0);
  for (size_t p = 0; p < gt.depth.size(); ++p) img.pixels[p] = encodeDepthValue(gt.depth[p], depthScale);
  return img;
}

ImageU16 encodeDepth16(const ImageF& depthMm, double depthScale) {
  ImageU16 img(depthMm.width, depthMm.height, 1, 0);
  for (size_t p = 0; p < depthMm.pixels.size(); ++p) img.pixels[p] = encodeDepthValue(depthMm.pixels[p], depthScale);
  return img;
}

ImageF depthImage(const GroundTruth& gt) {
  ImageF img(gt.width, gt.height, 1);
  img.pixels.assign(gt.depth.begin(), gt.depth.end());
  return img;
}

ImageF normalImage(const GroundTruth& gt) {
  ImageF img(gt.width, gt.height, 3, 0.0f);
  for (size_t p = 0; p < gt.normal.size(); ++p)
    for (int c = 0; c < 3; ++c) img.pixels[3 * p + c] = gt.normal[p][c];
  return img;
}

ImageU8 normalPreview(const GroundTruth& gt) {
  ImageU8 img(gt.width, gt.height, 3, 0);
  for (size_t p = 0; p < gt.normal.size(); ++p) {
    if (gt.instance[p] < 0) continue;
    for (int c = 0; c < 3; ++c) img.pixels[3 * p + c] = static_cast<uint8_t>(std::lround(127.5f * (gt.normal[p][c] + 1.0f)));
  }
  return img;
}

ImageU16 instanceIdImage(const GroundTruth& gt) {
  ImageU16 img(gt.width, gt.height, 1, 0);
  for (size_t p = 0; p < gt.instance.size(); ++p) img.pixels[p] = static_cast<uint16_t>(gt.instance[p] + 1);
  return img;
}

ImageU8 toSrgb8(const ImageF& linear) {
  ImageU8 img(linear.width, linear.height, linear.channels);
  for (size_t i = 0; i < linear.pixels.size(); ++i) img.pixels[i] = linearToSrgb8(linear.pixels[i]);
  return img;
}

ImageF luminance(const ImageF& rgb) {
  ImageF y(rgb.width, rgb.height, 1);
  const int c = rgb.channels;
  for (size_t p = 0; p < y.pixels.size(); ++p) {
    const float* v = &rgb.pixels[p * c];
    y.pixels[p] = c >= 3 ? 0.2126f * v[0] + 0.7152f * v[1] + 0.0722f * v[2] : v[0];
  }
  return y;
}

ImageU16 toSrgb16(const ImageF& linear) {
  ImageU16 img(linear.width, linear.height, linear.channels);
  for (size_t i = 0; i < linear.pixels.size(); ++i) {
    const double v = std::clamp(static_cast<double>(linear.pixels[i]), 0.0, 1.0);  // NaN -> 0 below
    const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    img.pixels[i] = std::isfinite(s) ? static_cast<uint16_t>(std::lround(65535 * std::clamp(s, 0.0, 1.0))) : 0;
  }
  return img;
}

}  // namespace binsynth
