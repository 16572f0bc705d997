#include "render/render_rgb.h"

#include <chrono>

namespace binsynth {

ImageF renderRgb(const EmbreeScene& es, const LightSet& lights, const TextureCache& textures, const PathTracerSettings& settings,
                 const GroundTruth& gt, PathTracerStats* stats) {
  if (!settings.denoise.enabled) return renderPathTraced(es, lights, textures, settings, stats);
  const auto t0 = std::chrono::steady_clock::now();
  // The ids of the pixels the tracer renders (a window is a crop of the full ground truth).
  const int w = settings.windowW > 0 ? settings.windowW : gt.width, h = settings.windowW > 0 ? settings.windowH : gt.height;
  const int x0 = settings.windowW > 0 ? settings.windowX0 : 0, y0 = settings.windowW > 0 ? settings.windowY0 : 0;
  PixelFeatures features;
  std::vector<int32_t>& ids = features.layerIds;
  ids.assign(size_t(w) * h, -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (x0 + x < gt.width && y0 + y < gt.height) ids[size_t(y) * w + x] = gt.instance[gt.index(x0 + x, y0 + y)];
  const ImageF noisy = renderPathTraced(es, lights, textures, settings, stats, &features);
  ImageF out = denoiseImage(noisy, features, ids, settings.denoise);
  if (stats) stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace binsynth
