// Lubrication force of a bridge against docs/wet-physics.md ("Lubrication") and test V-1.
#include "dem/contact/lubrication.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace grainbridge::dem {
namespace {

constexpr double r_eff = 0.5e-3;  // two 1 mm beads

LiquidProperties water() {
  LiquidProperties liquid;
  liquid.surface_tension = 0.073;
  liquid.viscosity = 8.9e-4;
  return liquid;
}

TEST(Lubrication, NormalForceMatchesReynoldsCoefficientAtTenMicrons) {
  for (double v_n : {-0.1, -0.01, -1.0}) {
    const double per_speed = lubrication_normal(r_eff, 10e-6, v_n, water()) / std::abs(v_n);
    EXPECT_NEAR(per_speed, 4.1940e-4, 0.5e-8);
  }
  EXPECT_NEAR(lubrication_normal(r_eff, 1e-6, -1.0, water()), 4.194e-3, 0.5e-6);
}

TEST(Lubrication, NormalForceResistsApproachAndSeparationAlike) {
  EXPECT_GT(lubrication_normal(r_eff, 10e-6, -0.1, water()), 0.0);
  EXPECT_LT(lubrication_normal(r_eff, 10e-6, 0.1, water()), 0.0);
  EXPECT_DOUBLE_EQ(lubrication_normal(r_eff, 10e-6, 0.1, water()),
                   -lubrication_normal(r_eff, 10e-6, -0.1, water()));
}

TEST(Lubrication, NormalForceIsInverseInTheGapAboveTheCutOff) {
  const double at_10 = lubrication_normal(r_eff, 10e-6, -0.1, water());
  const double at_40 = lubrication_normal(r_eff, 40e-6, -0.1, water());
  EXPECT_NEAR(at_10 / at_40, 4.0, 1e-12);
}

TEST(Lubrication, SaturatesAtMinimumSeparationAndWhileOverlapping) {
  const auto liquid = water();
  const double s_min = liquid.min_separation_ratio * r_eff;
  const double at_cut_off = lubrication_normal(r_eff, s_min, -0.1, liquid);
  EXPECT_DOUBLE_EQ(at_cut_off, 6 * std::numbers::pi * 8.9e-4 * r_eff * r_eff * 0.1 / s_min);
  for (double gap : {0.5 * s_min, 1e-12, 0.0, -1e-7, -1e-5}) {
    EXPECT_EQ(lubrication_normal(r_eff, gap, -0.1, liquid), at_cut_off) << gap;
    EXPECT_EQ(lubrication_tangential_coefficient(r_eff, gap, liquid),
              lubrication_tangential_coefficient(r_eff, s_min, liquid));
  }
  EXPECT_LT(lubrication_normal(r_eff, 1.01 * s_min, -0.1, liquid), at_cut_off);
}

TEST(Lubrication, TangentialCoefficientMatchesWorkedValueAtTenMicrons) {
  EXPECT_NEAR(lubrication_tangential_coefficient(r_eff, 10e-6, water()), 2.5543e-5, 0.5e-9);
}

TEST(Lubrication, TangentialForceOpposesTheSlipOfTheContactPoints) {
  const Vec3 v_tc(0.02, -0.01, 0.005);
  const Vec3 force = lubrication_tangential(r_eff, 10e-6, v_tc, water());
  const double coefficient = lubrication_tangential_coefficient(r_eff, 10e-6, water());
  EXPECT_NEAR((force + coefficient * v_tc).norm(), 0.0, 1e-15 * force.norm());
  EXPECT_LT(force.dot(v_tc), 0.0);
}

TEST(Lubrication, VanishesForAnInviscidLiquid) {
  auto dry = water();
  dry.viscosity = 0.0;
  EXPECT_EQ(lubrication_normal(r_eff, 10e-6, -0.1, dry), 0.0);
  EXPECT_EQ(lubrication_tangential(r_eff, 10e-6, Vec3(0.1, 0, 0), dry).norm(), 0.0);
}

constexpr double reduced_mass = 5.1522e-6;  // two 1 mm glass beads (kg)

TEST(LubricationTimeStep, WaterOnGlassBeadsIsFarFromTheBound) {
  // m* s_min / (3 pi mu R*^2) = 1.22846e-3 s, four orders above the paper's 1e-8 s step.
  EXPECT_NEAR(lubrication_critical_time_step(r_eff, reduced_mass, water()), 1.22846e-3, 0.5e-8);
}

TEST(LubricationTimeStep, TangentialBoundTakesOverForLargeCutOffs) {
  auto rough = water();
  rough.min_separation_ratio = 0.3;
  const double s_min = 0.3 * r_eff;
  const double tangential =
      3.5 * 6 * std::numbers::pi * 8.9e-4 * r_eff * (8.0 / 15.0 * std::log(1 / 0.3) + 0.9588);
  ASSERT_GT(tangential, 6 * std::numbers::pi * 8.9e-4 * r_eff * r_eff / s_min);
  EXPECT_DOUBLE_EQ(lubrication_critical_time_step(r_eff, reduced_mass, rough), 2 * reduced_mass / tangential);
}

// Relative normal velocity of a pair held at s_min under the viscous force alone, after `steps`
// of velocity Verlet. Returned is the half-step velocity, the one that moves the particles (the
// force sees it too, as in the DEM time loop).
double drift_speed(double dt, int steps, const LiquidProperties& liquid) {
  const double s_min = liquid.min_separation_ratio * r_eff;
  double v = -0.1;
  double a = lubrication_normal(r_eff, s_min, v, liquid) / reduced_mass;
  for (int k = 0; k < steps; ++k) {
    v += 0.5 * dt * a;
    if (k == steps - 1) break;
    a = lubrication_normal(r_eff, s_min, v, liquid) / reduced_mass;
    v += 0.5 * dt * a;
  }
  return std::abs(v);
}

TEST(LubricationTimeStep, VerletDampsBelowTheBoundAndBlowsUpAbove) {
  auto glycerol = water();
  glycerol.viscosity = 1.0;
  const double dt = lubrication_critical_time_step(r_eff, reduced_mass, glycerol);
  EXPECT_LT(drift_speed(0.99 * dt, 1000, glycerol), 1e-3);
  EXPECT_GT(drift_speed(1.01 * dt, 1000, glycerol), 1.0);
}

}  // namespace
}  // namespace grainbridge::dem
