// The automatic time step respects the stability limit of EPSD's rolling spring and damper. With
// rolling friction and damping of order one that limit lies far below the Rayleigh time, and at
// the Rayleigh step the rolling torque books several times the energy the bed loses.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "dem/scene/scene.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

Material rough(double rolling_friction, double rolling_damping, RollingModel model = RollingModel::epsd) {
  Material m = material(1e7, 0.25, 2460, 0.9, 0.5, rolling_friction, model);
  m.rolling_damping = rolling_damping;
  return m;
}

// 300 soft beads settling in a 40 mm drum; the walls are of the beads' material.
Scene rough_drum(double rolling_friction, double rolling_damping) {
  Scene s = soft_drum_scene({0.02, 0.006, 4, 0.1, 15.0, 300, 3});
  s.material = rough(rolling_friction, rolling_damping);
  return s;
}

// The limit worked out by hand for the smallest bead (r = 0.95 mm) on a wall of its own material,
// the tighter of its contacts: k_r = 2.25 mu_r^2 r^2 k_n turns the bead (I = 0.4 m r^2) at
// omega_r = omega_n sqrt(2.25 mu_r^2 r^2 m / I), and the damper 2 eta_r sqrt(1.4 m r^2 k_r) has the
// damping ratio zeta = eta_r sqrt(1.4 / 0.4). Omega_n is the Rayleigh time's.
double wall_rolling_limit(const Scene& s, double mu_r, double eta_r) {
  const double zeta = eta_r * std::sqrt(3.5);
  return s.rayleigh_time() * std::sqrt(0.4 / 2.25) / mu_r * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

TEST(RollingTimeStep, AutoStepOfARoughDampedBedKeepsWithinTheRollingLimit) {
  const Scene s = rough_drum(1.0, 1.0);
  const double limit = wall_rolling_limit(s, 1.0, 1.0);
  EXPECT_NEAR(limit / s.rayleigh_time(), 0.1056, 1e-4);
  EXPECT_NEAR(s.rolling_time_limit(), limit, 1e-12 * limit);
  EXPECT_DOUBLE_EQ(s.time_step(), s.time.rayleigh_fraction * limit);  // 0.021 Rayleigh times, not 0.2
}

TEST(RollingTimeStep, SmallRollingFrictionOrEpsd2LeavesTheRayleighStep) {
  Scene s = rough_drum(0.1, 1.0);  // limit 1.06 t_R
  EXPECT_GT(s.rolling_time_limit(), s.rayleigh_time());
  EXPECT_DOUBLE_EQ(s.time_step(), s.time.rayleigh_fraction * s.rayleigh_time());
  s.material = rough(1.0, 1.0, RollingModel::epsd2);
  EXPECT_TRUE(std::isinf(s.rolling_time_limit()));
  EXPECT_DOUBLE_EQ(s.time_step(), s.time.rayleigh_fraction * s.rayleigh_time());
  s.material = rough(0.0, 1.0);  // rolling resistance off
  EXPECT_TRUE(std::isinf(s.rolling_time_limit()));
}

// With Hooke's fixed k_n the limit is (sqrt(1 + zeta^2) - zeta) / omega_r itself, here the wall's:
// omega_r^2 = 2.25 mu_r^2 r^2 k / (0.4 m r^2); undamped 1 / omega_r.
TEST(RollingTimeStep, HookeGivesOneOverTheRollingFrequency) {
  Scene s = rough_drum(1.0, 0.0);
  s.contact.normal = NormalModel::hooke;
  s.contact.stiffness = 1000.0;
  const double r = s.min_radius(), m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2460.0;
  const double omega_r = std::sqrt(2.25 * r * r * 1000.0 / (0.4 * m * r * r));
  EXPECT_NEAR(s.rolling_time_limit(), 1.0 / omega_r, 1e-12 / omega_r);
  EXPECT_LT(s.rolling_time_limit(), s.hooke_time_limit());
  EXPECT_DOUBLE_EQ(s.time_step(), s.time.rayleigh_fraction / omega_r);
  s.material.rolling_damping = 1.0;
  const double zeta = std::sqrt(3.5);
  EXPECT_NEAR(s.rolling_time_limit(), (std::sqrt(1.0 + zeta * zeta) - zeta) / omega_r, 1e-12 / omega_r);
}

// The settling bed at the derived step (0.021 t_R) closes its energy balance; at the Rayleigh step
// (0.2 t_R, twice the rolling limit) the rolling loss came to 4.4 times the energy dissipated.
TEST(RollingTimeStep, ARoughDampedBedClosesItsEnergyBalanceAtTheDerivedStep) {
  const Scene s = rough_drum(1.0, 1.0);
  Simulation sim = make(s);
  sim.advance(static_cast<std::int64_t>(std::llround(0.08 / sim.time_step())));
  const auto e = sim.energy();
  const ContactLosses& l = e.losses;
  std::cout << "dt = " << sim.time_step() / s.rayleigh_time() << " t_R: dissipated " << e.dissipated
            << " J: rolling " << l.rolling << ", residual " << e.residual << "\n";
  ASSERT_GT(e.dissipated, 0.0);
  EXPECT_GT(l.rolling, 0.0);
  EXPECT_LT(l.rolling, 0.5 * e.dissipated);
  EXPECT_LT(std::abs(e.residual), 0.05 * l.total());
}

std::string rough_pair(const std::string& model, const std::string& step) {
  return "name = \"rough\"\n[material]\nyoungs_modulus = 1.0e7\nrolling_friction = 1.0\nrolling_damping = "
         "1.0\n"
         "rolling_model = \"" +
         model +
         "\"\n[[particles.list]]\nposition = [0.0, 0.0, 0.0]\nradius = 1.0e-3\n"
         "[[particles.list]]\nposition = [2.001e-3, 0.0, 0.0]\nradius = 1.0e-3\n"
         "[time]\nstep = " +
         step + "\nduration = 1e-3\n";
}

// t_R = 8.49e-5 s for r = 1 mm; the rolling limit is 0.106 of it, 9.0e-6 s.
TEST(RollingTimeStep, AnExplicitStepAboveTheRollingLimitIsRefused) {
  try {
    parse_scene_text(rough_pair("epsd", "2.0e-5"), "rough.toml");
    FAIL() << "a step above the rolling limit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rolling stability limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time.step"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(parse_scene_text(rough_pair("epsd", "8.0e-6"), "rough.toml"));
  EXPECT_NO_THROW(parse_scene_text(rough_pair("epsd2", "2.0e-5"), "rough.toml"));
}

}  // namespace
}  // namespace grainbridge::dem
