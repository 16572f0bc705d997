#include "sensor/sensor_model.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/normal_stream.h"
#include "render/embree_scene.h"

namespace binsynth {

namespace {

constexpr double kPi = 3.14159265358979323846;

double gauss(Rng& rng) {  // Box-Muller, one value (per-view draws)
  const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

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

// The second view's visibility of each candidate (stereo's projector shadow): the straight
// line from the surface point (camera frame) to the second view's centre, traced through the
// scene in 16-wide packets (all lines of a row converge on one point). The start is
// lifted off the surface along its camera-facing normal (by 2e-4 of the depth, at least
// 0.05 mm), so that the float depth's rounding never makes the surface shadow itself.
struct ShadowQuery {
  Vec3d pCam, nCam;
  bool blocked = false;
};

void traceShadows(const EmbreeScene& es, const Rigid3d& worldFromCam, double baselineMm, std::vector<ShadowQuery>& q) {
  const Vec3d c2 = worldFromCam * Vec3d(baselineMm, 0, 0);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);  // not flagged coherent: rtcOccluded16 so flagged hung inside Embree 3.13 on bin scenes
  alignas(64) RTCRay16 ray;
  Valid16 valid;
  for (size_t b = 0; b < q.size(); b += 16) {
    for (int j = 0; j < 16; ++j) {
      valid.v[j] = b + j < q.size() ? -1 : 0;
      ShadowQuery& s = q[std::min(b + j, q.size() - 1)];  // unused lanes repeat the last query
      const Vec3d n = s.nCam.dot(s.pCam) > 0 ? -s.nCam : s.nCam;
      const Vec3d p = worldFromCam * (s.pCam + n * std::max(0.05, 2e-4 * s.pCam.z()));
      const Vec3d d = c2 - p;
      const double len = d.norm();
      const Vec3d dir = d / len;
      ray.org_x[j] = float(p.x()), ray.org_y[j] = float(p.y()), ray.org_z[j] = float(p.z());
      ray.dir_x[j] = float(dir.x()), ray.dir_y[j] = float(dir.y()), ray.dir_z[j] = float(dir.z());
      ray.tnear[j] = 0.0f, ray.tfar[j] = float(len - 1), ray.time[j] = 0, ray.mask[j] = ~0u, ray.id[j] = 0, ray.flags[j] = 0;
    }
    rtcOccluded16(valid.v, es.top(), &ctx, &ray);
    for (int j = 0; j < 16; ++j)
      if (valid.v[j]) q[b + j].blocked = ray.tfar[j] < 0;  // Embree sets tfar to -inf on a hit
  }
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
  if (!m.enabled) return cleanDepth(gt);
  ImageF out(gt.width, gt.height, 1, 0.0f);  // 0 = no return
  const std::vector<float>& clean = gt.depth;
  const PinholeIntrinsics& k = scene.camera.intrinsics;
  const int W = gt.width, H = gt.height;
  const uint64_t seed = (static_cast<uint64_t>(rng.nextU32()) << 32) | rng.nextU32();
  const double cosMax = std::cos(m.maxIncidenceDeg * kPi / 180), focal = 0.5 * (k.fx + k.fy);
  const bool shadows = m.projectorShadow && es;
  tbb::parallel_for(0, H, [&](int y) {
    setTracingFloatMode();
    // Rows are independent streams (any threads): one for the draws before the shadow test,
    // one for those after, so that the shadow rays of a row can go in packets in between.
    Rng before(deriveSeed(seed, static_cast<uint64_t>(y), "depth-row")), after(deriveSeed(seed, static_cast<uint64_t>(y), "depth-row-noise"));
    NormalStream nb(before), na(after);
    struct Candidate {
      int x, i;       // output pixel, and the pixel it reads (lateral shift)
      double z, cosT;
    };
    std::vector<Candidate> cand;
    std::vector<ShadowQuery> queries;
    cand.reserve(W);
    for (int x = 0; x < W; ++x) {
      if (!(clean[static_cast<size_t>(y) * W + x] > 0) && m.lateralSigmaPx == 0) continue;  // background stays empty
      int sx = x, sy = y;
      if (m.lateralSigmaPx > 0) {
        sx = std::clamp(x + static_cast<int>(std::lround(m.lateralSigmaPx * nb.next())), 0, W - 1);
        sy = std::clamp(y + static_cast<int>(std::lround(m.lateralSigmaPx * nb.next())), 0, H - 1);
      }
      const size_t i = static_cast<size_t>(sy) * W + sx;
      const double z = clean[i];
      if (!(z > 0) || z < m.minRangeMm || z > m.maxRangeMm) continue;
      const Vec3d ray = gt.camRay(k, sx, sy), view = ray.normalized();
      const Vec3f n = gt.normal[i];
      const bool hasNormal = n.squaredNorm() > 0;
      const double cosT = hasNormal ? std::abs(view.dot(n.cast<double>().normalized())) : 1.0;
      if (cosT < cosMax) continue;  // grazing: no return
      bool spec;
      const double albedo = albedoAt(scene, gt, i, spec);
      if (albedo < m.darkAlbedo && nb.uniform() > albedo / m.darkAlbedo) continue;  // too dark
      if (spec && nb.uniform() < m.specularLoss) continue;                          // mirror-like: the return goes elsewhere
      cand.push_back({x, static_cast<int>(i), z, cosT});
      if (shadows) queries.push_back({ray * z, hasNormal ? n.cast<double>().normalized() : -view});
    }
    if (shadows) traceShadows(*es, scene.camera.worldFromCam, m.baselineMm, queries);
    for (size_t c = 0; c < cand.size(); ++c) {
      if (shadows && queries[c].blocked) continue;  // the second view cannot see the point
      double z = cand[c].z;
      const int sx = cand[c].i % W, sy = cand[c].i / W;
      if (m.flyingPixelProbability > 0) {
        // At a depth edge, a value between the two sides (mixed returns).
        double other = 0;
        const int nx[4] = {sx - 1, sx + 1, sx, sx}, ny[4] = {sy, sy, sy - 1, sy + 1};
        for (int q = 0; q < 4; ++q) {
          if (nx[q] < 0 || ny[q] < 0 || nx[q] >= W || ny[q] >= H) continue;
          const double zn = clean[static_cast<size_t>(ny[q]) * W + nx[q]];
          if (zn > 0 && std::abs(zn - z) > m.flyingEdgeMm && std::abs(zn - z) > std::abs(other - z)) other = zn;
        }
        if (other > 0 && na.uniform() < m.flyingPixelProbability) z += na.uniform() * (other - z);
      }
      const double theta = std::acos(std::min(1.0f, static_cast<float>(cand[c].cosT)));  // float: a noise level needs no more
      z += na.next() * axialSigmaMm(m, z, theta, focal);
      if (m.quantumMm > 0) z = std::round(z / m.quantumMm) * m.quantumMm;
      out.pixels[static_cast<size_t>(y) * W + cand[c].x] = static_cast<float>(std::max(0.0, z));
    }
  });
  return out;
}

void applyRgbSensor(const RgbSensorModel& m, ImageF& img, Rng& rng) {
  if (!m.enabled) return;
  const double exposure = std::exp2(m.exposureJitterStops * gauss(rng));
  const double gains[3] = {exposure * (1 + m.whiteBalanceJitter * gauss(rng)), exposure, exposure * (1 + m.whiteBalanceJitter * gauss(rng))};
  const uint64_t seed = (static_cast<uint64_t>(rng.nextU32()) << 32) | rng.nextU32();
  const float invWell = m.fullWellElectrons > 0 ? static_cast<float>(1.0 / m.fullWellElectrons) : 0.0f;
  const float read2 = static_cast<float>(m.readNoise * m.readNoise);
  // A mono image (a grey sensor) has no white balance: the exposure alone.
  const float g[3] = {static_cast<float>(img.channels == 1 ? exposure : gains[0]), static_cast<float>(gains[1]), static_cast<float>(gains[2])};
  const int channels = std::min(3, img.channels);
  tbb::parallel_for(0, img.height, [&](int y) {
    Rng r(deriveSeed(seed, static_cast<uint64_t>(y), "rgb-row"));
    NormalStream normal(r);
    float* row = &img.at(0, y);
    for (int x = 0; x < img.width; ++x, row += img.channels)
      for (int c = 0; c < channels; ++c) {
        const float signal = std::max(0.0f, row[c] * g[c]);
        // Shot and read noise are independent Gaussians: one draw with the summed variance.
        row[c] = std::max(0.0f, signal + std::sqrt(signal * invWell + read2) * static_cast<float>(normal.next()));
      }
  });
}

}  // namespace binsynth
