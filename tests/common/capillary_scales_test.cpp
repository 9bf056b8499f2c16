// The one capillary scale of the chain: F0 = pi gamma d cos(theta_C), sigma* = F0 / d^2.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/scales.hpp"

using grainbridge::capillary_force_scale;
using grainbridge::capillary_stress_scale;

TEST(CapillaryScale, IsTwoPiGammaRTimesCosineOfTheContactAngle) {
  // 2 pi x 0.146 N/m x 1.01 mm = 9.265e-4 N
  EXPECT_NEAR(capillary_force_scale(0.146, 2.02e-3), 2.0 * std::numbers::pi * 0.146 * 1.01e-3, 1e-18);
  EXPECT_NEAR(capillary_force_scale(0.146, 2.02e-3), 9.265e-4, 0.001e-4);
  EXPECT_NEAR(capillary_force_scale(0.146, 2.02e-3, std::numbers::pi / 3), 0.5 * 9.265e-4,
              0.001e-4);  // cos 60 deg
  EXPECT_NEAR(capillary_force_scale(0.146, 2.02e-3, std::numbers::pi / 2), 0.0, 1e-18);
}

TEST(CapillaryScale, StressScaleIsTheForceScaleOverTheDiameterSquared) {
  // sigma* = 227 Pa (gamma = 0.146 N/m) and 56.8 Pa (0.0365 N/m) with d = 2.02 mm
  EXPECT_NEAR(capillary_stress_scale(0.146, 2.02e-3), 227.0, 1.0);
  EXPECT_NEAR(capillary_stress_scale(0.0365, 2.02e-3), 56.8, 0.3);
  const double theta = 0.7;
  EXPECT_DOUBLE_EQ(capillary_stress_scale(0.073, 2e-3, theta),
                   capillary_force_scale(0.073, 2e-3, theta) / 4e-6);
}
