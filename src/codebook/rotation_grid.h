#pragma once
// Rotation grids covering SO(3) for codebooks (docs/codebook.md, "Grids"):
//  - icosphere x in-plane: the icosahedron subdivided at frequency f (10 f^2 + 2 views, flat
//    subdivision projected radially), the AAE look-at per view (object +z up, OpenCV camera,
//    pole fallback +x), C in-plane turns about the optical axis, R = Rz(-gamma) R_view, view-
//    major order; views ordered like the reference (top point first, then rings of connected
//    points sorted by azimuth). The balanced choice C = round(360 f / 63.43) covers SO(3) to
//    ~207 / N^(1/3) degrees.
//  - aae: f = 16 (level 4, 2562 views) x 36, optionally with the reference's duplicated
//    2 pi endpoint (np.linspace(0, 2 pi, 36)).
//  - HEALPix x S1 (Yershova et al. 2010): 72 nside^3 rotations, ~231 / N^(1/3) degrees.
// All rotations map model coordinates to the OpenCV camera (camFromModel).
#include <string>
#include <vector>

#include "core/math.h"
#include "core/rng.h"

namespace binsynth {

struct RotationGrid {
  std::string type;            // "icosphere", "aae", "healpix"
  int frequency = 0;           // icosphere frequency f (aae: 16)
  int inPlane = 0;             // C (icosphere) or psi samples M = 6 nside (healpix)
  int nside = 0;
  bool endpointQuirk = false;  // aae: linspace(0, 2 pi, C) with both ends
  std::vector<Mat3d> rotations;
  std::vector<int> viewIndex, inPlaneIndex;  // per rotation
  double predictedCoveringDeg = 0;           // from the measured constants
};

// Views on the unit sphere in the reference order, for frequency f.
std::vector<Vec3d> icosphereViews(int frequency);
// The AAE look-at rotation (camFromModel) for a camera at `viewPoint` looking at the origin.
Mat3d lookAtRotation(const Vec3d& viewPoint);

RotationGrid icosphereGrid(int frequency, int inPlane = 0 /* 0 = balanced */, bool endpointQuirk = false);
RotationGrid aaeGrid(bool endpointQuirk = false);
RotationGrid healpixGrid(int nside);

// Smallest balanced icosphere (or HEALPix) grid whose predicted covering radius is at most
// `spacingDeg`, or whose size is at least `count` when count > 0.
RotationGrid gridForSpacing(const std::string& type, double spacingDeg, long count);

// A Haar-uniform random rotation (Shoemake's unit quaternion from three uniforms).
Mat3d haarRandomRotation(Rng& rng);

// Geodesic angle between rotations, degrees.
double rotationDistanceDeg(const Mat3d& a, const Mat3d& b);

// Covering radius estimate: the largest distance from random probes (Haar-uniform, seeded) to
// their nearest grid rotation, refined by local ascent from the worst probes.
double measureCoveringRadiusDeg(const std::vector<Mat3d>& rotations, int probes, uint64_t seed,
                                const std::vector<Mat3d>& symmetries = {});

}  // namespace binsynth
