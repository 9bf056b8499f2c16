// The automatic time step respects the stability limit of the explicit lubrication damper.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "common/error.hpp"
#include "dem/contact/lubrication.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::dem {
namespace {

std::string viscous_pair(double youngs_modulus, double viscosity, const std::string& step) {
  return "name = \"viscous\"\n[material]\nyoungs_modulus = " + std::to_string(youngs_modulus) +
         "\npoisson_ratio = 0.25\ndensity = 2460.0\nrestitution = 0.9\n"
         "[[particles.list]]\nposition = [0.0, 0.0, 0.0]\nradius = 1.0e-3\n"
         "[[particles.list]]\nposition = [2.001e-3, 0.0, 0.0]\nradius = 1.0e-3\n"
         "[liquid]\nsurface_tension = 0.073\nviscosity = " +
         std::to_string(viscosity) + "\n[time]\nstep = " + step + "\nduration = 1e-3\n";
}

TEST(AutomaticTimeStep, AutoStepFollowsTheViscousLimitOnSoftGrains) {
  const Scene s = parse_scene_text(viscous_pair(1e6, 1.0, "\"auto\""), "viscous.toml");
  // 2 m*/c_n at the minimum gap for an equal pair: m* = m/2, R* = r/2, s_min = 1e-3 R*.
  const double r = 1e-3, m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2460.0;
  const double limit = s.lubrication_time_limit();
  EXPECT_LT(limit, s.rayleigh_time());
  const double normal_bound =
      2.0 * (0.5 * m) / (6.0 * std::numbers::pi * 1.0 * (0.5 * r) * (0.5 * r) / (1e-3 * 0.5 * r));
  EXPECT_NEAR(limit, normal_bound, 1e-12 * limit);  // the normal squeeze term binds at s_min = 1e-3 R*
  EXPECT_DOUBLE_EQ(s.time_step(), s.time.rayleigh_fraction * limit);
}

TEST(AutomaticTimeStep, WaterOnGlassLeavesTheRayleighStep) {
  const Scene s = parse_scene_text(viscous_pair(6e10, 8.9e-4, "\"auto\""), "water.toml");
  EXPECT_GT(s.lubrication_time_limit(), s.rayleigh_time());
  EXPECT_DOUBLE_EQ(s.time_step(), s.time.rayleigh_fraction * s.rayleigh_time());
}

TEST(AutomaticTimeStep, AnExplicitStepAboveTheLimitIsRefused) {
  try {
    parse_scene_text(viscous_pair(1e6, 1.0, "2.0e-5"), "viscous.toml");
    FAIL() << "a step above the lubrication limit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lubrication stability limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time.step"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace grainbridge::dem
