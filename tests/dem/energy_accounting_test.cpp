// energy.csv's losses, each accumulated where it happens, against exact values for one impact,
// and their sum against E(0) + wall work - E(t) on a wet drum: the residual is what no loss
// accounts for, and it shows a term left out of the accounting.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

constexpr double r1 = 1e-3;

// A head-on frictionless impact at restitution e: the normal damping takes (1 - e^2) of the
// relative kinetic energy 1/2 m* v^2, and nothing else dissipates.
TEST(EnergyAccounting, NormalDampingTakesWhatRestitutionSays) {
  const Material m = material(1e8, 0.25, 2460, 0.5);
  const double speed = 0.5;
  Simulation sim = make(pair_impact(m, r1, speed, 2e-8));
  const auto e0 = sim.energy();
  record_impact(sim, pair_overlap);
  for (int k = 0; k < 10; ++k) sim.step();
  const auto e = sim.energy();
  const double mass = 2460 * 4.0 / 3.0 * std::numbers::pi * r1 * r1 * r1;
  const double kinetic = 2 * 0.5 * mass * speed * speed;
  EXPECT_NEAR(e0.kinetic_translational, kinetic, 1e-12 * kinetic);
  const double lost = kinetic * (1.0 - 0.25);  // e = 0.5 is exact for Hertz with this damping
  EXPECT_NEAR(e.losses.normal_damping, lost, 0.01 * lost);
  EXPECT_NEAR(e.dissipated, lost, 0.01 * lost);
  EXPECT_LT(std::abs(e.residual), 1e-3 * lost);
  EXPECT_EQ(e.losses.tangential, 0.0);
  EXPECT_EQ(e.losses.rolling, 0.0);
}

// A sliding sphere on a plane: friction takes the kinetic energy lost until rolling starts,
// 1/2 m v0^2 - 1/2 (m + I / r^2) (5/7 v0)^2 = 2/7 (1/2 m v0^2).
TEST(EnergyAccounting, SlidingFrictionTakesTwoSeventhsOfTheKineticEnergy) {
  const Material m = material(6e8, 0.25, 2460, 0.9, 0.5);
  const double mass = 2460 * 4.0 / 3.0 * std::numbers::pi * r1 * r1 * r1;
  const double static_overlap =
      std::pow(3.0 * mass * 9.81 / (4.0 * effective_youngs_modulus(m, m) * std::sqrt(r1)), 2.0 / 3.0);
  Scene s = bare_scene(m, 0.2 * rayleigh_time(r1, m));
  s.gravity = Vec3(0, -9.81, 0);
  s.planes.push_back(PlaneWall{});
  s.particles.push_back(sphere(Vec3(0, r1 - static_overlap, 0), Vec3(0.1, 0, 0), r1));
  Simulation sim = make(s);
  sim.advance(static_cast<std::int64_t>(0.02 / sim.time_step()));  // rolling from 5.8 ms on
  const auto e = sim.energy();
  const double lost = 2.0 / 7.0 * 0.5 * mass * 0.01;
  EXPECT_NEAR(e.losses.tangential, lost, 0.01 * lost);
  EXPECT_LT(std::abs(e.residual), 0.02 * lost);
}

// The soft wet drum settling and turning: bridges form and break, contacts slide and roll, the
// walls do work. What the losses leave over is the integrator's: it evaluates the velocity-
// dependent forces (damping, friction) at the half-step velocities, so their work is first order
// in dt, and the residual halves with the step (12 % of the losses at 0.2 t_R, 6 % at 0.1, 3 % at
// 0.05). Leaving any one of the main terms out of the accounting makes the residual several times
// larger.
TEST(EnergyAccounting, TheLossesCloseAWetDrumsBalanceToFirstOrderInTheStep) {
  const auto run = [](double rayleigh_fraction) {
    Scene s = soft_drum_scene({0.02, 0.006, 4, 0.15, 15.0, 300, 3});
    s.time.rayleigh_fraction = rayleigh_fraction;
    LiquidSettings wet;
    wet.properties.surface_tension = 0.073;
    s.liquid = wet;
    Simulation sim = make(s);
    sim.advance(static_cast<std::int64_t>(std::llround(0.35 / sim.time_step())));
    const auto e = sim.energy();
    const ContactLosses& l = e.losses;
    std::cout << "dt = " << rayleigh_fraction << " t_R: dissipated " << e.dissipated << " J: normal "
              << l.normal_damping << ", tangential " << l.tangential << ", rolling " << l.rolling
              << ", bridge formation " << l.bridge_formation << ", residual " << e.residual << ", wall work "
              << e.wall_work << "\n";
    return e;
  };
  const auto coarse = run(0.1), fine = run(0.05);
  ASSERT_GT(fine.wall_work, 0.0);
  ASSERT_GT(fine.losses.bridge_formation, 0.0);
  EXPECT_LT(std::abs(coarse.residual), 0.1 * coarse.losses.total());
  EXPECT_LT(std::abs(fine.residual), 0.05 * fine.losses.total());
  EXPECT_NEAR(fine.residual / coarse.residual, 0.5, 0.1);  // first order in dt
  const ContactLosses& l = fine.losses;
  EXPECT_GT(std::abs(fine.residual + l.normal_damping), 5.0 * std::abs(fine.residual));
  EXPECT_GT(std::abs(fine.residual + l.tangential), 5.0 * std::abs(fine.residual));
  EXPECT_GT(std::abs(fine.residual + l.bridge_formation), 2.0 * std::abs(fine.residual));
}

}  // namespace
}  // namespace grainbridge::dem
