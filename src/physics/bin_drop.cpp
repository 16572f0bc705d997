#include "physics/bin_drop.h"

#include <Eigen/Eigenvalues>
#include <btBulletDynamicsCommon.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <map>
#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "physics/bin_boxes.h"
#include "physics/mesh_penetration.h"
#include "physics/mesh_query.h"
#include "physics/part_surface.h"

namespace binsynth {

namespace {

constexpr double kUnitPerMm = 0.1;  // Bullet units are cm
constexpr double kGravity = 9810.0 * kUnitPerMm;

btVector3 toBt(const Vec3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

// The part's rigid-body frame: principal axes at the centre of mass (uniform density over the
// convex pieces). bodyFromModel maps model (mm) coordinates into it.
struct PartBody {
  Rigid3d modelFromBody = Rigid3d::Identity();
  double mass = 0;          // g
  Vec3d inertia;            // g cm^2, principal
  double radius = 0;        // mm, bounding sphere about the body origin
  double minHalfExtent = 0; // mm
};

PartBody principalFrame(const CollisionGeometry& g, double density) {
  // The solid of the render mesh when it is closed; else the union of the pieces (hull, user
  // collision mesh), as if they did not overlap.
  double volume = g.mass.volume;
  Vec3d com = g.mass.centroid * g.mass.volume;
  Mat3d second = g.mass.secondMoment;  // integral of x x^T dV, mm^5
  if (!(volume > 0)) {
    volume = 0;
    com.setZero();
    second.setZero();
    for (const auto& piece : g.pieces) {
      const HullMass m = hullMassProperties(piece.points);
      volume += m.volume;
      com += m.volume * m.centroid;
      second += m.secondMoment;
    }
  }
  PartBody pb;
  com /= volume;
  const Mat3d covariance = second - volume * com * com.transpose();
  const Mat3d inertiaTensor = covariance.trace() * Mat3d::Identity() - covariance;  // mm^5 per unit density
  Eigen::SelfAdjointEigenSolver<Mat3d> eig(inertiaTensor);
  Mat3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  pb.modelFromBody.linear() = axes;
  pb.modelFromBody.translation() = com;
  const double densityPerMm3 = density * 1e-3;  // g/mm^3
  pb.mass = densityPerMm3 * volume;
  pb.inertia = eig.eigenvalues() * densityPerMm3 * kUnitPerMm * kUnitPerMm;  // g cm^2
  const Rigid3d bodyFromModel = pb.modelFromBody.inverse(Eigen::Isometry);
  Vec3d lo = Vec3d::Constant(1e300), hi = -lo;
  for (const auto& piece : g.pieces)
    for (const auto& p : piece.points) {
      const Vec3d q = bodyFromModel * p;
      pb.radius = std::max(pb.radius, q.norm());
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  pb.minHalfExtent = 0.5 * (hi - lo).minCoeff();
  return pb;
}

Rigid3d fromBt(const btTransform& t) {
  Rigid3d x = Rigid3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) x.linear()(i, j) = t.getBasis()[i][j];
  x.translation() = Vec3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z()) / kUnitPerMm;
  // Re-orthonormalise the float basis.
  const Eigen::Quaterniond q(x.linear());
  x.linear() = q.normalized().toRotationMatrix();
  return x;
}

Eigen::Quaterniond randomRotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = 2 * M_PI * rng.uniform(), u3 = 2 * M_PI * rng.uniform();
  return Eigen::Quaterniond(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                            std::sqrt(u1) * std::sin(u3));
}

// Owns the Bullet world; destruction order matters to Bullet.
struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btMotionState>> motions;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  ~World() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
};

double solidVolume(const CollisionGeometry& g) {
  if (g.mass.volume > 0) return g.mass.volume;
  double v = 0;
  for (const auto& p : g.pieces) v += p.volume;
  return v;
}

// A count from a double, saturated (a huge bin or a part in the wrong units overflows an int).
int clampedCount(double n) { return n >= 1e9 ? 1000000000 : n > 0 ? static_cast<int>(n) : 0; }

