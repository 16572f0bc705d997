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

}  // namespace binsynth
