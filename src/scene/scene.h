#pragma once
// A scene ready to render: camera, shared models, posed instances, materials, lights. Built once
// from a description (YAML, physics output, codebook grid); the renderers only read it.
#include <memory>
#include <string>
#include <vector>

#include "assets/material.h"
#include "assets/triangle_mesh.h"
#include "scene/camera.h"
#include "scene/light.h"

namespace binsynth {

struct Instance {
  std::string name;
  int modelIndex = 0;
  Rigid3d worldFromModel = Rigid3d::Identity();
  std::vector<int> partMaterials;  // scene material index per model part
  int objId = 0;                   // dataset object id (BOP obj_id); 0 = none
  bool annotated = true;           // gets ground truth (amodal mask, dataset entry); false for bins, floors
};

struct Scene {
  PinholeCamera camera;
  std::vector<std::shared_ptr<const Model>> models;  // each built into Embree once, instanced
  std::vector<Instance> instances;
  std::vector<Material> materials;
  std::vector<Light> lights;

  // Adds a material and returns its index.
  int addMaterial(const Material& m) {
    materials.push_back(m);
    return static_cast<int>(materials.size()) - 1;
  }
  // Adds an instance of `modelIndex` with every part using `materialIndex`.
  Instance& addInstance(const std::string& name, int modelIndex, const Rigid3d& worldFromModel, int materialIndex, int objId = 0);
  // Bounds of every instance's model bounds, in the world frame (empty without instances).
  Aabb3d worldBounds() const;
};

}  // namespace binsynth