// The room a part takes in a loose pile: its convex hull (a cup's cavity is not free room).
double pileVolume(const CollisionGeometry& g) { return g.hullVolume > 0 ? g.hullVolume : solidVolume(g); }

}  // namespace

std::string removalSummary(const std::vector<RemovedPart>& removed) {
  std::map<std::string, int> byReason;
  for (const auto& r : removed) ++byReason[r.reason];
  std::string out;
  for (const auto& [reason, n] : byReason) out += (out.empty() ? "" : ", ") + fmt::format("{} {}", n, reason);
  return out;
}

DropResult dropParts(const PartPhysics& part, const BinSpec& bin, const DropSpec& spec) { return dropMixed({{part, spec.count}}, bin, spec); }

// Interpenetration of the render meshes beyond the limit (measured on the posed meshes, not the
// collision pieces) is never written: a part too deep in the bin is removed, and of an
// overlapping pair the later-spawned part. The report is then that of the parts kept.
static void removeInterpenetrating(const std::vector<DropKind>& kinds, const BinSpec& bin, double limit, DropResult& result) {
  auto surfaces = [&]() {
    std::vector<const PartSurface*> s;
    for (int k : result.kind) s.push_back(kinds[k].physics.surface.get());
    return s;
  };
  // A user bin mesh's surface is built once for both measurements.
  const std::unique_ptr<PartSurface> binSurface =
      bin.mesh ? std::make_unique<PartSurface>(weldedSurface(*bin.mesh), kinds[0].physics.surface->spacing) : nullptr;
  const MeshPenetrationReport first = measureMeshPenetration(surfaces(), result.worldFromModel, bin, limit, binSurface.get());
  std::vector<std::string> why(result.worldFromModel.size());
  for (size_t i = 0; i < first.partBin.size(); ++i)
    if (first.partBin[i] > limit) why[i] = fmt::format("into the bin (over {:.2f} mm)", limit);
  for (const auto& [i, j, d] : first.overlaps)
    if (why[i].empty() && why[j].empty()) why[j] = fmt::format("interpenetrating (over {:.2f} mm)", limit);
  DropResult kept = result;
  kept.worldFromModel.clear();
  kept.spawnIndex.clear();
  kept.kind.clear();
  for (size_t i = 0; i < why.size(); ++i) {
    if (!why[i].empty()) {
      kept.removed.push_back({result.spawnIndex[i], why[i]});
      continue;
    }
    kept.worldFromModel.push_back(result.worldFromModel[i]);
    kept.spawnIndex.push_back(result.spawnIndex[i]);
    kept.kind.push_back(result.kind[i]);
  }
  const bool removedAny = kept.removed.size() > result.removed.size();
  result = std::move(kept);
  const MeshPenetrationReport pen = removedAny ? measureMeshPenetration(surfaces(), result.worldFromModel, bin, limit, binSurface.get()) : first;
  result.maxPenetrationParts = pen.maxPartPart;
  result.maxPenetrationBin = pen.maxPartBin;
  result.p99PenetrationParts = pen.p99PartPart;
}

// An honest pile: the top of the kept render meshes against the rim, and the count placed
// against the count asked. Warnings, or an error when the drop is strict.
static void judgePile(const std::vector<DropKind>& kinds, const BinSpec& bin, const DropSpec& spec, int asked, DropResult& result) {
  result.asked = asked;
  result.pileTop = 0;
  for (size_t i = 0; i < result.worldFromModel.size(); ++i)
    for (const Vec3f& v : kinds[result.kind[i]].physics.surface->query.mesh().positions)
      result.pileTop = std::max(result.pileTop, (result.worldFromModel[i] * v.cast<double>()).z());
  if (result.pileTop > bin.innerSize.z())
    result.warnings.push_back(fmt::format("the settled pile rises to {:.1f} mm, above the bin rim at {:.1f} mm", result.pileTop, bin.innerSize.z()));
  const int placed = static_cast<int>(result.worldFromModel.size());
  if (placed < asked)
    result.warnings.push_back(fmt::format("{} of {} bodies placed ({} removed: {})", placed, asked, asked - placed, removalSummary(result.removed)));
  for (const std::string& w : result.warnings) spdlog::warn("drop: {}", w);
  if (spec.strict && !result.warnings.empty()) throw InputError("strict drop: " + result.warnings.front());
}

