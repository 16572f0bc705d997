#include "dataset/bop_scene_writer.h"

#include <algorithm>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "core/atomic_file.h"
#include "dataset/camera_json.h"
#include "dataset/coco_rle.h"
#include "dataset/encode.h"
#include "dataset/gt_info.h"
#include "dataset/view_labels.h"
#include "image/image_io.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;


BopSceneWriter::BopSceneWriter(fs::path dir, int sceneIndex, const BopWriteOptions& options)
    : dir_(std::move(dir)), sceneIndex_(sceneIndex), opts_(options) {
  const BopLayout& L = opts_.layout;
  if (opts_.writeRgb) ensureDirectory(dir_ / L.folder("rgb"));
  if (opts_.writeGray) ensureDirectory(dir_ / L.folder("gray"));
  if (opts_.writeDepth) ensureDirectory(dir_ / L.folder("depth"));
  for (const char* sub : {"mask", "mask_visib"}) ensureDirectory(dir_ / L.folder(sub));
  if (opts_.cleanDepthFolder && opts_.writeDepth) ensureDirectory(dir_ / L.folder("depth_gt"));
  camera_ = json::object();
  gt_ = json::object();
  gtInfo_ = json::object();
  coco_ = {{"info", {{"description", opts_.datasetName + " scene " + std::to_string(sceneIndex_)}, {"generator", "binsynth"}}},
           {"licenses", json::array()}, {"categories", json::array()}, {"images", json::array()}, {"annotations", json::array()}};
  for (const auto& [id, name] : opts_.categories) coco_["categories"].push_back({{"id", id}, {"name", name}, {"supercategory", opts_.datasetName}});
}

bool BopSceneWriter::complete(const fs::path& dir) { return BopLayout{}.complete(dir); }

void BopSceneWriter::addFrame(const SensorFrame& f) {
  ViewImages im;
  if (opts_.writeRgb) im.rgb = &f.rgb;
  if (opts_.writeGray) {
    if (f.gray16.pixels.empty()) im.gray = &f.gray;
    else im.gray16 = &f.gray16;
  }
  if (opts_.writeDepth) im.depthMm = &f.depth;
  addView(f.view, f.camera, f.gt, f.labels, im);
  if (!f.pick.is_null()) {
    if (pick_.is_null()) pick_ = json::object();
    pick_[std::to_string(f.view)] = f.pick;
  }
}

void BopSceneWriter::addView(int imId, const Scene& scene, const GroundTruth& gt, const ImageF& linearRgb) {
  addView(imId, scene, gt, toSrgb8(linearRgb));
}

void BopSceneWriter::addView(int imId, const Scene& scene, const GroundTruth& gt, const ImageU8& srgb, const ImageF* depthMm) {
  addView(imId, scene, scene.camera, gt, srgb, depthMm);
}

void BopSceneWriter::addView(int imId, const Scene& scene, const PinholeCamera& camera, const GroundTruth& gt, const ImageU8& srgb,
                             const ImageF* depthMm) {
  addView(imId, scene, camera, gt, deriveLabels(scene, camera, gt, opts_.depthScale, opts_.visibility), srgb, depthMm);
}

void BopSceneWriter::addView(int imId, const Scene&, const PinholeCamera& camera, const GroundTruth& gt, const ViewLabels& labels,
                             const ImageU8& srgb, const ImageF* depthMm) {
  ViewImages im;
  im.rgb = &srgb;
  im.depthMm = depthMm;
  addView(imId, camera, gt, labels, im);
}

