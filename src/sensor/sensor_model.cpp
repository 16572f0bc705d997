#include "sensor/sensor_model.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/embree_scene.h"

namespace binsynth {

namespace {

constexpr double kPi = 3.14159265358979323846;

double gauss(Rng& rng) {  // Box-Muller, one value (per-view draws)
  const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

// Standard normal values in pairs (Marsaglia's polar method: one log and one square root per
// two values, no trigonometry), for the per-pixel draws.
class Normals {
 public:
  explicit Normals(Rng& rng) : rng_(rng) {}
  double next() {
    if (have_) {
      have_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = rng_.nextU32() * (2.0 / 4294967296.0) - 1, v = rng_.nextU32() * (2.0 / 4294967296.0) - 1, s = u * u + v * v;  // 32 bits are plenty for noise
    } while (s >= 1 || s == 0);
    const double f = std::sqrt(-2 * std::log(s) / s);
    spare_ = v * f, have_ = true;
    return u * f;
  }

 private:
  Rng& rng_;
  double spare_ = 0;
  bool have_ = false;
};

}  // namespace

const std::vector<std::string>& sensorPresetNames() {
  static const std::vector<std::string> n = {"ideal", "azure_kinect_nfov", "azure_kinect_wfov", "realsense_d435"};
  return n;
}

SensorModel sensorPreset(const std::string& name) {
  SensorModel s;
  s.name = name;
  if (name == "ideal") return s;
  if (name == "azure_kinect_nfov" || name == "azure_kinect_wfov") {
    DepthSensorModel& d = s.depth;
    d.enabled = true;
    d.kind = DepthSensorModel::Kind::TimeOfFlight;
    // Operating ranges of the Azure Kinect DK's depth modes (NFOV unbinned 0.5-3.86 m, WFOV 2x2
    // binned 0.25-2.88 m; Microsoft's hardware specification).
    d.minRangeMm = name == "azure_kinect_nfov" ? 500 : 250;
    d.maxRangeMm = name == "azure_kinect_nfov" ? 3860 : 2880;
    // binsynth's choice within the specification's random-error bound (std <= 17 mm): 1.0 mm
    // at 0.3 m, 1.3 mm at 1 m, 5.4 mm at 3 m facing the camera, +2 mm at 60 degrees.
    d.axialA = 1.0, d.axialB = 0.6, d.axialC = 0.3, d.axialAngle = 0.5;
    d.lateralSigmaPx = 0.5;
    d.flyingPixelProbability = 0.5;  // time of flight mixes the returns of both sides of an edge
    d.flyingEdgeMm = 10;
    d.maxIncidenceDeg = 80;
    d.darkAlbedo = 0.05;
    d.specularLoss = 0.3;
    d.quantumMm = 1;  // the camera writes whole millimetres
    RgbSensorModel& c = s.rgb;
    c.enabled = true;
    c.fullWellElectrons = 2000, c.readNoise = 0.002, c.exposureJitterStops = 0.15, c.whiteBalanceJitter = 0.03;
    return s;
  }
  if (name == "realsense_d435") {
    DepthSensorModel& d = s.depth;
    d.enabled = true;
    d.kind = DepthSensorModel::Kind::ActiveStereo;
    // Intel RealSense D435 datasheet: 50 mm baseline, minimum depth about 0.28 m at full
    // resolution, up to about 10 m; RMS error <= 2 % at 2 m. Subpixel matching error 0.08 px (the
    // typical value Intel's depth tuning guide gives).
    d.minRangeMm = 280, d.maxRangeMm = 10000;
    d.baselineMm = 50, d.disparitySigmaPx = 0.08, d.axialAngle = 0.3;
    d.lateralSigmaPx = 0.7;
    d.flyingPixelProbability = 0.1;
    d.flyingEdgeMm = 10;
    d.maxIncidenceDeg = 75;
    d.darkAlbedo = 0.02;
    d.specularLoss = 0.5;
    d.quantumMm = 1;
    d.projectorShadow = true;
    RgbSensorModel& c = s.rgb;
    c.enabled = true;
    c.fullWellElectrons = 1500, c.readNoise = 0.003, c.exposureJitterStops = 0.2, c.whiteBalanceJitter = 0.04;
    return s;
  }
  throw std::invalid_argument("unknown sensor preset '" + name + "'");
}

double axialSigmaMm(const DepthSensorModel& m, double zMm, double theta, double focalPx) {
  theta = std::min(theta, 0.5 * kPi - 1e-3);
  const double angle = m.axialAngle * theta * theta / ((0.5 * kPi - theta) * (0.5 * kPi - theta));
  if (m.kind == DepthSensorModel::Kind::ActiveStereo) return zMm * zMm * m.disparitySigmaPx / (focalPx * m.baselineMm) + angle;
  const double zm = zMm / 1000 - m.axialC;
  return m.axialA + m.axialB * zm * zm + angle;
}

ImageF cleanDepth(const GroundTruth& gt) {
  ImageF d(gt.width, gt.height, 1, 0.0f);
  d.pixels.assign(gt.depth.begin(), gt.depth.end());
  return d;
}

namespace {

// Whether the straight line from the surface point (camera frame) to the second view's centre is
// blocked by the scene.
// The start is lifted off the surface along its camera-facing normal (by 2e-4 of the depth, at
// least 0.05 mm), so that the float depth's rounding never makes the surface shadow itself.
bool shadowed(const EmbreeScene& es, const Rigid3d& worldFromCam, const Vec3d& pCam, Vec3d nCam, double baselineMm) {
  if (nCam.dot(pCam) > 0) nCam = -nCam;
  const Vec3d p = worldFromCam * (pCam + nCam * std::max(0.05, 2e-4 * pCam.z())), c2 = worldFromCam * Vec3d(baselineMm, 0, 0);
  const Vec3d d = c2 - p;
  const double len = d.norm();
  RTCRay ray;
  const Vec3d dir = d / len;
  ray.org_x = float(p.x()), ray.org_y = float(p.y()), ray.org_z = float(p.z());
  ray.dir_x = float(dir.x()), ray.dir_y = float(dir.y()), ray.dir_z = float(dir.z());
  ray.tnear = 0.0f, ray.tfar = float(len - 1), ray.time = 0, ray.mask = ~0u, ray.id = 0, ray.flags = 0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(es.top(), &ctx, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

double albedoAt(const Scene& scene, const GroundTruth& gt, size_t i, bool& specular) {
  specular = false;
  const int inst = gt.instance[i];
  if (inst < 0 || gt.part[i] < 0) return 1;
  const Instance& in = scene.instances[inst];
  if (static_cast<size_t>(gt.part[i]) >= in.partMaterials.size()) return 1;
  const Material& m = scene.materials[in.partMaterials[gt.part[i]]];
  specular = m.metallic > 0.5f && m.roughness < 0.3f;
  return 0.2126 * m.baseColor.x() + 0.7152 * m.baseColor.y() + 0.0722 * m.baseColor.z();
}

}  // namespace

ImageF sensorDepth(const DepthSensorModel& m, const Scene& scene, const GroundTruth& gt, const EmbreeScene* es, Rng& rng) {
  ImageF out = cleanDepth(gt);
  if (!m.enabled) return out;
  const ImageF clean = out;
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const int W = gt.width, H = gt.height;
  const uint64_t seed = (static_cast<uint64_t>(rng.nextU32()) << 32) | rng.nextU32();
  const double cosMax = std::cos(m.maxIncidenceDeg * kPi / 180), focal = 0.5 * (k.fx + k.fy);
  tbb::parallel_for(0, H, [&](int y) {
    setTracingFloatMode();
    Rng r(deriveSeed(seed, static_cast<uint64_t>(y), "depth-row"));  // rows are independent streams: any threads
    Normals normal(r);
    for (int x = 0; x < W; ++x) {
      float& o = out.pixels[static_cast<size_t>(y) * W + x];
      o = 0;
      if (!(clean.pixels[static_cast<size_t>(y) * W + x] > 0) && m.lateralSigmaPx == 0) continue;  // background stays empty
      int sx = x, sy = y;
      if (m.lateralSigmaPx > 0) {
        sx = std::clamp(x + static_cast<int>(std::lround(m.lateralSigmaPx * normal.next())), 0, W - 1);
        sy = std::clamp(y + static_cast<int>(std::lround(m.lateralSigmaPx * normal.next())), 0, H - 1);
      }
      const size_t i = static_cast<size_t>(sy) * W + sx;
      double z = clean.pixels[i];
      if (!(z > 0) || z < m.minRangeMm || z > m.maxRangeMm) continue;
      const Vec3d view = k.camRayThrough(sx, sy).normalized();
      const Vec3f n = gt.normal[i];
      const double cosT = n.squaredNorm() > 0 ? std::abs(view.dot(n.cast<double>().normalized())) : 1.0;
      if (cosT < cosMax) continue;  // grazing: no return
      bool spec;
      const double albedo = albedoAt(scene, gt, i, spec);
      if (albedo < m.darkAlbedo && r.uniform() > albedo / m.darkAlbedo) continue;  // too dark
      if (spec && r.uniform() < m.specularLoss) continue;                         // mirror-like: the return goes elsewhere
      if (m.projectorShadow && es && shadowed(*es, scene.camera.worldFromCam, k.camRayThrough(sx, sy) * z, n.squaredNorm() > 0 ? n.cast<double>().normalized() : -view, m.baselineMm))
        continue;
      if (m.flyingPixelProbability > 0) {
        // At a depth edge, a value between the two sides (mixed returns).
        double other = 0;
        const int nx[4] = {sx - 1, sx + 1, sx, sx}, ny[4] = {sy, sy, sy - 1, sy + 1};
        for (int q = 0; q < 4; ++q) {
          if (nx[q] < 0 || ny[q] < 0 || nx[q] >= W || ny[q] >= H) continue;
          const double zn = clean.pixels[static_cast<size_t>(ny[q]) * W + nx[q]];
          if (zn > 0 && std::abs(zn - z) > m.flyingEdgeMm && std::abs(zn - z) > std::abs(other - z)) other = zn;
        }
        if (other > 0 && r.uniform() < m.flyingPixelProbability) z += r.uniform() * (other - z);
      }
      z += normal.next() * axialSigmaMm(m, z, std::acos(std::min(1.0, cosT)), focal);
      if (m.quantumMm > 0) z = std::round(z / m.quantumMm) * m.quantumMm;
      o = static_cast<float>(std::max(0.0, z));
    }
  });
  return out;
}

void applyRgbSensor(const RgbSensorModel& m, ImageF& img, Rng& rng) {
  if (!m.enabled) return;
  const double exposure = std::exp2(m.exposureJitterStops * gauss(rng));
  const double gains[3] = {exposure * (1 + m.whiteBalanceJitter * gauss(rng)), exposure, exposure * (1 + m.whiteBalanceJitter * gauss(rng))};
  const uint64_t seed = (static_cast<uint64_t>(rng.nextU32()) << 32) | rng.nextU32();
  tbb::parallel_for(0, img.height, [&](int y) {
    Rng r(deriveSeed(seed, static_cast<uint64_t>(y), "rgb-row"));
    Normals normal(r);
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < std::min(3, img.channels); ++c) {
        float& v = img.at(x, y, c);
        const double signal = std::max(0.0, double(v) * gains[c]);
        // Shot and read noise are independent Gaussians: one draw with the summed variance.
        const double var = (m.fullWellElectrons > 0 ? signal / m.fullWellElectrons : 0.0) + m.readNoise * m.readNoise;
        v = static_cast<float>(std::max(0.0, signal + std::sqrt(var) * normal.next()));
      }
  });
}

}  // namespace binsynth