// Where spawned bodies' centres may go, as the width of a grid of cells of 2 r + 1 mm: the bin's
// inner size; with funnel walls the width at the floor, where a sphere of radius r centred r
// above the floor stays clear of the leaning walls (a centre x may reach x_floor + z tan a - r / cos a).
static Vec2d spawnArea(const BinSpec& bin, double r) {
  if (bin.wallSlopeDeg <= 0) return {bin.innerSize.x(), bin.innerSize.y()};
  const double a = bin.wallSlopeDeg * 3.14159265358979323846 / 180, t = std::tan(a), inset = bin.innerSize.z() * t;
  const double shrink = 2 * (inset - r * t + r / std::cos(a) - r);
  return {bin.innerSize.x() - shrink, bin.innerSize.y() - shrink};
}

// The spawn grid: cells of the largest bounding sphere plus 1 mm, as many as fit the floor.
static std::pair<int, int> spawnGrid(double cell, const BinSpec& bin) {
  const Vec2d area = spawnArea(bin, 0.5 * (cell - 1.0));
  return {clampedCount(std::floor(area.x() / cell)), clampedCount(std::floor(area.y() / cell))};
}

void checkModelFitsBin(const Model& model, const BinSpec& bin) {
  const Vec3d size = model.bounds().size();
  // The spawn sphere about any centre is at least as wide as the box's largest side.
  if (size.allFinite() && size.maxCoeff() + 1.0 > std::min(bin.innerSize.x(), bin.innerSize.y()))
    throw InputError(fmt::format("{}: the part ({:.1f} x {:.1f} x {:.1f} mm) is larger than the bin's inner size {:.0f} x {:.0f} mm{}", model.source,
                                 size.x(), size.y(), size.z(), bin.innerSize.x(), bin.innerSize.y(),
                                 size.maxCoeff() > 3 * bin.innerSize.maxCoeff() ? " (is the part's `units` right? sizes are read as mm by default)" : ""));
}

void checkDropFits(const std::vector<DropKind>& kinds, const BinSpec& bin) {
  if (kinds.empty()) throw InputError("nothing to drop");
  double maxRadius = 0, volume = 0;
  int total = 0;
  for (const DropKind& k : kinds) {
    if (k.physics.geometry.pieces.empty()) throw InputError("the part has no collision geometry");
    maxRadius = std::max(maxRadius, principalFrame(k.physics.geometry, k.physics.density).radius);
    volume += k.count * pileVolume(k.physics.geometry);
    total += k.count;
  }
  const auto [nx, ny] = spawnGrid(2 * maxRadius + 1.0, bin);
  const std::string unitsHint = 2 * maxRadius > 3 * bin.innerSize.maxCoeff() ? " (is the part's `units` right? sizes are read as mm by default)" : "";
  if (nx < 1 || ny < 1)
    throw InputError(fmt::format("the part (bounding sphere {:.1f} mm across) is larger than the bin's inner size {:.0f} x {:.0f} mm{}", 2 * maxRadius,
                                 bin.innerSize.x(), bin.innerSize.y(), unitsHint));
  if (double(nx) * double(ny) > 1e6)
    throw InputError(fmt::format("the bin ({:.0f} x {:.0f} mm) holds over a million spawn cells of a {:.1f} mm part: are its sizes in mm?",
                                 bin.innerSize.x(), bin.innerSize.y(), 2 * maxRadius));
  const int capacity = volume > 0 ? clampedCount(total * 0.35 * bin.innerSize.prod() / volume) : 0;
  if (total > capacity)
    throw InputError(fmt::format("{} parts do not fit in a {:.0f} x {:.0f} x {:.0f} mm bin (about {} fit); lower the count or enlarge the bin{}", total,
                                 bin.innerSize.x(), bin.innerSize.y(), bin.innerSize.z(), capacity, unitsHint));
}

