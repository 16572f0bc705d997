#pragma once
// Checks a mesh before it reaches Embree or Bullet: NaN/Inf vertices, indices out of range,
// degenerate triangles, empty meshes. Problems are counted and reported, never crashed on.
#include <string>

#include "assets/triangle_mesh.h"

namespace binsynth {

struct MeshReport {
  size_t nonFiniteVertices = 0;
  size_t outOfRangeTriangles = 0;
  size_t degenerateTriangles = 0;  // repeated index or zero area
  size_t badNormals = 0;           // non-finite or zero normals (recomputed, not fatal)
  bool empty = false;
  bool fatal() const { return empty || nonFiniteVertices || outOfRangeTriangles || degenerateTriangles; }
  std::string describe() const;
};

MeshReport checkMesh(const TriangleMesh& mesh);

// Removes degenerate triangles (used only when the user opts into repair).
size_t dropDegenerateTriangles(TriangleMesh& mesh);

// Area-weighted vertex normals, used when the file has none or has broken ones.
void computeVertexNormals(TriangleMesh& mesh);

}  // namespace binsynth