void BopSceneWriter::addView(int imId, const PinholeCamera& camera, const GroundTruth& gt, const ViewLabels& labels, const ViewImages& images) {
  const PinholeIntrinsics& K = camera.intrinsics;
  const BopLayout& L = opts_.layout;
  const std::string im = fmt::format("{:06d}", imId);
  // Depth past 65535 units would be written as 65535: refuse the view instead (the scene stays
  // incomplete) rather than write a saturated depth that looks complete.
  const float deepest = gt.depth.empty() ? 0.0f : *std::max_element(gt.depth.begin(), gt.depth.end());
  if (opts_.writeDepth && deepest / opts_.depthScale > 65535.0)
    throw std::runtime_error(fmt::format("{}: view {}{}: surfaces up to {:.0f} mm saturate the 16-bit depth at depth_scale {} ({:.0f} mm); set "
                                         "{} to at least {:.2f}",
                                         dir_.string(), imId, L.label(), deepest, opts_.depthScale, 65535 * opts_.depthScale,
                                         L.sensor.empty() ? "output.depth_scale" : "the sensor's depth_scale", deepest / 65535.0));
  const bool rgb = opts_.writeRgb && images.rgb, gray = opts_.writeGray && (images.gray || images.gray16);
  const std::string rgbExt = opts_.rgbFormat == "jpg" ? "jpg" : "png", grayExt = opts_.grayFormat, depthExt = opts_.depthFormat;
  auto write16 = [&](const fs::path& f, const ImageU16& img) {
    if (depthExt == "tif") writeTiff16(f, img);
    else writePng16(f, img);
  };
  // The image files are compressed side by side (each is one thread's zlib stream).
  tbb::parallel_invoke(
      [&] {
        if (!rgb) return;
        const fs::path f = dir_ / L.folder("rgb") / (im + "." + rgbExt);
        if (rgbExt == "jpg") writeJpeg(f, *images.rgb, opts_.jpegQuality);
        else writePng(f, *images.rgb);
      },
      [&] {
        if (!gray) return;
        const fs::path f = dir_ / L.folder("gray") / (im + "." + grayExt);
        if (images.gray16) grayExt == "tif" ? writeTiff16(f, *images.gray16) : writePng16(f, *images.gray16);
        else grayExt == "tif" ? writeTiff(f, *images.gray) : writePng(f, *images.gray);
      },
      [&] {
        if (!opts_.writeDepth) return;
        const fs::path f = dir_ / L.folder("depth") / (im + "." + depthExt);
        write16(f, images.depthMm ? encodeDepth16(*images.depthMm, opts_.depthScale) : encodeDepth16(gt, opts_.depthScale));
      },
      [&] {
        if (opts_.cleanDepthFolder && opts_.writeDepth) write16(dir_ / L.folder("depth_gt") / (im + "." + depthExt), encodeDepth16(gt, opts_.depthScale));
      });
  // COCO's image: the colour image, else the grey one, else the depth.
  const std::string cocoImage = rgb ? L.folder("rgb") + "/" + im + "." + rgbExt
                                : gray ? L.folder("gray") + "/" + im + "." + grayExt
                                       : L.folder("depth") + "/" + im + "." + depthExt;

  const Rigid3d camFromWorld = camera.camFromWorld();
  json& cam = camera_[std::to_string(imId)];
  cam = {{"cam_K", rowMajorJson(K.K())}, {"depth_scale", opts_.depthScale}, {"cam_R_w2c", rowMajorJson(camFromWorld.linear())},
         {"cam_t_w2c", vec3Json(camFromWorld.translation())}};
  addDistortionJson(K, cam);
  coco_["images"].push_back({{"id", imId}, {"file_name", cocoImage}, {"width", K.width}, {"height", K.height},
                             {"date_captured", ""}, {"license", 1}, {"coco_url", ""}, {"flickr_url", ""}});
  const std::vector<InstanceLabel>& annotated = labels.annotated;
  for (const InstanceLabel& l : annotated) {
    bool known = false;
    for (const json& c : coco_["categories"]) known |= c["id"].get<int>() == l.objId;
    if (!known) coco_["categories"].push_back({{"id", l.objId}, {"name", std::to_string(l.objId)}, {"supercategory", opts_.datasetName}});
  }
  // Mask files and RLE strings per instance in parallel (300 parts = 600 PNGs per image); the
  // JSON entries are then assembled in gt order, so the bytes do not depend on the threads.
  std::vector<std::vector<uint32_t>> rle(annotated.size());
  tbb::parallel_for(size_t(0), annotated.size(), [&](size_t g) {
    const int inst = annotated[g].instance;
    const ImageU8 visib = visibleMaskImage(labels.visible[inst], gt.width, gt.height);
    const std::string mname = fmt::format("{}_{:06d}.png", im, g);
    writeMaskPng(dir_ / L.folder("mask") / mname, amodalMaskImage(gt, inst));
    writeMaskPng(dir_ / L.folder("mask_visib") / mname, visib);
    if (annotated[g].info.pxCountVisib > 0) rle[g] = encodeRle(visib);
  });
  json gtList = json::array(), infoList = json::array();
  for (size_t g = 0; g < annotated.size(); ++g) {
    const InstanceLabel& l = annotated[g];
    gtList.push_back({{"obj_id", l.objId}, {"cam_R_m2c", rowMajorJson(l.camFromModel.linear())}, {"cam_t_m2c", vec3Json(l.camFromModel.translation())}});
    const InstanceGtInfo& info = l.info;
    infoList.push_back({{"bbox_obj", info.bboxObj.array()}, {"bbox_visib", info.bboxVisib.array()}, {"px_count_all", info.pxCountAll},
                        {"px_count_valid", info.pxCountValid}, {"px_count_visib", info.pxCountVisib}, {"visib_fract", info.visibFract}});
    if (info.pxCountVisib > 0) {
      coco_["annotations"].push_back({{"id", nextAnnotationId_++}, {"image_id", imId}, {"category_id", l.objId}, {"iscrowd", 0},
                                      {"area", info.pxCountVisib}, {"bbox", l.cocoBox},
                                      {"segmentation", {{"counts", rle[g]}, {"size", {K.height, K.width}}}},
                                      {"width", K.width}, {"height", K.height}, {"ignore", info.visibFract < 0.1}});
    }
  }
  gt_[std::to_string(imId)] = gtList;
  gtInfo_[std::to_string(imId)] = infoList;
}

void BopSceneWriter::addSceneFile(const std::string& name, json content) { extraFiles_.emplace_back(name, std::move(content)); }

void BopSceneWriter::writeAnnotations() {
  const BopLayout& L = opts_.layout;
  for (const auto& [name, content] : extraFiles_) writeTextFileAtomically(dir_ / name, content.dump(2) + "\n");
  writeTextFileAtomically(dir_ / L.sceneFile("scene_camera"), camera_.dump(2) + "\n");
  writeTextFileAtomically(dir_ / L.sceneFile("scene_gt"), gt_.dump(2) + "\n");
  writeTextFileAtomically(dir_ / L.sceneFile("scene_gt_info"), gtInfo_.dump(2) + "\n");
  if (!pick_.is_null()) writeTextFileAtomically(dir_ / L.sceneFile("scene_pick"), pick_.dump() + "\n");
}

void BopSceneWriter::writeCompletionMarker() {
  writeTextFileAtomically(dir_ / opts_.layout.sceneFile("scene_gt_coco"), coco_.dump() + "\n");  // last: marks the scene complete
}

}  // namespace binsynth
