#include "assets/triangle_mesh.h"

namespace binsynth {

Aabb3d Model::bounds() const {
  Aabb3d box;
  for (const auto& part : parts)
    for (const auto& p : part.mesh.positions) box.extend(p.cast<double>());
  return box;
}

size_t Model::triangleCount() const {
  size_t n = 0;
  for (const auto& part : parts) n += part.mesh.triangleCount();
  return n;
}

}  // namespace binsynth