namespace {

// One drop in progress: a Bullet world with the static bin, one shared compound shape per kind,
// and the bodies spawned so far. Its steps (spawn a wave, settle, freeze, collect) are what
// dropMixed runs in order.
class PileSimulation {
 public:
  PileSimulation(const std::vector<DropKind>& kinds, const BinSpec& bin, const DropSpec& spec, DropResult& result)
      : kinds_(kinds), bin_(bin), spec_(spec), sim_(spec.sim), result_(result) {
    for (const DropKind& k : kinds) {
      if (!k.physics.surface) throw std::logic_error("dropMixed: a kind without its render surface");
      bodiesOf_.push_back(principalFrame(k.physics.geometry, k.physics.density));
      maxRadius_ = std::max(maxRadius_, bodiesOf_.back().radius);
    }
    cell_ = 2 * maxRadius_ + 1.0;  // spawn spacing: bounding spheres never overlap
    std::tie(nx_, ny_) = spawnGrid(cell_, bin);
    w_.world.setGravity(btVector3(0, 0, btScalar(-kGravity)));
    w_.world.getSolverInfo().m_numIterations = sim_.solverIterations;
    margin_ = sim_.margin * kUnitPerMm;
    maxSpeed_ = sim_.maxSpeed * kUnitPerMm;
    stillLin_ = sim_.settleSpeed * kUnitPerMm;
    addBin();
    if (bin.mesh) binQuery_ = std::make_unique<MeshQuery>(weldedSurface(*bin.mesh));
    for (size_t k = 0; k < kinds.size(); ++k) addKindShape(k);
  }

  int cellsPerLayer() const { return nx_ * ny_; }

  // Spawns one body per entry of `kinds` (their kind indices, in spawn order) on the grid above
  // the pile: cells in random order, as many layers as needed.
  void spawnWave(const int* kinds, int n, Rng& rng) {
    std::vector<int> cells(nx_ * ny_);
    for (int i = 0; i < nx_ * ny_; ++i) cells[i] = i;
    for (int i = nx_ * ny_ - 1; i > 0; --i) std::swap(cells[i], cells[rng.uniformInt(0, i)]);
    const double z0 = pileTop() + spec_.dropGap + maxRadius_;
    const Vec2d area = spawnArea(bin_, maxRadius_);
    const double slackX = (area.x() - nx_ * cell_) / nx_, slackY = (area.y() - ny_ * cell_) / ny_;
    // A user bin mesh may reach into the grid (a funnel's walls, a ledge): a slot whose bounding
    // sphere would touch it is passed over (the body takes the next slot; a bin of boxes never
    // does, and no draw is spent then).
    int slot = 0;
    for (int k = 0; k < n; ++k) {
      Vec3d pos;
      for (int tries = 0;; ++tries) {
        const int layer = slot / (nx_ * ny_), c = cells[slot % (nx_ * ny_)];
        ++slot;
        const int ix = c % nx_, iy = c / nx_;
        pos = Vec3d(-area.x() / 2 + (ix + 0.5) * (cell_ + slackX) + rng.uniform(-0.5, 0.5) * slackX,
                    -area.y() / 2 + (iy + 0.5) * (cell_ + slackY) + rng.uniform(-0.5, 0.5) * slackY, z0 + layer * cell_);
        if (!binQuery_ || binQuery_->distance(pos, maxRadius_ + 1) > maxRadius_ || tries > 64 * nx_ * ny_) break;
      }
      const Eigen::Quaterniond q = randomRotation(rng);
      addBody(kinds[k], pos, q);
    }
    ++result_.waves;
  }

  // Steps until a still window, or the time limit; true if settled. Settled = over a whole
  // window of settleHold seconds no part moved farther than settleSpeed * window nor turned more
  // than settleAngularSpeed * window (displacement over a window, not per-step velocities,
  // ignores one-step contact spikes that move nothing).
  bool settle(double limit) {
    double t = 0;
    windowT_ = 0;
    snapshot();
    const double dt = sim_.timeStep;
    while (t < limit && result_.simulatedSeconds < sim_.maxTime) {
      w_.world.stepSimulation(btScalar(dt), 1, btScalar(dt));
      ++result_.steps;
      t += dt;
      windowT_ += dt;
      result_.simulatedSeconds += dt;
      for (btRigidBody* b : parts_) {
        const btVector3 v = b->getLinearVelocity();
        if (v.length() > maxSpeed_) b->setLinearVelocity(v * btScalar(maxSpeed_ / v.length()));
      }
      if (windowT_ >= sim_.settleHold - 1e-9) {
        bool still = true;
        for (size_t i = 0; i < parts_.size() && still; ++i) still = stillSince(i, windowT_);
        if (still) return true;
        snapshot();
        windowT_ = 0;
      }
    }
    return false;
  }

