#pragma once
// A part's render surface, prepared once per part type for the checks that judge a pile by the
// meshes the renderer draws: a query BVH, points sampled over the whole surface (vertices,
// edges and faces at most `spacing` apart) and the unique edges.
#include <array>
#include <memory>
#include <vector>

#include "assets/triangle_mesh.h"
#include "physics/mesh_query.h"

namespace binsynth {

struct PartSurface {
  PartSurface(const TriangleMesh& welded, double spacing);
  MeshQuery query;
  double spacing;  // as asked, or coarser for surfaces too large for 2 million samples
  std::vector<Vec3d> samples;                // model frame, mm
  std::vector<std::array<Vec3d, 2>> edges;   // each mesh edge once
  std::vector<Vec3d> vertices;               // each mesh vertex once
};

// All sub-meshes of a model merged and welded, the form every physics step works on.
TriangleMesh weldedSurface(const Model& model);

// Points on every triangle at most `spacing` apart (a barycentric grid; vertices and edges
// included), so that any surface point is within spacing / sqrt(3) of a sample.
std::vector<Vec3d> sampleSurface(const TriangleMesh& mesh, double spacing);

std::shared_ptr<const PartSurface> makePartSurface(const Model& model, double spacing = 0.25);

}  // namespace binsynth
