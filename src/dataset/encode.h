#pragma once
// Ground-truth buffers -> image buffers in the file conventions binsynth writes.
#include "image/image.h"
#include "render/ground_truth.h"

namespace binsynth {

// 16-bit depth: value = round(z_mm / depthScale), clamped to 65535, 0 = no surface.
uint16_t encodeDepthValue(double zMm, double depthScale);
ImageU16 encodeDepth16(const GroundTruth& gt, double depthScale);
ImageU16 encodeDepth16(const ImageF& depthMm, double depthScale);  // a sensor's depth (0 = no return)
ImageF depthImage(const GroundTruth& gt);        // float z in mm, 1 channel
ImageF normalImage(const GroundTruth& gt);       // camera-space unit normals, 3 channels
ImageU8 normalPreview(const GroundTruth& gt);    // (n + 1) / 2 as 8-bit RGB, black background
// Visible instance index + 1 per pixel (0 = background), 16-bit.
ImageU16 instanceIdImage(const GroundTruth& gt);
// Linear RGB float -> sRGB 8-bit.
ImageU8 toSrgb8(const ImageF& linear);
// A mono sensor's linear response from linear RGB: the Rec. 709 luminance
// Y = 0.2126 R + 0.7152 G + 0.0722 B, one channel (docs/rigs.md).
ImageF luminance(const ImageF& linearRgb);
// One linear channel -> the sRGB curve at 16 bits: round(65535 srgb(clamp(v, 0, 1))).
ImageU16 toSrgb16(const ImageF& linear);

}  // namespace binsynth
