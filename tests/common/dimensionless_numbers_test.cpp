#include <gtest/gtest.h>

#include <cmath>

#include "common/scales.hpp"

using namespace grainbridge;

// Reference values computed by hand (r_p = 1.01 mm, R = 96 r_p, rho = 2460 kg/m^3).
TEST(DimensionlessNumbers, ReproducesThePapersStrongCohesionCase) {
  DrumState s;
  s.omega_rpm = 15.0;
  s.surface_tension = 0.146;
  s.drum_radius = 96 * 1.01e-3;
  const auto n = dimensionless_numbers(s);
  EXPECT_NEAR(n.Bo, 5.931, 1e-3);
  EXPECT_NEAR(n.Fr, 0.156, 1e-3);
  EXPECT_NEAR(n.C_E, 4.31, 1e-2);
  EXPECT_NEAR(n.We, 0.395, 1e-3);
  EXPECT_NEAR(n.We_paper, 36.0, 0.5);                            // the paper quotes about 35
  EXPECT_NEAR(n.We, (96.0) * n.Fr * n.Fr / n.Bo, 1e-12 * n.We);  // We = (R/r_p) Fr^2 / Bo
}

TEST(DimensionlessNumbers, CriticalWeberAndDryLimit) {
  DrumState s;
  s.omega_rpm = 25.0;
  s.surface_tension = 0.0365;
  s.drum_radius = 96 * 1.01e-3;
  EXPECT_NEAR(dimensionless_numbers(s).We_paper, 400.0, 1.0);
  s.surface_tension = 0.0;
  const auto dry = dimensionless_numbers(s);
  EXPECT_EQ(dry.Bo, 0.0);
  EXPECT_TRUE(std::isinf(dry.We));
  EXPECT_NEAR(dry.C_E, 12 * 0.260, 1e-2);
  EXPECT_NEAR(weber_paper_convention(1.0), 91.19, 1e-2);
}
