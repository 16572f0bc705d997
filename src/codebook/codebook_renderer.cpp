#include "codebook/codebook_renderer.h"

namespace binsynth {

namespace {

Rigid3d poseOf(const Mat3d& r, double distance) {
  Rigid3d x = Rigid3d::Identity();
  x.linear() = r;
  x.translation() = Vec3d(0, 0, distance);
  return x;
}

CodebookEntry entryFrom(const EmbreeScene& es, const std::vector<PlacedObject>& objects, const PixelHits& hits, const CodebookRenderSettings& s) {
  CodebookEntry e;
  const PixelBox box = referenceBox(hits, s.k);
  if (box.empty) {
    e.bgr.assign(static_cast<size_t>(s.cropSize) * s.cropSize * 3, 0);
    if (s.depth) e.depth.assign(static_cast<size_t>(s.cropSize) * s.cropSize, 0.0f);
    return e;
  }
  e.empty = false;
  e.box = {box.x, box.y, box.w, box.h};
  CropPixels c = renderCrop(es, objects, hits, cropWindow(box, s.padFactor), s.cropSize, s.k, referenceShading(s), s.depth);
  e.bgr = std::move(c.bgr);
  e.depth = std::move(c.depth);
  return e;
}

}  // namespace

CropShading referenceShading(const CodebookRenderSettings& s) {
  CropShading sh;
  sh.color = s.color;
  sh.light = PhongLight{s.lightCam, s.ambient, s.diffuse, s.specular};
  sh.pathTraced = s.pathTraced;
  sh.material = s.material;
  sh.pathTracer = s.pathTracer;
  return sh;
}

CodebookEntry renderCodebookEntry(const EmbreeScene& es, const Mat3d& camFromModelRot, const CodebookRenderSettings& s, int64_t* rays) {
  const std::vector<PlacedObject> objects = {{0, poseOf(camFromModelRot, s.distance)}};
  return entryFrom(es, objects, traceObjects(es, objects, s.k, rays), s);
}

CodebookEntry renderCodebookEntryNaive(const EmbreeScene& es, const Mat3d& camFromModelRot, const CodebookRenderSettings& s) {
  const std::vector<PlacedObject> objects = {{0, poseOf(camFromModelRot, s.distance)}};
  return entryFrom(es, objects, traceObjects(es, objects, s.k, nullptr, true), s);
}

}  // namespace binsynth
