// The instability guard stops a run and names the particle, the step and the time.
#include <gtest/gtest.h>

#include <limits>

#include "dem/scene/overlap_guard.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

TEST(InstabilityGuard, ExcessiveOverlapStopsTheRunNamingTheParticle) {
  Scene s = pair_impact(material(6e10, 0.25, 2460, 0.9), 1e-3, 50.0, 1e-8);  // 100 m/s: about 9 % overlap
  s.max_overlap_ratio = 0.05;
  Simulation sim = make(s);
  sim.advance(1000);
  ASSERT_TRUE(sim.instability());
  EXPECT_EQ(sim.instability()->particle_id, 0);
  EXPECT_NE(sim.instability()->reason.find("max_overlap_ratio"), std::string::npos);
  EXPECT_EQ(sim.instability()->step, sim.steps());
  EXPECT_LT(sim.steps(), 1000);
}

// Grains too soft for the contact law at the scene's own impact speed (E = 1e4 Pa meeting at 1 m/s
// overlap by about the radius): the derived guard is held at its cap, and the stop names that
// cause, not the time step; the same limit given in [guard] keeps the message it had.
TEST(InstabilityGuard, AStopAtTheCappedDerivedLimitNamesTheSoftGrains) {
  Scene s = pair_impact(material(1e4, 0.25, 2460, 0.9), 1e-3, 0.5, 1e-5);
  const OverlapEstimate e = expected_overlap(s);
  ASSERT_TRUE(e.capped());
  s.max_overlap_ratio = e.limit;  // what parse_scene derives without the key
  Simulation sim = make(s);
  sim.advance(1000);
  ASSERT_TRUE(sim.instability());
  const std::string& reason = sim.instability()->reason;
  EXPECT_NE(reason.find("exceeds max_overlap_ratio 0.5"), std::string::npos) << reason;
  EXPECT_NE(reason.find("the grains are too soft for the small-strain contact law at this impact speed"),
            std::string::npos)
      << reason;
  EXPECT_NE(reason.find("set [guard] max_overlap_ratio"), std::string::npos) << reason;
  EXPECT_EQ(reason.find("time step too large"), std::string::npos) << reason;

  s.max_overlap_ratio_given = true;
  Simulation given = make(s);
  given.advance(1000);
  ASSERT_TRUE(given.instability());
  EXPECT_NE(given.instability()->reason.find("time step too large"), std::string::npos);
  EXPECT_EQ(given.instability()->reason.find("too soft"), std::string::npos);
}

TEST(InstabilityGuard, ParticleLeavingTheDrumStopsTheRun) {
  Scene s = bare_scene(material(1e7, 0.25, 2460, 0.9), 1e-5);
  DrumSettings d;
  d.walls.radius = 0.02;
  d.walls.depth = 0.005;
  s.drum = d;
  s.particles.push_back(sphere(Vec3(0, 0, 0.0025), Vec3::Zero(), 1e-3));
  s.particles.push_back(sphere(Vec3(0.01, 0, 0.0025), Vec3(0, 0, 1000.0), 1e-3));  // through the end plate
  Simulation sim = make(s);
  sim.advance(100);
  ASSERT_TRUE(sim.instability());
  EXPECT_EQ(sim.instability()->particle_id, 1);
  EXPECT_NE(sim.instability()->reason.find("left the domain"), std::string::npos);
}

TEST(InstabilityGuard, NonFiniteVelocityStopsTheRun) {
  Scene s = bare_scene(material(1e7, 0.25, 2460, 0.9), 1e-5);
  s.particles.push_back(sphere(Vec3::Zero(), Vec3::Zero(), 1e-3));
  s.particles.push_back(sphere(Vec3(0.1, 0, 0), Vec3::Zero(), 1e-3));
  Simulation sim = make(s);
  sim.particles().velocity[1].x() = std::numeric_limits<double>::quiet_NaN();
  sim.step();
  ASSERT_TRUE(sim.instability());
  EXPECT_EQ(sim.instability()->particle_id, 1);
  EXPECT_NE(sim.instability()->reason.find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace grainbridge::dem
