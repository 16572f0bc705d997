#pragma once
// Camera realism between ground truth and writers (docs/sensors.md): what a real RGB-D camera
// would have written instead of the exact images. Labels never pass through here: poses, masks
// and scene_gt_info come from the exact geometry, and the clean depth can be written beside the
// sensor's (output.depth: both). Every draw comes from the view's own stream, so the result does
// not depend on threads.
#include <string>
#include <vector>

#include "core/rng.h"
#include "image/image.h"
#include "render/ground_truth.h"
#include "scene/scene.h"

namespace binsynth {

class EmbreeScene;

struct DepthSensorModel {
  bool enabled = false;
  enum class Kind { TimeOfFlight, ActiveStereo } kind = Kind::TimeOfFlight;
  double minRangeMm = 0, maxRangeMm = 1e9;      // outside: invalid (0)
  // Axial noise sigma(z, theta) = axialA + axialB (z/1000 - axialC)^2 + axialAngle theta^2 / (pi/2 - theta)^2
  // (mm, z in mm, theta the incidence angle): the form Nguyen, Izadi and Lovell (2012) fitted to
  // structured-light sensors, used here for time of flight with its own coefficients. Stereo:
  // sigma = z^2 disparitySigmaPx / (f baseline), plus the angle term.
  double axialA = 0, axialB = 0, axialC = 0, axialAngle = 0;
  double disparitySigmaPx = 0, baselineMm = 0;  // active stereo
  double lateralSigmaPx = 0;      // pixels read from a position shifted by N(0, sigma) (edge raggedness)
  double flyingPixelProbability = 0;  // at a depth edge (a neighbour > flyingEdgeMm away): a value between the two
  double flyingEdgeMm = 10;
  double maxIncidenceDeg = 90;    // steeper surfaces return nothing
  double darkAlbedo = 0;          // albedo (luminance) below which a return is lost, with probability rising to 1 at 0
  double specularLoss = 0;        // probability of losing a metallic, smooth (roughness < 0.3) surface
  double quantumMm = 0;           // output rounded to this (0: none)
  bool projectorShadow = false;   // stereo: invalid where the second view (baselineMm along +x) cannot see the point
};

struct RgbSensorModel {
  bool enabled = false;
  double fullWellElectrons = 0;   // electrons at linear value 1: shot noise variance = value / this (0: none)
  double readNoise = 0;           // sigma of the additive read noise, in linear units
  double exposureJitterStops = 0; // per view: exposure x 2^N(0, this)
  double whiteBalanceJitter = 0;  // per view and channel: x (1 + N(0, this)), green fixed
};

struct SensorModel {
  std::string name = "ideal";     // the preset it came from
  DepthSensorModel depth;
  RgbSensorModel rgb;
};

// "ideal", "azure_kinect_nfov", "realsense_d435"; throws std::invalid_argument for another name.
SensorModel sensorPreset(const std::string& name);
const std::vector<std::string>& sensorPresetNames();

// The depth the sensor reports (mm, 0 = no return). `es` is needed for the projector shadow.
ImageF sensorDepth(const DepthSensorModel& m, const Scene& scene, const GroundTruth& gt, const EmbreeScene* es, Rng& rng);
// The clean depth as an image (mm, 0 = no surface).
ImageF cleanDepth(const GroundTruth& gt);
// Noise on a linear RGB image (before the tone curve).
void applyRgbSensor(const RgbSensorModel& m, ImageF& linear, Rng& rng);

// Axial sigma (mm) at depth z (mm) and incidence theta (radians), with focal length f (px).
double axialSigmaMm(const DepthSensorModel& m, double zMm, double theta, double focalPx);

}  // namespace binsynth
