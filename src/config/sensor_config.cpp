#include "config/sensor_config.h"

#include <fmt/format.h>

namespace binsynth {

namespace {

void parseDepth(const YamlNode& n, DepthSensorModel& d) {
  n.allowOnly({"enabled", "min_range_mm", "max_range_mm", "axial", "axial_angle", "disparity_sigma_px", "baseline_mm", "lateral_sigma_px",
               "flying_pixel_probability", "flying_edge_mm", "max_incidence_deg", "dark_albedo", "specular_loss", "quantum_mm", "projector_shadow"},
              " for sensor depth");
  d.enabled = n.getBool("enabled", true);
  d.minRangeMm = n.getDoubleIn("min_range_mm", d.minRangeMm, 0, 1e6);
  d.maxRangeMm = n.getDoubleIn("max_range_mm", d.maxRangeMm, 0, 1e9);
  if (d.minRangeMm > d.maxRangeMm) n["min_range_mm"].fail("min_range_mm exceeds max_range_mm");
  if (auto v = n.optional("axial")) {
    if (d.kind == DepthSensorModel::Kind::ActiveStereo) v->fail("axial [a, b, c] is for time-of-flight presets; stereo uses disparity_sigma_px");
    const auto a = v->asDoubles(3);
    if (a[0] < 0 || a[1] < 0) v->fail("axial [a, b, c]: a and b must be >= 0 (mm)");
    d.axialA = a[0], d.axialB = a[1], d.axialC = a[2];
  }
  d.axialAngle = n.getDoubleIn("axial_angle", d.axialAngle, 0, 100);
  d.disparitySigmaPx = n.getDoubleIn("disparity_sigma_px", d.disparitySigmaPx, 0, 10);
  d.baselineMm = n.getDoubleIn("baseline_mm", d.baselineMm, 0, 1000);
  if (d.kind == DepthSensorModel::Kind::ActiveStereo && !(d.baselineMm > 0)) n.fail("a stereo sensor needs baseline_mm > 0");
  d.lateralSigmaPx = n.getDoubleIn("lateral_sigma_px", d.lateralSigmaPx, 0, 20);
  d.flyingPixelProbability = n.getDoubleIn("flying_pixel_probability", d.flyingPixelProbability, 0, 1);
  d.flyingEdgeMm = n.getDoubleIn("flying_edge_mm", d.flyingEdgeMm, 0, 1e4);
  d.maxIncidenceDeg = n.getDoubleIn("max_incidence_deg", d.maxIncidenceDeg, 0, 90);
  d.darkAlbedo = n.getDoubleIn("dark_albedo", d.darkAlbedo, 0, 1);
  d.specularLoss = n.getDoubleIn("specular_loss", d.specularLoss, 0, 1);
  d.quantumMm = n.getDoubleIn("quantum_mm", d.quantumMm, 0, 1000);
  d.projectorShadow = n.getBool("projector_shadow", d.projectorShadow);
}

void parseRgb(const YamlNode& n, RgbSensorModel& c) {
  n.allowOnly({"enabled", "full_well", "read_noise", "exposure_jitter_stops", "white_balance_jitter"}, " for sensor rgb");
  c.enabled = n.getBool("enabled", true);
  c.fullWellElectrons = n.getDoubleIn("full_well", c.fullWellElectrons, 0, 1e7);
  c.readNoise = n.getDoubleIn("read_noise", c.readNoise, 0, 1);
  c.exposureJitterStops = n.getDoubleIn("exposure_jitter_stops", c.exposureJitterStops, 0, 4);
  c.whiteBalanceJitter = n.getDoubleIn("white_balance_jitter", c.whiteBalanceJitter, 0, 1);
}

SensorModel preset(const YamlNode& where, const std::string& name) {
  try {
    return sensorPreset(name);
  } catch (const std::invalid_argument&) {
    std::string known;
    for (const std::string& p : sensorPresetNames()) known += (known.empty() ? "" : ", ") + p;
    where.fail("unknown sensor preset '" + name + "' (known: " + known + ")");
  }
  return {};
}

}  // namespace

SensorModel parseSensor(const YamlNode& n) {
  if (n.isScalar()) return preset(n, n.asString());
  n.allowOnly({"preset", "depth", "rgb"}, " for sensor");
  SensorModel s = preset(n.has("preset") ? n["preset"] : n, n.getString("preset", "ideal"));
  if (auto d = n.optional("depth")) parseDepth(*d, s.depth);
  if (auto c = n.optional("rgb")) parseRgb(*c, s.rgb);
  if (n.has("depth") || n.has("rgb")) s.name += " (with overrides)";
  return s;
}

nlohmann::json sensorRecord(const SensorModel& s) {
  const DepthSensorModel& d = s.depth;
  const RgbSensorModel& c = s.rgb;
  nlohmann::json j = {{"model", s.name}};
  j["depth"] = {{"enabled", d.enabled}, {"kind", d.kind == DepthSensorModel::Kind::ActiveStereo ? "active_stereo" : "time_of_flight"},
                {"min_range_mm", d.minRangeMm}, {"max_range_mm", d.maxRangeMm}, {"axial", {d.axialA, d.axialB, d.axialC}},
                {"axial_angle", d.axialAngle}, {"disparity_sigma_px", d.disparitySigmaPx}, {"baseline_mm", d.baselineMm},
                {"lateral_sigma_px", d.lateralSigmaPx}, {"flying_pixel_probability", d.flyingPixelProbability}, {"flying_edge_mm", d.flyingEdgeMm},
                {"max_incidence_deg", d.maxIncidenceDeg}, {"dark_albedo", d.darkAlbedo}, {"specular_loss", d.specularLoss},
                {"quantum_mm", d.quantumMm}, {"projector_shadow", d.projectorShadow}};
  j["rgb"] = {{"enabled", c.enabled}, {"full_well", c.fullWellElectrons}, {"read_noise", c.readNoise},
              {"exposure_jitter_stops", c.exposureJitterStops}, {"white_balance_jitter", c.whiteBalanceJitter}};
  return j;
}

}  // namespace binsynth