  // Before a new wave, parts of the earlier waves that are buried, or (FreezeMode::Settled) at
  // rest, become static: a buried part cannot move in a real pile either, and a settled one is
  // held by friction against a 4 mm drop. This takes them out of the solver and its islands, so
  // each wave costs what a wave costs, not what the whole pile costs. Parts in a deep contact
  // (the solver has not pushed them apart yet) stay dynamic: freezing would freeze the overlap.
  void freeze() {
    if (sim_.freeze == FreezeMode::None) return;
    const double top = pileTop();
    std::set<const btCollisionObject*> deepContact;
    for (int m = 0; m < w_.dispatcher.getNumManifolds(); ++m) {
      const btPersistentManifold* man = w_.dispatcher.getManifoldByIndexInternal(m);
      for (int c = 0; c < man->getNumContacts(); ++c)
        if (man->getContactPoint(c).getDistance() < -0.5 * margin_) {
          deepContact.insert(man->getBody0());
          deepContact.insert(man->getBody1());
        }
    }
    for (size_t i = 0; i < parts_.size(); ++i) {
      btRigidBody* b = parts_[i];
      if (frozen_[i]) continue;
      btVector3 lo, hi;
      b->getAabb(lo, hi);
      const bool buried = double(hi.z()) / kUnitPerMm <= top - 2 * bodiesOf_[partKind_[i]].radius;
      const bool still = result_.settled || (windowT_ > 0 && stillSince(i, windowT_));
      if (!(buried || (sim_.freeze == FreezeMode::Settled && still))) continue;
      if (deepContact.count(b)) continue;
      w_.world.removeRigidBody(b);
      b->setMassProps(0, btVector3(0, 0, 0));
      b->setLinearVelocity(btVector3(0, 0, 0));
      b->setAngularVelocity(btVector3(0, 0, 0));
      b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      w_.world.addRigidBody(b);
      frozen_[i] = true;
    }
    spdlog::debug("drop: wave {}: {} of {} bodies static, {} kept dynamic by a deep contact", result_.waves,
                  std::count(frozen_.begin(), frozen_.end(), true), parts_.size(), deepContact.size());
  }

  // The poses of the bodies that ended up resting inside the bin; the others are listed as
  // removed with the reason.
  void collect() {
    for (int i = 0; i < static_cast<int>(parts_.size()); ++i) {
      const btTransform t = parts_[i]->getWorldTransform();
      const Vec3d c = Vec3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z()) / kUnitPerMm;
      std::string reason;
      if (!c.allFinite()) reason = "non-finite pose";
      else if (c.z() < 0) reason = "below the floor";
      else if (std::abs(c.x()) > bin_.innerSize.x() / 2 || std::abs(c.y()) > bin_.innerSize.y() / 2) reason = "outside the bin";
      else if (!result_.settled && windowT_ > 0 && !stillSince(i, windowT_))  // judged over the last (partial) window
        reason = "still moving";
      if (!reason.empty()) {
        result_.removed.push_back({i, reason});
        continue;
      }
      result_.worldFromModel.push_back(fromBt(t) * bodyFromModelOf_[partKind_[i]]);
      result_.spawnIndex.push_back(i);
      result_.kind.push_back(partKind_[i]);
    }
  }

