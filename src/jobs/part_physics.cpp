#include "jobs/part_physics.h"

namespace binsynth {

std::filesystem::path defaultCacheDir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "binsynth";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "binsynth";
  return std::filesystem::temp_directory_path() / "binsynth-cache";
}

PartPhysics makePartPhysics(const PartConfig& part, const DecompositionParams& params, const std::filesystem::path& cacheDir) {
  PartPhysics phys;
  phys.surface = makePartSurface(*part.model);
  phys.geometry = part.collisionMesh ? collisionFromComponents(*part.collisionMesh, *part.model, *phys.surface, params.coverageTolerance)
                                     : buildCollisionGeometry(*part.model, *phys.surface, part.collision, params, cacheDir);
  phys.friction = part.friction;
  phys.restitution = part.restitution;
  phys.density = part.density;
  return phys;
}

}  // namespace binsynth
