// The automatic time step respects the stability limit of the explicit lubrication damper, and
// check names the limit that set it.
#include <gtest/gtest.h>

#include <numbers>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "dem/contact/lubrication.hpp"
#include "dem/scene/scene.hpp"
#include "dem/simulation/run.hpp"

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

// check's time_step line, e.g. "time_step = 1.97e-07  # s = 0.00077 Rayleigh times, 0.1
// (rayleigh_fraction) x the lubrication limit 1.97e-06 s (...), shorter than the Rayleigh time".
std::string derived_line(const Scene& s, const std::string& key) {
  std::ostringstream out;
  print_derived_numbers(s, out);
  std::istringstream lines(out.str());
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with(key + " = ")) return line;
  return "";
}

std::string time_step_line(const Scene& s) { return derived_line(s, "time_step"); }

// 1e-3 s at 3e-7 s a step is 3333.3 steps: the run takes 3334, and check had printed
// particle_steps = 6666.67 for the two beads beside steps = 3334.
TEST(DerivedNumbers, ParticleStepsAreTheStepsTheRunTakesTimesTheParticles) {
  const Scene s = parse_scene_text(viscous_pair(6e10, 8.9e-4, "3.0e-7") + "settle = 0.0\n", "water.toml");
  EXPECT_EQ(derived_line(s, "steps"), "steps = 3334");
  EXPECT_EQ(derived_line(s, "particle_steps"), "particle_steps = 6668");
}

TEST(AutomaticTimeStep, CheckNamesTheLimitThatSetTheStep) {
  const Scene viscous = parse_scene_text(viscous_pair(1e6, 1.0, "\"auto\""), "viscous.toml");
  std::ostringstream limit;
  limit << viscous.lubrication_time_limit();
  EXPECT_NE(time_step_line(viscous).find("Rayleigh times, 0.1 (rayleigh_fraction) x the lubrication limit " +
                                         limit.str() + " s (2 m*/c"),
            std::string::npos)
      << time_step_line(viscous);
  EXPECT_NE(time_step_line(viscous).find("shorter than the Rayleigh time"), std::string::npos);

  Scene water = parse_scene_text(viscous_pair(6e10, 8.9e-4, "\"auto\""), "water.toml");
  EXPECT_TRUE(time_step_line(water).ends_with(
      "# s = 0.1 Rayleigh times, 0.1 (rayleigh_fraction) x the Rayleigh time"))
      << time_step_line(water);

  Scene hooke = water;
  hooke.contact.normal = NormalModel::hooke;
  hooke.contact.stiffness = 1e9;  // sqrt(m*/k_n) = 7e-8 s, a fifth of the Rayleigh time
  ASSERT_LT(hooke.hooke_time_limit(), hooke.rayleigh_time());
  EXPECT_NE(time_step_line(hooke).find("x the Hooke limit"), std::string::npos) << time_step_line(hooke);

  Scene rough = water;
  rough.material.rolling_model = RollingModel::epsd;
  rough.material.rolling_friction = 1.0;
  rough.material.rolling_damping = 1.0;  // the limit is 0.106 Rayleigh times
  ASSERT_LT(rough.rolling_time_limit(), rough.rayleigh_time());
  EXPECT_NE(time_step_line(rough).find("x the rolling limit"), std::string::npos) << time_step_line(rough);

  const Scene given = parse_scene_text(viscous_pair(1e6, 1.0, "1.0e-7"), "viscous.toml");
  EXPECT_TRUE(time_step_line(given).ends_with("Rayleigh times, given in [time] step"))
      << time_step_line(given);
}

}  // namespace
}  // namespace grainbridge::dem