 private:
  // Static bin: boxes keep their margin inside, so the walls are exact; a user mesh becomes a
  // BVH triangle mesh shape.
  void addBin() {
    std::unique_ptr<btCollisionShape> binShape;
    if (bin_.mesh) {
      auto tm = std::make_unique<btTriangleMesh>();
      for (const auto& partMesh : bin_.mesh->parts)
        for (const auto& t : partMesh.mesh.triangles)
          tm->addTriangle(toBt(partMesh.mesh.positions[t[0]].cast<double>() * kUnitPerMm), toBt(partMesh.mesh.positions[t[1]].cast<double>() * kUnitPerMm),
                          toBt(partMesh.mesh.positions[t[2]].cast<double>() * kUnitPerMm));
      auto shape = std::make_unique<btBvhTriangleMeshShape>(tm.get(), true);
      shape->setMargin(btScalar(margin_));
      binShape = std::move(shape);
      w_.meshes.push_back(std::move(tm));
    } else {
      binShape = std::make_unique<btCompoundShape>();
    }
    for (const BoxPiece& b : bin_.mesh ? std::vector<BoxPiece>{} : binBoxes(bin_)) {
      auto box = std::make_unique<btBoxShape>(toBt(b.halfExtents * kUnitPerMm));
      box->setMargin(btScalar(margin_));
      box->initializePolyhedralFeatures();
      btTransform t;
      t.setIdentity();
      t.setOrigin(toBt(b.center * kUnitPerMm));
      t.setBasis(btMatrix3x3(btScalar(b.rotation(0, 0)), btScalar(b.rotation(0, 1)), btScalar(b.rotation(0, 2)), btScalar(b.rotation(1, 0)),
                             btScalar(b.rotation(1, 1)), btScalar(b.rotation(1, 2)), btScalar(b.rotation(2, 0)), btScalar(b.rotation(2, 1)),
                             btScalar(b.rotation(2, 2))));
      static_cast<btCompoundShape*>(binShape.get())->addChildShape(t, box.get());
      w_.shapes.push_back(std::move(box));
    }
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, binShape.get());
    ci.m_friction = btScalar(bin_.friction);
    ci.m_restitution = btScalar(bin_.restitution);
    auto body = std::make_unique<btRigidBody>(ci);
    w_.world.addRigidBody(body.get());
    w_.bodies.push_back(std::move(body));
    w_.shapes.push_back(std::move(binShape));
  }

  // Kind k's shared shape: its convex pieces in the body (principal) frame, cm.
  void addKindShape(size_t k) {
    auto partShape = std::make_unique<btCompoundShape>();
    const Rigid3d bodyFromModel = bodiesOf_[k].modelFromBody.inverse(Eigen::Isometry);
    for (const auto& piece : kinds_[k].physics.geometry.pieces) {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& p : piece.points) hull->addPoint(toBt((bodyFromModel * p) * kUnitPerMm), false);
      hull->recalcLocalAabb();
      hull->setMargin(btScalar(margin_));
      // Polyhedral contact clipping: a face resting on a face gets a full contact manifold in one
      // step instead of one GJK point per step, which is what makes flat parts rock and never rest.
      hull->initializePolyhedralFeatures();
      btTransform t;
      t.setIdentity();
      partShape->addChildShape(t, hull.get());
      w_.shapes.push_back(std::move(hull));
    }
    shapeOf_.push_back(partShape.get());
    w_.shapes.push_back(std::move(partShape));
    inertiaOf_.push_back(toBt(bodiesOf_[k].inertia));
    bodyFromModelOf_.push_back(bodyFromModel);
  }

  void addBody(int kind, const Vec3d& pos, const Eigen::Quaterniond& q) {
    const PartBody& pb = bodiesOf_[kind];
    const PartPhysics& part = kinds_[kind].physics;
    btTransform start(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())), toBt(pos * kUnitPerMm));
    auto motion = std::make_unique<btDefaultMotionState>(start);
    btRigidBody::btRigidBodyConstructionInfo ci(btScalar(pb.mass), motion.get(), shapeOf_[kind], inertiaOf_[kind]);
    ci.m_friction = btScalar(part.friction);
    ci.m_rollingFriction = btScalar(0.0);
    ci.m_restitution = btScalar(part.restitution);
    ci.m_linearDamping = btScalar(sim_.linearDamping);
    ci.m_angularDamping = btScalar(sim_.angularDamping);
    ci.m_linearSleepingThreshold = btScalar(stillLin_);
    ci.m_angularSleepingThreshold = btScalar(sim_.settleAngularSpeed);
    auto body = std::make_unique<btRigidBody>(ci);
    // CCD for thin parts: a sphere inside the part sweeps each step's motion.
    body->setCcdMotionThreshold(btScalar(pb.minHalfExtent * kUnitPerMm));
    body->setCcdSweptSphereRadius(btScalar(0.8 * pb.minHalfExtent * kUnitPerMm));
    w_.world.addRigidBody(body.get());
    parts_.push_back(body.get());
    partKind_.push_back(kind);
    frozen_.push_back(false);
    w_.motions.push_back(std::move(motion));
    w_.bodies.push_back(std::move(body));
  }

  double pileTop() const {
    double top = 0;
    for (btRigidBody* b : parts_) {
      btVector3 lo, hi;
      b->getAabb(lo, hi);
      top = std::max(top, double(hi.z()) / kUnitPerMm);
    }
    return top;
  }
  void snapshot() {
    windowStart_.resize(parts_.size());
    for (size_t i = 0; i < parts_.size(); ++i) windowStart_[i] = parts_[i]->getWorldTransform();
  }
  bool stillSince(size_t i, double window) const {
    const btTransform& a = windowStart_[i];
    const btTransform& b = parts_[i]->getWorldTransform();
    return (b.getOrigin() - a.getOrigin()).length() <= stillLin_ * window &&
           a.getRotation().angleShortestPath(b.getRotation()) <= sim_.settleAngularSpeed * window;
  }

  const std::vector<DropKind>& kinds_;
  const BinSpec& bin_;
  const DropSpec& spec_;
  const SimulationParams& sim_;
  DropResult& result_;
  std::vector<PartBody> bodiesOf_;
  double maxRadius_ = 0, cell_ = 0, margin_ = 0, maxSpeed_ = 0, stillLin_ = 0, windowT_ = 0;
  int nx_ = 0, ny_ = 0;
  std::unique_ptr<MeshQuery> binQuery_;  // a user bin mesh, for spawn slots clear of it
  World w_;
  std::vector<btCompoundShape*> shapeOf_;
  std::vector<btVector3> inertiaOf_;
  std::vector<Rigid3d> bodyFromModelOf_;
  std::vector<btRigidBody*> parts_;
  std::vector<int> partKind_;
  std::vector<bool> frozen_;
  std::vector<btTransform> windowStart_;
};

}  // namespace

