#pragma once
// Physics test helpers: a part type ready to drop, and the hard parts that
// scripts/make_parts.py writes into the build tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "assets/model_loader.h"
#include "assets/primitives.h"
#include "physics/bin_drop.h"

namespace binsynth {

inline Model boxModel(const Vec3d& size) {
  Model m;
  m.source = "box";
  m.parts.push_back({makeBox(size), -1});
  return m;
}

inline PartPhysics physicsOf(const Model& m, CollisionMethod method = CollisionMethod::Auto, const std::filesystem::path& cache = {}) {
  PartPhysics p;
  p.surface = makePartSurface(m);
  p.geometry = buildCollisionGeometry(m, *p.surface, method, {}, cache);
  return p;
}

// Drops twice with the same spec and returns the first drop after checking both give the same
// poses, bit for bit.
inline DropResult dropTwiceSame(const PartPhysics& p, const BinSpec& bin, const DropSpec& spec) {
  const DropResult a = dropParts(p, bin, spec), b = dropParts(p, bin, spec);
  EXPECT_EQ(a.worldFromModel.size(), b.worldFromModel.size());
  for (size_t i = 0; i < std::min(a.worldFromModel.size(), b.worldFromModel.size()); ++i)
    EXPECT_EQ(a.worldFromModel[i].matrix(), b.worldFromModel[i].matrix()) << i;
  EXPECT_EQ(a.maxPenetrationParts, b.maxPenetrationParts);
  return a;
}

#ifdef BINSYNTH_TEST_PARTS
inline std::filesystem::path hardPartPath(const std::string& name) { return std::filesystem::path(BINSYNTH_TEST_PARTS) / (name + ".ply"); }
#endif

}  // namespace binsynth
