#include "render/preview_shading.h"

#include <cmath>

namespace binsynth {

ImageF shadePreview(const Scene& scene, const GroundTruth& gt, float ambient) {
  ImageF img(gt.width, gt.height, 3, 0.0f);
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const size_t p = gt.index(x, y);
      const int inst = gt.instance[p];
      if (inst < 0) continue;
      const Material& m = scene.materials[scene.instances[inst].partMaterials[gt.part[p]]];
      const Vec3f v = -k.camRayThrough(x, y).cast<float>().normalized();
      const float shade = ambient + (1.0f - ambient) * std::abs(gt.normal[p].dot(v));
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = m.baseColor[c] * shade;
    }
  return img;
}

}  // namespace binsynth
