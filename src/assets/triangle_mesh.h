#pragma once
// Triangle geometry in model coordinates, mm. Optional attributes are empty or one per vertex.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "assets/material.h"
#include "core/math.h"

namespace binsynth {

struct TriangleMesh {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;  // per vertex, unit length, or empty
  std::vector<Vec2f> uvs;      // per vertex, or empty
  std::vector<Vec3f> colors;   // per vertex RGB in [0, 1] as the file stores it (not linearised), or empty
  std::vector<Vec3f> linearColors;  // the same, sRGB-decoded to linear (validateModel fills it), or empty
  std::vector<std::array<uint32_t, 3>> triangles;

  size_t vertexCount() const { return positions.size(); }
  size_t triangleCount() const { return triangles.size(); }
};

// A loaded model: one or more sub-meshes, each with its own material slot, all in mm.
struct Model {
  struct Part {
    TriangleMesh mesh;
    int materialSlot = -1;  // index into `materials`, or -1 when the file names none
  };
  std::string source;              // file the model came from (or "primitive:box" ...)
  std::vector<Part> parts;
  std::vector<Material> materials;  // materials the file itself carries (glTF PBR, OBJ mtl)
  bool vertexColors = false;        // some part has per-vertex colours (TriangleMesh::colors; AAE crops render them)

  Aabb3d bounds() const;
  size_t triangleCount() const;
};

}  // namespace binsynth
