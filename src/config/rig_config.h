#pragma once
// camera.rig: the sensors of a camera rig (docs/rigs.md). Each sensor has its own intrinsics,
// modalities (rgb, gray, depth), pose in the rig frame, sensor model and file formats; the rig's
// pose is drawn per view as a single camera's is, and every sensor sees the same settled pile.
// A config without a rig is one sensor named "" made from camera, sensor and output.
#include <string>
#include <vector>

#include "config/yaml_node.h"
#include "core/math.h"
#include "scene/camera.h"
#include "sensor/sensor_model.h"

namespace binsynth {

struct SensorSpec {
  std::string name;                     // [a-z0-9_]+, or "" for a config's single camera
  PinholeIntrinsics intrinsics;
  bool rgb = true, gray = false, depth = true;  // modalities written
  Rigid3d rigFromSensor = Rigid3d::Identity();  // the sensor's camera frame in the rig frame (mm)
  SensorModel model;                    // noise of this sensor's images (docs/sensors.md)
  std::string rgbFormat = "jpg";        // jpg | png
  std::string grayFormat = "png";       // png | tif
  int grayBits = 8;                     // 8 | 16 (the sRGB curve at either depth)
  std::string depthFormat = "png";      // png | tif (16-bit, value x depth_scale = mm)
  double depthScale = 0.1;              // mm per depth unit
  bool renders() const { return rgb || gray; }  // needs the path tracer
};

// Sensor entries of camera.rig; `defaults` gives what an entry leaves out (top-level sensor
// model, output's rgb_format and depth_scale). Fails at the offending node: a duplicate or
// malformed name, an unknown modality, a pose that is not rigid, a modality the chosen format
// cannot hold.
std::vector<SensorSpec> parseRig(const YamlNode& rig, const SensorSpec& defaults);

// "photoneo rgb+depth 2064x1544, xyz gray+depth 1440x1080": for log lines.
std::string rigSummary(const std::vector<SensorSpec>& rig);
std::string modalitiesText(const SensorSpec& s);

}  // namespace binsynth
