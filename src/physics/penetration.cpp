#include "physics/penetration.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>
#include <map>
#include <memory>

#include "physics/bin_boxes.h"

namespace binsynth {

static btTransform toBt(const Rigid3d& x) {
  btMatrix3x3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = static_cast<btScalar>(x.linear()(i, j));
  return btTransform(r, btVector3(btScalar(x.translation().x()), btScalar(x.translation().y()), btScalar(x.translation().z())));
}

static double overlap(const btConvexShape* a, const btTransform& ta, const btConvexShape* b, const btTransform& tb) {
  btGjkEpaSolver2::sResults res;
  const btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (!btGjkEpaSolver2::SignedDistance(a, ta, b, tb, guess, res)) return 0.0;  // EPA failed: treated as touching
  return res.distance < 0 ? -double(res.distance) : 0.0;
}

namespace {
// Measurement shapes of one geometry in mm with zero margin: the true hull surfaces.
struct HullSet {
  std::vector<std::unique_ptr<btConvexHullShape>> hulls;
  std::vector<Vec3d> centers;
  std::vector<double> radii;
  double radius = 0;  // about the model origin
  explicit HullSet(const CollisionGeometry& geometry) {
    for (const auto& piece : geometry.pieces) {
      auto h = std::make_unique<btConvexHullShape>();
      Vec3d c = Vec3d::Zero();
      for (const auto& p : piece.points) c += p;
      c /= double(piece.points.size());
      double r = 0;
      for (const auto& p : piece.points) {
        h->addPoint(btVector3(btScalar(p.x()), btScalar(p.y()), btScalar(p.z())), false);
        r = std::max(r, (p - c).norm());
        radius = std::max(radius, p.norm());
      }
      h->recalcLocalAabb();
      h->setMargin(0);
      hulls.push_back(std::move(h));
      centers.push_back(c);
      radii.push_back(r);
    }
  }
};
}  // namespace

PenetrationReport measurePenetration(const CollisionGeometry& geometry, const std::vector<Rigid3d>& worldFromModel, const BinSpec& bin,
                                     double reportAbove) {
  return measurePenetration(std::vector<const CollisionGeometry*>(worldFromModel.size(), &geometry), worldFromModel, bin, reportAbove);
}

PenetrationReport measurePenetration(const std::vector<const CollisionGeometry*>& geometryOf, const std::vector<Rigid3d>& worldFromModel,
                                     const BinSpec& bin, double reportAbove) {
  std::map<const CollisionGeometry*, std::unique_ptr<HullSet>> sets;
  std::vector<const HullSet*> setOf;
  for (const CollisionGeometry* g : geometryOf) {
    auto& slot = sets[g];
    if (!slot) slot = std::make_unique<HullSet>(*g);
    setOf.push_back(slot.get());
  }
  // The bin as convex pieces with bounding spheres: its five boxes, or every triangle of a user
  // bin mesh (a triangle is convex; its EPA depth against a hull is the overlap).
  std::vector<std::unique_ptr<btConvexShape>> boxes;
  std::vector<btTransform> boxTr;
  std::vector<Vec3d> binCenters;
  std::vector<double> binRadii;
  if (bin.mesh) {
    for (const auto& part : bin.mesh->parts)
      for (const auto& t : part.mesh.triangles) {
        const Vec3d a = part.mesh.positions[t[0]].cast<double>(), b = part.mesh.positions[t[1]].cast<double>(),
                    c = part.mesh.positions[t[2]].cast<double>();
        const Vec3d m = (a + b + c) / 3.0;
        auto tri = std::make_unique<btTriangleShape>(btVector3(btScalar(a.x() - m.x()), btScalar(a.y() - m.y()), btScalar(a.z() - m.z())),
                                                     btVector3(btScalar(b.x() - m.x()), btScalar(b.y() - m.y()), btScalar(b.z() - m.z())),
                                                     btVector3(btScalar(c.x() - m.x()), btScalar(c.y() - m.y()), btScalar(c.z() - m.z())));
        tri->setMargin(0);
        boxes.push_back(std::move(tri));
        boxTr.emplace_back(btMatrix3x3::getIdentity(), btVector3(btScalar(m.x()), btScalar(m.y()), btScalar(m.z())));
        binCenters.push_back(m);
        binRadii.push_back(std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()}));
      }
  } else {
    for (const BoxPiece& b : binBoxes(bin)) {
      auto s = std::make_unique<btBoxShape>(btVector3(btScalar(b.halfExtents.x()), btScalar(b.halfExtents.y()), btScalar(b.halfExtents.z())));
      s->setMargin(0);
      boxes.push_back(std::move(s));
      boxTr.emplace_back(btMatrix3x3::getIdentity(), btVector3(btScalar(b.center.x()), btScalar(b.center.y()), btScalar(b.center.z())));
      binCenters.push_back(b.center);
      binRadii.push_back(b.halfExtents.norm());
    }
  }
  PenetrationReport rep;
  const size_t n = worldFromModel.size();
  rep.partBin.assign(n, 0.0);
  std::vector<btTransform> tr(n);
  for (size_t i = 0; i < n; ++i) tr[i] = toBt(worldFromModel[i]);
  for (size_t i = 0; i < n; ++i) {
    const HullSet& hi = *setOf[i];
    for (size_t j = i + 1; j < n; ++j) {
      const HullSet& hj = *setOf[j];
      if ((worldFromModel[i].translation() - worldFromModel[j].translation()).norm() > hi.radius + hj.radius) continue;
      for (size_t a = 0; a < hi.hulls.size(); ++a)
        for (size_t b = 0; b < hj.hulls.size(); ++b) {
          const Vec3d ca = worldFromModel[i] * hi.centers[a], cb = worldFromModel[j] * hj.centers[b];
          if ((ca - cb).norm() > hi.radii[a] + hj.radii[b]) continue;
          ++rep.pairsTested;
          const double d = overlap(hi.hulls[a].get(), tr[i], hj.hulls[b].get(), tr[j]);
          if (d > reportAbove) rep.overlaps.emplace_back(int(i), int(j), d);
          if (d > rep.maxPartPart) {
            rep.maxPartPart = d;
            rep.worstPartA = int(i);
            rep.worstPartB = int(j);
          }
        }
    }
    for (size_t a = 0; a < hi.hulls.size(); ++a)
      for (size_t b = 0; b < boxes.size(); ++b) {
        if ((worldFromModel[i] * hi.centers[a] - binCenters[b]).norm() > hi.radii[a] + binRadii[b]) continue;
        ++rep.pairsTested;
        const double d = overlap(hi.hulls[a].get(), tr[i], boxes[b].get(), boxTr[b]);
        rep.partBin[i] = std::max(rep.partBin[i], d);
        if (d > rep.maxPartBin) {
          rep.maxPartBin = d;
          rep.worstBinPart = int(i);
          rep.worstBinBox = int(b);
        }
      }
  }
  return rep;
}

}  // namespace binsynth
