// The capillary bridge inside the simulation: birth at D_birth, pull until D_rupt, then gone
// (test C-2 driven through the pair kernel and the neighbour list).
#include <gtest/gtest.h>

#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

struct QuasiStatic {
  Simulation sim;
  explicit QuasiStatic(const Scene& s) : sim(make(s)) {}
  // Places particle 1 at surface gap s from particle 0 (both fixed) and returns the force on 0.
  double force_at(double gap) {
    sim.particles().position[1] = Vec3(2e-3 + gap, 0, 0);
    sim.step();
    return sim.particles().force[0].x();  // > 0: pulled towards particle 1
  }
};

Scene bridged_pair(bool with_walls_far_away = false) {
  Scene s = bare_scene(material(6e10, 0.25, 2460, 0.9), 1e-8);
  LiquidSettings wet;
  wet.properties.surface_tension = 0.073;
  s.liquid = wet;
  s.skin = 2e-5;
  ExplicitParticle a = sphere(Vec3::Zero(), Vec3::Zero(), 1e-3),
                   b = sphere(Vec3(2.5e-3, 0, 0), Vec3::Zero(), 1e-3);
  a.fixed = b.fixed = true;
  s.particles = {a, b};
  if (with_walls_far_away) s.planes.push_back(PlaneWall{Vec3(0, -1, 0), Vec3::UnitY(), Vec3::Zero(), true});
  return s;
}

TEST(WetPair, BridgeFormsAtBirthDistancePullsUntilRuptureThenVanishes) {
  QuasiStatic q(bridged_pair());
  for (double gap = 0.5e-3; gap > 0.0141e-3; gap -= 1e-6) ASSERT_EQ(q.force_at(gap), 0.0) << gap;
  EXPECT_GT(q.force_at(0.0139e-3), 0.0);
  EXPECT_NEAR(q.force_at(0.014e-3), 3.33324e-4, 1e-4 * 3.33324e-4);
  EXPECT_NEAR(q.force_at(0.0), 4.01361e-4, 1e-4 * 4.01361e-4);
  EXPECT_NEAR(q.force_at(0.05e-3), 2.08550e-4, 1e-4 * 2.08550e-4);
  EXPECT_NEAR(q.force_at(0.1e-3), 1.12188e-4, 1e-4 * 1.12188e-4);
  EXPECT_NEAR(q.force_at(0.2030e-3), 3.895e-5, 1e-3 * 3.895e-5);
  EXPECT_EQ(q.force_at(0.2032e-3), 0.0);
  EXPECT_EQ(q.force_at(0.1e-3), 0.0);  // gone for good until it comes within D_birth again
  EXPECT_GT(q.force_at(0.01e-3), 0.0);
}

TEST(WetPair, OverlappingBridgedPairFeelsTheContactValue) {
  QuasiStatic q(bridged_pair());
  q.force_at(0.0);
  // Hertz pushes, the bridge pulls with its s = 0 value (C-3).
  const double overlap = 1e-7;
  const double hertz = 4.0 / 3.0 * 3.2e10 * std::sqrt(0.5e-3) * std::pow(overlap, 1.5);
  EXPECT_NEAR(q.force_at(-overlap), 4.01361e-4 - hertz, 1e-4 * 4.01361e-4);
}

TEST(WetPair, DryWallsCarryNoBridge) {
  Scene s = bridged_pair(true);
  s.planes[0].bridges = false;
  s.particles[0].position = Vec3(0, -1 + 1e-3 + 5e-6, 0);  // inside the grain's own film, 7 um
  Simulation sim = make(s);
  sim.step();
  EXPECT_EQ(sim.particles().force[0].y(), 0.0);
  s.planes[0].bridges = true;
  Simulation wet = make(s);
  wet.step();
  EXPECT_LT(wet.particles().force[0].y(), 0.0);  // pulled towards the wall
}

}  // namespace
}  // namespace grainbridge::dem
