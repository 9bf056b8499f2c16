// D-1 and D-2 (docs/continuum.md, "Verification"): chord geometry and the rigid-bed kinematic identity.
#include "continuum/drum_geometry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "common/error.hpp"

namespace grainbridge::continuum {
namespace {

TEST(DrumGeometry, ThirtyPercentFillMatchesTheChordTable) {
  const auto g = DrumGeometry::from_fill(1.0, 0.30);
  EXPECT_NEAR(g.centre_offset, 0.320, 5e-4);
  EXPECT_NEAR(g.half_length, 0.948, 5e-4);
  EXPECT_NEAR((g.chord_angle - std::sin(g.chord_angle)) / (2.0 * std::numbers::pi), 0.30, 1e-14);
}

TEST(DrumGeometry, HalfFullDrumHasItsCentreOnTheSurface) {
  const auto g = DrumGeometry::from_fill(0.1, 0.5);
  EXPECT_NEAR(g.centre_offset, 0.0, 1e-14);
  EXPECT_NEAR(g.half_length, 0.1, 1e-14);
}

TEST(DrumGeometry, FillAboveOneHalfIsRefusedWithTheReason) {
  EXPECT_THAT([] { DrumGeometry::from_fill(0.1, 0.6); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("above one half")));
  EXPECT_THROW(DrumGeometry::from_fill(0.1, 0.0), InputError);
}

TEST(BedKinematics, FluxGradientAlongAProfileEqualsTheExchangeRate) {
  BedKinematics bed{DrumGeometry::from_fill(0.097, 0.3), 2.0, 0.55, 0.6};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double a0 = 0.01 + 0.005 * coefficient(rng), a1 = 0.02 * coefficient(rng),
                 a2 = 0.05 * coefficient(rng);
    const auto h = [&](double s) { return a0 + a1 * s + a2 * std::sin(30.0 * s); };
    const auto h_s = [&](double s) { return a1 + 30.0 * a2 * std::cos(30.0 * s); };
    for (double s : {-0.07, -0.02, 0.0, 0.03, 0.08}) {
      const double step = 1e-5;  // central difference, error O(step^2)
      const double dq_ds =
          (bed.layer_flux(s + step, h(s + step)) - bed.layer_flux(s - step, h(s - step))) / (2 * step);
      EXPECT_NEAR(dq_ds, bed.exchange_rate(s, h(s), h_s(s)), 1e-8);
    }
  }
}

TEST(BedKinematics, FluxVanishesAtTheClosingThickness) {
  BedKinematics bed{DrumGeometry::from_fill(0.097, 0.3), 2.0, 0.55, 0.6};
  for (double s : {-0.09, -0.05, 0.0, 0.04})
    EXPECT_NEAR(bed.layer_flux(s, bed.closing_thickness(s)), 0.0, 1e-15);
}

}  // namespace
}  // namespace grainbridge::continuum
