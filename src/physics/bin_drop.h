#pragma once
// Drops N copies of a part into a static bin with Bullet until they settle, in waves just
// above the current pile. Knows nothing about rendering: it returns poses.
//
// Units: Bullet runs in centimetres (1 unit = 10 mm). In metres 2-4 cm parts sit in Bullet's
// default tolerances (0.04 units margin, 0.8 units/s sleeping thresholds) and piles jitter; in
// cm the solver's tolerances are proportionate. Gravity, margins (0.2 mm), CCD radii and settle
// thresholds are converted from mm accordingly. See docs/physics.md for every choice.
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "assets/triangle_mesh.h"
#include "physics/bin_spec.h"
#include "physics/collision_geometry.h"
#include "physics/part_surface.h"

namespace binsynth {

struct PartPhysics {
  CollisionGeometry geometry;
  std::shared_ptr<const PartSurface> surface;  // the render mesh: what the penetration check measures
  double friction = 0.5;
  double restitution = 0.05;
  double density = 1.05;  // g/cm^3 (ABS)
};

enum class FreezeMode { None, Buried, Settled };

struct SimulationParams {
  double timeStep = 1.0 / 240.0;   // s
  int solverIterations = 20;
  double maxTime = 20.0;           // s simulated, over all waves
  double waveMaxTime = 1.0;        // s simulated per wave before the next wave is spawned anyway
  double margin = 0.2;             // mm, collision margin (hulls are inflated by it)
  double settleSpeed = 5.0;        // mm/s: "still" below this linear speed ...
  double settleAngularSpeed = 0.2; // rad/s ... and this angular speed
  double settleHold = 0.25;        // s: the window over which every part must stay still
  double linearDamping = 0.6;      // fraction of velocity lost per second (Bullet damping)
  double angularDamping = 0.8;
  double maxSpeed = 1500.0;        // mm/s cap: no part can be ejected at tunnelling speed
  double maxPenetration = 0.5;     // mm: parts whose render meshes overlap more than this are removed and reported
  FreezeMode freeze = FreezeMode::Settled;  // what becomes static before each new wave (see bin_drop.cpp)
};

struct DropSpec {
  int count = 30;
  int waveSize = 0;           // 0 = one layer of the spawn grid
  double dropGap = 4.0;       // mm between the pile top (or floor) and the lowest spawned part
  uint64_t seed = 1;          // stream for spawn positions and orientations
  bool strict = false;        // a pile above the rim, or fewer parts than asked, is an error (else a warning)
  SimulationParams sim;
};

struct RemovedPart {
  int spawnIndex = 0;
  std::string reason;  // "outside the bin", "below the floor", "still moving", "non-finite pose"
};

struct DropResult {
  std::vector<Rigid3d> worldFromModel;  // settled parts (mm), in spawn order of the kept parts
  std::vector<int> spawnIndex;          // spawn index of each kept part
  std::vector<int> kind;                // dropMixed: kind index of each kept part (0 for dropParts)
  std::vector<RemovedPart> removed;
  bool settled = false;                 // the last settle test passed before maxTime
  int waves = 0;
  int64_t steps = 0;
  double simulatedSeconds = 0;
  double wallSeconds = 0;
  double checkSeconds = 0;              // of wallSeconds, the render-mesh penetration check
  double maxPenetrationParts = 0;       // mm, on the posed render meshes (mesh_penetration.h)
  double maxPenetrationBin = 0;         // mm
  double p99PenetrationParts = 0;       // mm, over close pairs
  double pileTop = 0;                   // mm above the floor, highest render-mesh point of a kept part
  int asked = 0;                        // bodies asked for (all kinds)
  std::vector<std::string> warnings;    // pile above the rim, fewer placed than asked
};

// Throws InputError for impossible requests (part larger than the bin, more parts than fit).
DropResult dropParts(const PartPhysics& part, const BinSpec& bin, const DropSpec& spec);

// Throws InputError when the kinds cannot be dropped into the bin: the largest is wider than the
// bin, or the count exceeds what fits (a random loose packing fills 35 % of the bin with the
// parts' convex hulls). dropMixed checks this first; jobs check it before they
// write anything.
struct DropKind;
void checkDropFits(const std::vector<DropKind>& kinds, const BinSpec& bin);
// The cheap part of it from the model's box alone, before any collision geometry is built.
void checkModelFitsBin(const Model& model, const BinSpec& bin);

// Several kinds of bodies in one pile (the parts plus distractor objects): `count` of each,
// spawned in an order shuffled from spec.seed; spec.count is ignored. With one kind this is
// dropParts exactly (same draws, same poses).
struct DropKind {
  PartPhysics physics;
  int count = 0;
};
DropResult dropMixed(const std::vector<DropKind>& kinds, const BinSpec& bin, const DropSpec& spec);

// Names removal reasons with their counts: "9 interpenetrating (over 0.50 mm), 4 outside the bin".
std::string removalSummary(const std::vector<RemovedPart>& removed);


}  // namespace binsynth
