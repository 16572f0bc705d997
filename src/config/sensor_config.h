#pragma once
// YAML -> sensor model (docs/sensors.md):
//   sensor: azure_kinect_nfov                 a preset: ideal, azure_kinect_nfov, azure_kinect_wfov, realsense_d435
//   sensor: {preset: realsense_d435, depth: {lateral_sigma_px: 1.0}, rgb: {enabled: false}}
#include <nlohmann/json.hpp>

#include "config/yaml_node.h"
#include "sensor/sensor_model.h"

namespace binsynth {

SensorModel parseSensor(const YamlNode& node);
// Every parameter of the model, for the job record.
nlohmann::json sensorRecord(const SensorModel& s);

}  // namespace binsynth
