#include "render/embree_scene.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>

namespace binsynth {

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void setTracingFloatMode() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

EmbreeDevice::EmbreeDevice() {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("cannot create the Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeDevice::check(const char* what) const {
  const RTCError e = rtcGetDeviceError(device_);
  if (e != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree error ") + std::to_string(e) + " during " + what);
}

static RTCScene buildModel(RTCDevice dev, const Model& model, BvhPrecision precision) {
  RTCScene s = rtcNewScene(dev);
  if (precision == BvhPrecision::Watertight) rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_MEDIUM);
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const TriangleMesh& m = model.parts[p].mesh;
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
    auto* t = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), m.triangles.size()));
    if (!v || !t) {
      rtcReleaseGeometry(g);
      rtcReleaseScene(s);
      throw std::runtime_error("Embree could not allocate geometry buffers for " + model.source);
    }
    for (size_t i = 0; i < m.positions.size(); ++i) std::memcpy(v + 3 * i, m.positions[i].data(), 3 * sizeof(float));
    for (size_t i = 0; i < m.triangles.size(); ++i) std::memcpy(t + 3 * i, m.triangles[i].data(), 3 * sizeof(uint32_t));
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(s, g, static_cast<unsigned>(p));
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(s);
  return s;
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const Scene& scene, BvhPrecision precision) : scene_(scene) {
  RTCDevice dev = device.get();
  setTracingFloatMode();
  auto t0 = std::chrono::steady_clock::now();
  for (const auto& model : scene.models) {
    models_.push_back(buildModel(dev, *model, precision));
    bounds_.push_back(model->bounds());
    stats_.triangles += model->triangleCount();
  }
  stats_.bottomSeconds = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  top_ = rtcNewScene(dev);
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, models_.at(inst.modelIndex));
    float xf[12];
    const Eigen::Matrix<double, 3, 4> m = inst.worldFromModel.matrix().topRows<3>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) xf[r * 4 + c] = static_cast<float>(m(r, c));
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, xf);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(top_, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(top_);
  stats_.topSeconds = secondsSince(t0);
  device.check("building the scene BVH");
}

EmbreeScene::~EmbreeScene() {
  if (top_) rtcReleaseScene(top_);
  for (RTCScene s : models_) rtcReleaseScene(s);
}

}  // namespace binsynth
