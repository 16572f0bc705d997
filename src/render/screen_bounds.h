#pragma once
// Where a model's box lands on the image: the bounding rectangle of its projected corners and,
// when the box is wholly in front of the camera, the convex hull of those corners (a model's
// silhouette lies inside it), with row-band spans for tracing only what can be covered.
#include <vector>

#include "scene/camera.h"

namespace binsynth {

using Polygon2 = std::vector<Vec2d>;

// Rectangle (inclusive pixel bounds) clipped to [xmin, xmax] x [ymin, ymax]; the whole clip
// area when part of the box is behind the camera; false when all of it is.
bool projectedRect(const Aabb3d& modelBox, const Rigid3d& camFromModel, const PinholeIntrinsics& k, int xmin, int ymin, int xmax,
                   int ymax, int& x0, int& y0, int& x1, int& y1);

// Convex hull of the projected corners; empty when a corner is behind the camera.
Polygon2 projectedHull(const Aabb3d& modelBox, const Rigid3d& camFromModel, const PinholeIntrinsics& k);

// x-extent of the polygon inside the horizontal band ya <= y <= yb.
bool bandSpan(const Polygon2& poly, double ya, double yb, double& xmin, double& xmax);

}  // namespace binsynth
