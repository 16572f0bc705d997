#include "dataset/gt_info.h"

#include <algorithm>
#include <limits>

namespace binsynth {

namespace {
struct BoxAccumulator {
  int xmin = std::numeric_limits<int>::max(), ymin = std::numeric_limits<int>::max();
  int xmax = std::numeric_limits<int>::min(), ymax = std::numeric_limits<int>::min();
  void add(int x, int y) {
    xmin = std::min(xmin, x);
    ymin = std::min(ymin, y);
    xmax = std::max(xmax, x);
    ymax = std::max(ymax, y);
  }
  BopBox box() const {
    if (xmin > xmax) return {};
    return {xmin, ymin, xmax - xmin, ymax - ymin};
  }
};
}  // namespace

// Amodal counts and box of one instance (its own rectangle only).
static void amodalStats(const GroundTruth& gt, int instance, InstanceGtInfo& info, BoxAccumulator& all) {
  const AmodalMask& m = gt.amodal.at(instance);
  for (int ly = 0; ly < m.h; ++ly)
    for (int lx = 0; lx < m.w; ++lx) {
      if (!m.covered[static_cast<size_t>(ly) * m.w + lx]) continue;
      const int x = m.x0 + lx, y = m.y0 + ly;
      all.add(x, y);
      ++info.pxCountAll;
      if (x >= 0 && y >= 0 && x < gt.width && y < gt.height && gt.depth[gt.index(x, y)] > 0) ++info.pxCountValid;
    }
}

static void finish(InstanceGtInfo& info, const BoxAccumulator& all, const BoxAccumulator& visib) {
  if (info.pxCountVisib > 0) {
    info.bboxObj = all.box();
    info.bboxVisib = visib.box();
  }
  info.visibFract = info.pxCountAll > 0 ? static_cast<double>(info.pxCountVisib) / static_cast<double>(info.pxCountAll) : 0.0;
}

std::vector<InstanceGtInfo> computeAllGtInfo(const GroundTruth& gt, const std::vector<VisibleMask>& visible) {
  const size_t n = gt.amodal.size();
  std::vector<InstanceGtInfo> infos(n);
  for (size_t i = 0; i < n; ++i) {
    BoxAccumulator all, visib;
    if (i < visible.size()) {
      const VisibleMask& m = visible[i];
      for (int ly = 0; ly < m.h; ++ly)
        for (int lx = 0; lx < m.w; ++lx)
          if (m.covered[static_cast<size_t>(ly) * m.w + lx]) visib.add(m.x0 + lx, m.y0 + ly);
      infos[i].pxCountVisib = m.count;
    }
    amodalStats(gt, static_cast<int>(i), infos[i], all);
    finish(infos[i], all, visib);
  }
  return infos;
}

std::vector<InstanceGtInfo> computeAllGtInfo(const GroundTruth& gt) { return computeAllGtInfo(gt, exactVisibleMasks(gt)); }

InstanceGtInfo computeGtInfo(const GroundTruth& gt, int instance) {
  InstanceGtInfo info;
  BoxAccumulator all, visib;
  amodalStats(gt, instance, info, all);
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x)
      if (gt.instance[gt.index(x, y)] == instance) {
        visib.add(x, y);
        ++info.pxCountVisib;
      }
  finish(info, all, visib);
  return info;
}

ImageU8 amodalMaskImage(const GroundTruth& gt, int instance) {
  ImageU8 img(gt.width, gt.height, 1, 0);
  const AmodalMask& m = gt.amodal.at(instance);
  const int ys = std::max(0, m.y0), ye = std::min(gt.height, m.y0 + m.h);
  const int xs = std::max(0, m.x0), xe = std::min(gt.width, m.x0 + m.w);
  for (int y = ys; y < ye; ++y)
    for (int x = xs; x < xe; ++x)
      if (m.covered[static_cast<size_t>(y - m.y0) * m.w + (x - m.x0)]) img.at(x, y) = 255;
  return img;
}

ImageU8 visibleMaskImage(const VisibleMask& m, int width, int height) {
  ImageU8 img(width, height, 1, 0);
  for (int ly = 0; ly < m.h; ++ly)
    for (int lx = 0; lx < m.w; ++lx)
      if (m.covered[static_cast<size_t>(ly) * m.w + lx]) img.at(m.x0 + lx, m.y0 + ly) = 255;
  return img;
}

ImageU8 visibleMaskImage(const GroundTruth& gt, int instance) {
  ImageU8 img(gt.width, gt.height, 1, 0);
  for (size_t p = 0; p < gt.instance.size(); ++p)
    if (gt.instance[p] == instance) img.pixels[p] = 255;
  return img;
}

}  // namespace binsynth
