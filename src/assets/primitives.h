#pragma once
// Procedural geometry in mm: test scenes and bins need no mesh files.
#include "assets/triangle_mesh.h"

namespace binsynth {

// Axis-aligned box centred at the origin; flat-shaded (24 vertices).
TriangleMesh makeBox(const Vec3d& size, const Vec3d& center = Vec3d::Zero());
// Rectangle in the z = 0 plane, normal +z, centred at the origin.
TriangleMesh makePlane(double sizeX, double sizeY);
// Open-top bin: floor top at z = 0, inner size (x, y, height), walls of `wall` mm.
TriangleMesh makeBin(const Vec3d& innerSize, double wall);

void appendMesh(TriangleMesh& dst, const TriangleMesh& src);
// Closed cylinder along z centred at the origin: smooth side, flat caps.
TriangleMesh makeCylinder(double radius, double height, int segments = 32);
// UV sphere of the given radius, smooth normals; rings x segments quads.
TriangleMesh makeSphere(double radius, int rings = 32, int segments = 64);

}  // namespace binsynth
