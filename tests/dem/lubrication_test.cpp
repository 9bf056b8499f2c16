// Lubrication force of a bridge against dem-physics.md section 7 and test V-1 of section 12.4.
#include "dem/contact/lubrication.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace grainbridge::dem
