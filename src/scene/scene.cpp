#include "scene/scene.h"

namespace binsynth {

Instance& Scene::addInstance(const std::string& name, int modelIndex, const Rigid3d& worldFromModel, int materialIndex, int objId) {
  Instance inst;
  inst.name = name;
  inst.modelIndex = modelIndex;
  inst.worldFromModel = worldFromModel;
  inst.partMaterials.assign(models.at(modelIndex)->parts.size(), materialIndex);
  inst.objId = objId;
  instances.push_back(std::move(inst));
  return instances.back();
}

Aabb3d Scene::worldBounds() const {
  Aabb3d world;
  for (const Instance& inst : instances) {
    const Aabb3d b = models[inst.modelIndex]->bounds();
    for (int c = 0; c < 8; ++c) world.extend(inst.worldFromModel * b.corner(c));
  }
  return world;
}

}  // namespace binsynth