DropResult dropMixed(const std::vector<DropKind>& kinds, const BinSpec& bin, const DropSpec& spec) {
  const auto wall0 = std::chrono::steady_clock::now();
  checkDropFits(kinds, bin);
  DropResult result;
  PileSimulation pile(kinds, bin, spec, result);
  Rng rng(spec.seed);
  // Spawn order of the kinds: shuffled when there are several (one kind draws nothing here, so
  // dropParts keeps its draws).
  std::vector<int> kindOrder;
  for (size_t k = 0; k < kinds.size(); ++k) kindOrder.insert(kindOrder.end(), kinds[k].count, static_cast<int>(k));
  if (kinds.size() > 1)
    for (int i = static_cast<int>(kindOrder.size()) - 1; i > 0; --i) std::swap(kindOrder[i], kindOrder[rng.uniformInt(0, i)]);
  const int total = static_cast<int>(kindOrder.size());
  const int waveSize = spec.waveSize > 0 ? spec.waveSize : pile.cellsPerLayer();
  for (int spawned = 0; spawned < total;) {
    if (result.waves > 0) pile.freeze();
    const int n = std::min(waveSize, total - spawned);
    pile.spawnWave(kindOrder.data() + spawned, n, rng);
    spawned += n;
    result.settled = pile.settle(spec.sim.waveMaxTime);
    if (result.simulatedSeconds >= spec.sim.maxTime) break;
  }
  if (!result.settled && result.simulatedSeconds < spec.sim.maxTime) result.settled = pile.settle(spec.sim.maxTime - result.simulatedSeconds);
  pile.collect();
  const auto check0 = std::chrono::steady_clock::now();
  removeInterpenetrating(kinds, bin, spec.sim.maxPenetration, result);
  result.checkSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - check0).count();
  judgePile(kinds, bin, spec, total, result);
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace binsynth
