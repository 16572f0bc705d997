#include "config/render_config.h"

#include <fmt/format.h>

namespace binsynth {

static int boundedInt(const YamlNode& n, int lo, int hi) { return static_cast<int>(n.asIntIn(lo, hi)); }

// denoise: true | false | {passes, color_sigma, color_sigma_samples, color_sigma_samples_per_spp, normal_power, depth_sigma,
//                          albedo_sigma, edge_samples, pool_share, albedo_edge, first_order_passes, first_order_max_inflation}
static DenoiseSettings parseDenoise(const YamlNode& node) {
  DenoiseSettings d;
  if (!node.isMap()) {
    d.enabled = node.asBool();
    return d;
  }
  node.allowOnly({"passes", "color_sigma", "color_sigma_samples", "color_sigma_samples_per_spp", "normal_power", "depth_sigma", "albedo_sigma", "edge_samples", "pool_share",
                  "albedo_edge", "first_order_passes", "first_order_max_inflation"},
                 " for render.denoise");
  d.enabled = true;
  if (auto v = node.optional("passes")) d.passes = boundedInt(*v, 1, 10);
  if (auto v = node.optional("edge_samples")) d.edgeSamples = boundedInt(*v, 1, 64);
  auto positive = [](const YamlNode& v, double hi) {
    const double x = v.asDouble();
    if (!(x > 0 && x <= hi)) v.fail("must be in (0, " + std::to_string(int(hi)) + "]");
    return x;
  };
  if (auto v = node.optional("color_sigma")) d.colorSigma = positive(*v, 1000);
  if (auto v = node.optional("color_sigma_samples")) d.colorSigmaSamples = v->asDoubleIn(0, 1e6);
  if (auto v = node.optional("color_sigma_samples_per_spp")) d.colorSigmaSamplesPerSpp = v->asDoubleIn(0, 1e3);
  if (auto v = node.optional("normal_power")) d.normalPower = positive(*v, 1024);
  if (auto v = node.optional("depth_sigma")) d.depthSigma = positive(*v, 1000);
  if (auto v = node.optional("albedo_sigma")) d.albedoSigma = positive(*v, 100);
  if (auto v = node.optional("pool_share")) d.poolShare = v->asDoubleIn(0, 1);
  if (auto v = node.optional("albedo_edge")) d.albedoEdge = v->asDoubleIn(0, 2);
  if (auto v = node.optional("first_order_passes")) d.firstOrderPasses = boundedInt(*v, 0, 10);
  if (auto v = node.optional("first_order_max_inflation")) d.firstOrderMaxInflation = v->asDoubleIn(1, 1e6);
  return d;
}

PathTracerSettings parseRenderSettings(const YamlNode& node, PathTracerSettings s) {
  node.allowOnly({"spp", "max_bounces", "diffuse_bounces", "glossy_bounces", "roulette_depth", "filter", "filter_width", "exposure",
                  "noise_threshold", "adaptive_min_samples", "denoise", "aperture_mm", "focus_distance_mm"},
                 " for render");
  if (auto v = node.optional("spp")) s.spp = boundedInt(*v, 1, 1 << 20);
  if (auto v = node.optional("max_bounces")) s.maxBounces = boundedInt(*v, 0, 1024);
  if (auto v = node.optional("diffuse_bounces")) s.maxDiffuseBounces = boundedInt(*v, 0, 1024);
  if (auto v = node.optional("glossy_bounces")) s.maxGlossyBounces = boundedInt(*v, 0, 1024);
  if (auto v = node.optional("roulette_depth")) s.rouletteDepth = boundedInt(*v, 1, 1024);
  if (auto v = node.optional("filter")) {
    const std::string f = v->asString();
    if (f == "box") s.filter = PixelFilter::Box;
    else if (f == "gaussian") s.filter = PixelFilter::Gaussian;
    else if (f == "blackman_harris") s.filter = PixelFilter::BlackmanHarris;
    else v->fail("unknown filter '" + f + "' (blackman_harris, gaussian, box)");
  }
  if (auto v = node.optional("filter_width")) {
    s.filterWidth = v->asDouble();
    if (!(s.filterWidth > 0 && s.filterWidth <= 8)) v->fail("filter_width must be in (0, 8] pixels");
  }
  if (auto v = node.optional("exposure")) s.exposure = v->asDoubleIn(-30, 30);
  if (auto v = node.optional("noise_threshold")) {
    s.noiseThreshold = v->asDouble();
    if (!(s.noiseThreshold >= 0 && s.noiseThreshold < 10)) v->fail("noise_threshold must be in [0, 10) (0 = off; Cycles' default 0.01)");
  }
  if (auto v = node.optional("adaptive_min_samples")) s.adaptiveMinSamples = boundedInt(*v, 0, 1 << 20);
  if (auto v = node.optional("denoise")) s.denoise = parseDenoise(*v);
  if (auto v = node.optional("aperture_mm")) {
    s.apertureMm = v->asDouble();
    if (!(s.apertureMm >= 0 && s.apertureMm <= 200)) v->fail("aperture_mm must be in [0, 200] (0 = pinhole)");
  }
  if (auto v = node.optional("focus_distance_mm")) {
    s.focusDistanceMm = v->asDouble();
    if (!(s.focusDistanceMm > 0 && s.focusDistanceMm <= 1e6)) v->fail("focus_distance_mm must be in (0, 1e6]");
  }
  if (s.apertureMm > 0 && !(s.focusDistanceMm > 0)) node["aperture_mm"].fail("aperture_mm needs focus_distance_mm (the depth in focus)");
  return s;
}

std::string renderSummary(const PathTracerSettings& s) {
  std::string t = std::to_string(s.spp) + " spp";
  if (s.denoise.enabled && s.denoise.edgeSamples > 1)
    t += " (instance edges" + std::string(s.denoise.albedoEdge > 0 ? ", texture edges" : "") + std::string(s.denoise.poolShare > 0 ? " and thin rims" : "") + " x" + std::to_string(s.denoise.edgeSamples) + ")";
  if (s.noiseThreshold > 0) t += ", adaptive to noise " + fmt::format("{:g}", s.noiseThreshold);
  t += s.denoise.enabled ? ", denoiser on" : ", denoiser off";
  return t + ", " + std::to_string(s.maxBounces) + " bounces";
}

nlohmann::json renderRecord(const PathTracerSettings& s) {
  nlohmann::json d = {{"enabled", s.denoise.enabled}};
  if (s.denoise.enabled)
    d.update({{"method", "a-trous, albedo-demodulated, guided by normal, depth, albedo, instance id and sample variance; plane fits in the first passes"},
              {"passes", s.denoise.passes}, {"color_sigma", s.denoise.colorSigma},
              {"color_sigma_samples", s.denoise.colorSigmaSamples}, {"normal_power", s.denoise.normalPower},
              {"depth_sigma", s.denoise.depthSigma}, {"albedo_sigma", s.denoise.albedoSigma}, {"edge_samples", s.denoise.edgeSamples},
              {"pool_share", s.denoise.poolShare}, {"albedo_edge", s.denoise.albedoEdge}, {"first_order_passes", s.denoise.firstOrderPasses},
              {"first_order_max_inflation", s.denoise.firstOrderMaxInflation}});
  // Recorded where it raises the colour sigma's sample count (above 8 spp by default); records of
  // lower spp (the presets' 3) leave it out.
  if (s.denoise.enabled && colorSigmaSampleCount(s.denoise, s.spp) > s.denoise.colorSigmaSamples)
    d["color_sigma_samples_per_spp"] = s.denoise.colorSigmaSamplesPerSpp;
  nlohmann::json r = {{"spp", s.spp}, {"max_bounces", s.maxBounces}, {"diffuse_bounces", s.maxDiffuseBounces}, {"glossy_bounces", s.maxGlossyBounces},
                      {"roulette_depth", s.rouletteDepth}, {"filter", pixelFilterName(s.filter)}, {"filter_width", s.filterWidth},
                      {"exposure", s.exposure}, {"noise_threshold", s.noiseThreshold}, {"adaptive_min_samples", s.adaptiveMinSamples},
                      {"denoise", d}};
  // Pinhole records keep their old bytes (and jobs their config hashes).
  if (s.apertureMm > 0) r.update({{"aperture_mm", s.apertureMm}, {"focus_distance_mm", s.focusDistanceMm}});
  return r;
}

}  // namespace binsynth
