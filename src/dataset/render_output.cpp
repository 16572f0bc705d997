#include "dataset/render_output.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "dataset/camera_json.h"
#include "dataset/encode.h"
#include "dataset/gt_info.h"
#include "image/image_io.h"

namespace binsynth {
namespace fs = std::filesystem;
using nlohmann::json;


void writeRenderOutput(const fs::path& dir, const Scene& scene, const GroundTruth& gt, const ImageF& rgbLinear, double depthScale,
                       bool withAmodal, const SensorOutput& sensor) {
  ensureDirectory(dir);
  // A re-run into the same folder first retracts the completion marker.
  std::error_code ec;
  fs::remove(dir / "gt.json", ec);
  for (const char* f : {"depth_gt.exr", "depth_gt.png"}) fs::remove(dir / f, ec);
  if (sensor.writeRgb) {
    writePng(dir / "rgb.png", toSrgb8(rgbLinear));
    writeExr(dir / "rgb.exr", rgbLinear);
  }
  if (sensor.grayLinear) {
    if (sensor.grayBits == 16) writePng16(dir / "gray.png", toSrgb16(*sensor.grayLinear));
    else writePng(dir / "gray.png", toSrgb8(*sensor.grayLinear));
    writeExr(dir / "gray.exr", *sensor.grayLinear);
  }
  if (sensor.depthMm) {
    writeExr(dir / "depth.exr", *sensor.depthMm);
    writePng16(dir / "depth.png", encodeDepth16(*sensor.depthMm, depthScale));
  }
  const std::string exact = sensor.depthMm ? "depth_gt" : "depth";
  writeExr(dir / (exact + ".exr"), depthImage(gt));
  writePng16(dir / (exact + ".png"), encodeDepth16(gt, depthScale));
  writeExr(dir / "normals.exr", normalImage(gt));
  writePng(dir / "normals.png", normalPreview(gt));
  writePng16(dir / "instances.png", instanceIdImage(gt));

  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const Rigid3d camFromWorld = scene.camera.camFromWorld();
  json j;
  if (!sensor.sensorName.empty()) j["sensor_name"] = sensor.sensorName;
  j["width"] = k.width;
  j["height"] = k.height;
  j["cam_K"] = rowMajorJson(k.K());
  addDistortionJson(k, j);
  j["cam_R_w2c"] = rowMajorJson(camFromWorld.linear());
  j["cam_t_w2c"] = vec3Json(camFromWorld.translation());
  j["depth_scale"] = depthScale;
  j["depth_unit"] = "mm";
  j["visible_mask_mode"] = "exact";
  if (!sensor.record.is_null()) {
    j["sensor"] = sensor.record;
    if (sensor.depthMm) j["depth_images"] = "sensor (depth.*); the exact depth is in depth_gt.*";
  }
  j["instances"] = json::array();
  if (withAmodal) {
    ensureDirectory(dir / "mask");
    ensureDirectory(dir / "mask_visib");
  }
  const std::vector<VisibleMask> visible = withAmodal ? exactVisibleMasks(gt) : std::vector<VisibleMask>{};
  const std::vector<InstanceGtInfo> infos = withAmodal ? computeAllGtInfo(gt, visible) : std::vector<InstanceGtInfo>{};
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    const Rigid3d camFromModel = camFromWorld * inst.worldFromModel;
    json e;
    e["index"] = i;
    e["id_in_instances_png"] = i + 1;
    e["name"] = inst.name;
    e["obj_id"] = inst.objId;
    e["annotated"] = inst.annotated;
    e["cam_R_m2c"] = rowMajorJson(camFromModel.linear());
    e["cam_t_m2c"] = vec3Json(camFromModel.translation());
    if (withAmodal && inst.annotated) {
      const InstanceGtInfo& info = infos[i];
      e["bbox_obj"] = info.bboxObj.array();
      e["bbox_visib"] = info.bboxVisib.array();
      e["px_count_all"] = info.pxCountAll;
      e["px_count_valid"] = info.pxCountValid;
      e["px_count_visib"] = info.pxCountVisib;
      e["visib_fract"] = info.visibFract;
      const std::string name = fmt::format("{:06d}.png", i);
      writePng(dir / "mask" / name, amodalMaskImage(gt, static_cast<int>(i)));
      writePng(dir / "mask_visib" / name, visibleMaskImage(visible[i], gt.width, gt.height));
    }
    j["instances"].push_back(e);
  }
  writeTextFileAtomically(dir / "gt.json", j.dump(2) + "\n");
}

}  // namespace binsynth
