#pragma once
// Equirectangular environment map (OpenImageIO) with luminance x sin(theta) importance
// sampling by a 2D piecewise-constant distribution. World z is up; u = 0 at +x, increasing
// towards +y; v = 0 at the zenith.
#include <string>
#include <vector>

#include "core/math.h"
#include "image/image.h"

namespace binsynth {

class EnvironmentMap {
 public:
  // Throws InputError naming the file when it cannot be read or is empty.
  EnvironmentMap(const std::string& file, double rotationDeg);
  explicit EnvironmentMap(ImageF image, double rotationDeg = 0);  // for tests

  Vec3d radiance(const Vec3d& dirWorld) const;
  // Direction with density pdf (solid angle) proportional to the map's luminance.
  Vec3d sample(const Vec2d& u, double& pdf) const;
  double pdf(const Vec3d& dirWorld) const;
  double averageLuminance() const { return averageLuminance_; }  // over the sphere (solid angle)
  // Luminance irradiance on a surface facing world +z: the integral of L max(0, cos) over the sphere.
  double upwardIrradiance() const { return upwardIrradiance_; }

 private:
  void build();
  Vec2d toUv(const Vec3d& d) const;
  Vec3d fromUv(double u, double v) const;
  ImageF img_;
  double rotation_ = 0;
  std::vector<double> marginal_;              // CDF over rows, size H + 1
  std::vector<std::vector<double>> conditional_;  // CDF over columns per row, W + 1
  std::vector<double> rowWeight_;
  double total_ = 0;
  double averageLuminance_ = 0;
  double upwardIrradiance_ = 0;
};

}  // namespace binsynth
