#pragma once
// Equirectangular environment map (OpenImageIO) with luminance x sin(theta) importance
// sampling by a 2D piecewise-constant distribution. World z is up; u = 0 at +x, increasing
// towards +y; v = 0 at the zenith.
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "image/image.h"

namespace binsynth {

class EnvironmentMap {
 public:
  // Throws InputError naming the file when it cannot be read or is empty. The image and its
  // sampling tables are loaded once per file and shared by every map of it (a process-wide cache
  // of at most kEnvironmentCacheBytes), whatever the rotation.
  EnvironmentMap(const std::string& file, double rotationDeg);
  explicit EnvironmentMap(ImageF image, double rotationDeg = 0);  // for tests

  Vec3d radiance(const Vec3d& dirWorld) const;
  // Direction with density pdf (solid angle) proportional to the map's luminance.
  Vec3d sample(const Vec2d& u, double& pdf) const;
  double pdf(const Vec3d& dirWorld) const;
  double averageLuminance() const { return d_->averageLuminance; }  // over the sphere (solid angle)
  // Luminance irradiance on a surface facing world +z: the integral of L max(0, cos) over the sphere.
  double upwardIrradiance() const { return d_->upwardIrradiance; }

  // The image and its sampling tables (independent of the rotation).
  struct Data {
    ImageF img;
    std::vector<double> marginal;                 // CDF over rows, size H + 1
    std::vector<std::vector<double>> conditional;  // CDF over columns per row, W + 1
    std::vector<double> rowWeight;
    double total = 0, averageLuminance = 0, upwardIrradiance = 0;
    size_t bytes() const;
  };

 private:
  static std::shared_ptr<const Data> build(ImageF img);
  Vec2d toUv(const Vec3d& d) const;
  Vec3d fromUv(double u, double v) const;
  std::shared_ptr<const Data> d_;
  double rotation_ = 0;
};

constexpr size_t kEnvironmentCacheBytes = size_t(2) << 30;

}  // namespace binsynth
