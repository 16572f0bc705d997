#include "jobs/part_physics.h"

namespace binsynth {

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
