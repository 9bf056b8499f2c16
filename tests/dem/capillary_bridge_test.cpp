// Capillary bridge law and bridge rules against docs/wet-physics.md and tests C-1 to
// C-4, C-6 of section 12.4.
#include "dem/contact/capillary_bridge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace grainbridge::dem {
namespace {

constexpr CohesionModel soulie = CohesionModel::soulie;

constexpr double deg = std::numbers::pi / 180.0;

LiquidProperties water(double contact_angle = 0.0) {
  LiquidProperties liquid;
  liquid.surface_tension = 0.073;
  liquid.contact_angle = contact_angle;
  return liquid;
}

// The document prints `significant` digits; allow half a unit of the last one.
void expect_printed(double actual, double printed, int significant) {
  const double last_digit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - significant + 1);
  EXPECT_NEAR(actual, printed, 0.5 * last_digit) << "printed " << printed;
}

double soulie_a(const CapillaryBridge& bridge, double r_2) { return bridge.gap_scale * r_2; }
double soulie_b(const CapillaryBridge& bridge) { return std::log(bridge.exp_b); }

TEST(CapillaryBridge, EqualSpheresMatchWorkedCoefficients) {
  const auto bridge = form_bridge(1e-3, 1e-3, water());
  expect_printed(soulie_a(bridge, 1e-3), -13.87202, 7);
  expect_printed(soulie_b(bridge), 0.519214, 6);
  expect_printed(bridge.c, 0.069392, 5);
  expect_printed(bridge.rupture_distance, 0.203098e-3, 6);
  expect_printed(birth_distance(1e-3, 1e-3, water()), 0.014e-3, 2);
}

TEST(CapillaryBridge, EqualSpheresMatchWorkedForceTable) {
  const auto bridge = form_bridge(1e-3, 1e-3, water());
  expect_printed(capillary_force(bridge, soulie, 0.0), 4.01361e-4, 6);
  expect_printed(capillary_force(bridge, soulie, 0.014e-3), 3.33324e-4, 6);
  expect_printed(capillary_force(bridge, soulie, 0.05e-3), 2.08550e-4, 6);
  expect_printed(capillary_force(bridge, soulie, 0.1e-3), 1.12188e-4, 6);
  expect_printed(capillary_force(bridge, soulie, bridge.rupture_distance), 3.89492e-5, 6);
}

TEST(CapillaryBridge, ForceAtContactIsPrefactorTimesCPlusExpB) {
  const auto bridge = form_bridge(0.95e-3, 1.05e-3, water(20 * deg));
  EXPECT_DOUBLE_EQ(capillary_force(bridge, soulie, 0.0), bridge.prefactor * (bridge.c + bridge.exp_b));
  EXPECT_DOUBLE_EQ(bridge.prefactor, std::numbers::pi * 0.073 * std::sqrt(0.95e-3 * 1.05e-3));
}

// Section 6.1 written out literally with pow, independent of the cached constants.
double soulie_force(double r_i, double r_j, double gap, const LiquidProperties& liquid) {
  const double r_2 = std::max(r_i, r_j);
  const double volume = 0.001 * 4.0 / 3.0 * std::numbers::pi * (std::pow(r_i, 3) + std::pow(r_j, 3));
  const double v_star = volume / std::pow(r_2, 3);
  const double theta = liquid.contact_angle;
  const double a = -1.1 * std::pow(v_star, -0.53);
  const double b = (-0.148 * std::log(v_star) - 0.96) * theta * theta - 0.0082 * std::log(v_star) + 0.48;
  const double c = 0.0018 * std::log(v_star) + 0.078;
  return std::numbers::pi * liquid.surface_tension * std::sqrt(r_i * r_j) * (c + std::exp(a * gap / r_2 + b));
}

TEST(CapillaryBridge, CachedConstantsReproduceTheLiteralLawToRoundOff) {
  for (double theta : {0.0, 20 * deg}) {
    for (auto [r_i, r_j] : {std::pair{1e-3, 1e-3}, {0.95e-3, 1.05e-3}, {0.8e-3, 1.2e-3}}) {
      const auto bridge = form_bridge(r_i, r_j, water(theta));
      for (double gap : {0.0, 0.014e-3, 0.05e-3, 0.1e-3, 0.2e-3}) {
        const double expected = soulie_force(r_i, r_j, gap, water(theta));
        EXPECT_NEAR(capillary_force(bridge, soulie, gap), expected, 1e-12 * expected) << r_i << " " << gap;
      }
    }
  }
}

TEST(CapillaryBridge, UnequalPairUsesLargerRadiusAndGeometricMean) {
  const auto bridge = form_bridge(0.95e-3, 1.05e-3, water());
  expect_printed(soulie_a(bridge, 1.05e-3), -14.93176, 7);
  expect_printed(soulie_b(bridge), 0.520353, 6);
  expect_printed(bridge.c, 0.069142, 5);
  expect_printed(capillary_force(bridge, soulie, 0.0), 4.01240e-4, 6);
  expect_printed(capillary_force(bridge, soulie, 0.05e-3), 2.05122e-4, 6);
  expect_printed(bridge.rupture_distance, 0.203605e-3, 6);
  // V_b = 8.44041e-12 m^3, so D_rupt = V_b^(1/3) at theta = 0.
  expect_printed(std::pow(bridge.rupture_distance, 3), 8.44041e-12, 6);
}

TEST(CapillaryBridge, SwappingPartnersGivesIdenticalConstants) {
  for (double theta : {0.0, 20 * deg}) {
    const auto ij = form_bridge(0.95e-3, 1.05e-3, water(theta));
    const auto ji = form_bridge(1.05e-3, 0.95e-3, water(theta));
    EXPECT_EQ(ij.prefactor, ji.prefactor);
    EXPECT_EQ(ij.gap_scale, ji.gap_scale);
    EXPECT_EQ(ij.exp_b, ji.exp_b);
    EXPECT_EQ(ij.c, ji.c);
    EXPECT_EQ(ij.rupture_distance, ji.rupture_distance);
    EXPECT_EQ(birth_distance(0.95e-3, 1.05e-3, water(theta)), birth_distance(1.05e-3, 0.95e-3, water(theta)));
  }
}

TEST(CapillaryBridge, ContactAngleWeakensBridgeAndDelaysRupture) {
  const auto bridge = form_bridge(1e-3, 1e-3, water(20 * deg));
  expect_printed(soulie_b(bridge), 0.488480, 6);
  expect_printed(capillary_force(bridge, soulie, 0.05e-3), 2.02720e-4, 6);
  expect_printed(bridge.rupture_distance, 0.238546e-3, 6);
}

TEST(CapillaryBridge, ForceScalesWithSurfaceTension) {
  auto liquid = water();
  liquid.surface_tension = 0.146;
  expect_printed(capillary_force(form_bridge(1e-3, 1e-3, liquid), soulie, 0.0), 8.02722e-4, 6);
}

TEST(CapillaryBridge, OverlapGivesTheContactValue) {
  const auto bridge = form_bridge(1e-3, 1e-3, water());
  for (double overlap : {1e-12, 1e-9, 1e-6, 1e-4})
    EXPECT_EQ(capillary_force(bridge, soulie, -overlap), capillary_force(bridge, soulie, 0.0));
  expect_printed(capillary_force(bridge, soulie, -1e-6), 4.0136e-4, 5);
}

TEST(CapillaryBridge, HysteresisFormsAtBirthAndBreaksAtRupture) {
  EXPECT_FALSE(bridge_present_after(false, 2e-5, 1e-5, 2e-4));
  EXPECT_TRUE(bridge_present_after(false, 1e-5, 1e-5, 2e-4));
  EXPECT_TRUE(bridge_present_after(false, -1e-6, 1e-5, 2e-4));
  EXPECT_TRUE(bridge_present_after(true, 2e-4, 1e-5, 2e-4));
  EXPECT_FALSE(bridge_present_after(true, 2.000001e-4, 1e-5, 2e-4));
  EXPECT_EQ(bridge_event(false, true), BridgeEvent::formed);
  EXPECT_EQ(bridge_event(true, false), BridgeEvent::ruptured);
  EXPECT_EQ(bridge_event(true, true), BridgeEvent::none);
  EXPECT_EQ(bridge_event(false, false), BridgeEvent::none);
}

// With little liquid the films meet (birth, 0.007 (r_i + r_j) = 14 um) before the bridge could span
// the gap (its rupture distance, 7.5 um at 1e-6 of the grain's volume): a bridge formed at 10 um
// pulled the grains together from beyond its own rupture.
TEST(CapillaryBridge, ABridgeFormsOnlyWithinItsOwnRuptureDistance) {
  LiquidProperties scant = water();
  scant.volume_fraction = 1e-6;
  const double birth = birth_distance(1e-3, 1e-3, scant);
  const auto formed = form_bridge(1e-3, 1e-3, scant);
  ASSERT_GT(birth, formed.rupture_distance);
  const auto form = [&] { return formed; };
  bool bridged = false;
  CapillaryBridge bridge{};
  EXPECT_FALSE(step_bridge(bridged, bridge, 0.5 * (birth + formed.rupture_distance), birth, form));
  EXPECT_FALSE(bridged);
  EXPECT_TRUE(step_bridge(bridged, bridge, formed.rupture_distance, birth, form));
  EXPECT_TRUE(bridged);
  EXPECT_EQ(bridge.rupture_distance, formed.rupture_distance);
  EXPECT_FALSE(step_bridge(bridged, bridge, 0.5 * formed.rupture_distance, birth, form));  // held
  EXPECT_TRUE(bridged);
  EXPECT_FALSE(step_bridge(bridged, bridge, 1.000001 * formed.rupture_distance, birth, form));
  EXPECT_FALSE(bridged);  // ruptured
  // With the default liquid the films meet well inside the rupture distance: as before.
  const auto ample = form_bridge(1e-3, 1e-3, water());
  bridged = false;
  EXPECT_TRUE(step_bridge(bridged, bridge, birth_distance(1e-3, 1e-3, water()),
                          birth_distance(1e-3, 1e-3, water()), [&] { return ample; }));
}

struct QuasiStaticSample {
  double gap;
  double force;
};

// Steps the gap along `gaps` through the bridge rule, forming the bridge at birth.
std::vector<QuasiStaticSample> quasi_static(const std::vector<double>& gaps, bool& present) {
  const auto liquid = water();
  const double birth = birth_distance(1e-3, 1e-3, liquid);
  const auto bridge = form_bridge(1e-3, 1e-3, liquid);
  std::vector<QuasiStaticSample> samples;
  for (double gap : gaps) {
    present = bridge_present_after(present, gap, birth, bridge.rupture_distance);
    samples.push_back({gap, present ? capillary_force(bridge, soulie, gap) : 0.0});
  }
  return samples;
}

std::vector<double> linear_gaps(double from, double to, double step) {
  std::vector<double> gaps;
  const int n = static_cast<int>(std::round(std::abs(to - from) / step));
  for (int k = 0; k <= n; ++k) gaps.push_back(from + (to - from) * k / n);
  return gaps;
}

TEST(CapillaryBridge, QuasiStaticApproachThenSeparationIsHysteretic) {
  const double step = 1e-8;
  const double slope_at_birth = 4.7;  // |dF/ds| near D_birth (N/m), bounds the sampling error
  bool present = false;
  const auto approach = quasi_static(linear_gaps(0.5e-3, 0.0, step), present);
  std::size_t born = 0;
  while (approach[born].force == 0.0) ++born;
  EXPECT_LE(approach[born].gap, 0.014e-3);
  EXPECT_GT(approach[born].gap, 0.014e-3 - 1.0001 * step);
  EXPECT_NEAR(approach[born].force, 3.333e-4, 0.5e-7 + slope_at_birth * step);
  for (std::size_t k = born; k < approach.size(); ++k) EXPECT_GT(approach[k].force, 0.0);

  const auto separation = quasi_static(linear_gaps(0.0, 0.3e-3, step), present);
  std::size_t broken = 0;
  while (separation[broken].force > 0.0) ++broken;
  const auto& last = separation[broken - 1];
  EXPECT_NEAR(last.gap, 0.2031e-3, 0.5e-7);
  EXPECT_NEAR(last.force, 3.895e-5, 0.5e-8);
  for (std::size_t k = broken; k < separation.size(); ++k) EXPECT_EQ(separation[k].force, 0.0);
  // Same gap, two histories: nothing on approach, the full law on separation.
  const std::size_t at_0_1_mm = static_cast<std::size_t>(std::round(0.1e-3 / step));
  EXPECT_EQ(approach[approach.size() - 1 - at_0_1_mm].force, 0.0);
  expect_printed(separation[at_0_1_mm].force, 1.12188e-4, 6);
}

double simpson(const CapillaryBridge& bridge, double from, double to, int intervals) {
  const double h = (to - from) / intervals;
  double sum = capillary_force(bridge, soulie, from) + capillary_force(bridge, soulie, to);
  for (int k = 1; k < intervals; ++k)
    sum += (k % 2 ? 4.0 : 2.0) * capillary_force(bridge, soulie, from + k * h);
  return sum * h / 3.0;
}

TEST(CapillaryBridge, WorkToRuptureMatchesWorkedValue) {
  expect_printed(capillary_energy(form_bridge(1e-3, 1e-3, water()), soulie, 0.0), 2.93575e-8, 6);
}

TEST(CapillaryBridge, EnergyIsTheQuadratureOfTheForceUpToRupture) {
  for (double theta : {0.0, 20 * deg}) {
    const auto bridge = form_bridge(0.95e-3, 1.05e-3, water(theta));
    for (double gap : {0.0, 0.03e-3, 0.15e-3}) {
      const double work = simpson(bridge, gap, bridge.rupture_distance, 2000);
      EXPECT_NEAR(capillary_energy(bridge, soulie, gap), work, 1e-10 * work);
    }
    EXPECT_NEAR(capillary_energy(bridge, soulie, bridge.rupture_distance), 0.0,
                1e-15 * capillary_energy(bridge, soulie, 0.0));
  }
}

TEST(CapillaryBridge, EnergyIsAPotentialOfTheForceAlsoWhileOverlapping) {
  const auto bridge = form_bridge(1e-3, 1e-3, water());
  const double h = 1e-9;
  for (double gap : {-1e-5, -1e-7, 0.05e-3, 0.15e-3}) {
    const double slope =
        (capillary_energy(bridge, soulie, gap - h) - capillary_energy(bridge, soulie, gap + h)) / (2 * h);
    EXPECT_NEAR(slope, capillary_force(bridge, soulie, gap), 1e-6 * capillary_force(bridge, soulie, gap));
  }
}

// C-4: a bridged pair at contact separating at relative speed v, capillary force only, relative
// coordinate integrated with velocity Verlet. Returns true if the bridge ruptures.
bool escapes(double relative_speed) {
  const double r = 1e-3;
  const double mass = 2460.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double reduced_mass = mass / 2;
  const auto bridge = form_bridge(r, r, water());
  const double dt = 1e-7;
  double gap = 0.0;
  double speed = relative_speed;
  double acceleration = -capillary_force(bridge, soulie, gap) / reduced_mass;
  while (speed > 0.0) {
    speed += 0.5 * dt * acceleration;
    gap += dt * speed;
    if (gap > bridge.rupture_distance) return true;
    acceleration = -capillary_force(bridge, soulie, gap) / reduced_mass;
    speed += 0.5 * dt * acceleration;
  }
  return false;
}

TEST(CapillaryBridge, PairEscapesOnlyAboveTheEscapeVelocity) {
  EXPECT_TRUE(escapes(0.12));
  EXPECT_FALSE(escapes(0.09));
  const double reduced_mass = 2460.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9 / 2;
  expect_printed(reduced_mass, 5.1522e-6, 5);
  const double escape_speed =
      std::sqrt(2 * capillary_energy(form_bridge(1e-3, 1e-3, water()), soulie, 0.0) / reduced_mass);
  expect_printed(escape_speed, 0.10675, 5);
  EXPECT_TRUE(escapes(1.001 * escape_speed));
  EXPECT_FALSE(escapes(0.999 * escape_speed));
}

TEST(CapillaryWallBridge, IsAnEqualPairHoldingOnlyTheGrainsShare) {
  const double r = 1.02e-3;
  auto half_share = water(20 * deg);
  half_share.bridge_share /= 2;
  const auto wall = form_wall_bridge(r, water(20 * deg));
  const auto pair = form_bridge(r, r, half_share);
  EXPECT_DOUBLE_EQ(wall.prefactor, std::numbers::pi * 0.073 * r);
  EXPECT_DOUBLE_EQ(wall.gap_scale, pair.gap_scale);
  EXPECT_DOUBLE_EQ(wall.exp_b, pair.exp_b);
  EXPECT_DOUBLE_EQ(wall.c, pair.c);
  EXPECT_DOUBLE_EQ(wall.rupture_distance, pair.rupture_distance);
}

TEST(CapillaryWallBridge, RupturesAtTheGrainsLiquidVolumeAndFormsAtItsFilm) {
  const auto liquid = water();
  const auto wall = form_wall_bridge(1e-3, liquid);
  // V_b = 0.05 * 0.02 * (4/3) pi r^3 = 4.18879e-12 m^3 for r = 1 mm.
  expect_printed(std::pow(wall.rupture_distance, 3), 4.18879e-12, 6);
  EXPECT_DOUBLE_EQ(wall_birth_distance(1e-3, liquid), 0.007e-3);
  EXPECT_NEAR(capillary_energy(wall, soulie, 0.0), simpson(wall, 0.0, wall.rupture_distance, 2000),
              1e-10 * capillary_energy(wall, soulie, 0.0));
}

TEST(CapillaryBridge, NeighbourCutOffCoversTheLargestRupture) {
  const auto liquid = water(20 * deg);
  const double reach = max_rupture_distance(1.05e-3, liquid);
  for (double r_i = 0.95e-3; r_i <= 1.05e-3; r_i += 0.01e-3)
    for (double r_j = 0.95e-3; r_j <= 1.05e-3; r_j += 0.01e-3)
      EXPECT_LE(form_bridge(r_i, r_j, liquid).rupture_distance, reach);
  // Section 11: D_rupt = 0.001 (2 V)^(1/3) = 0.213 mm for 1.05 mm radii at theta = 0.
  expect_printed(max_rupture_distance(1.05e-3, water()), 0.213e-3, 3);
}

// LIGGGHTS' easo split: grain i gives the liquid on the cap that its partner subtends,
// 1/2 (1 - cos alpha) with sin alpha = r_j / (r_i + r_j): 1/2 (1 - sqrt(3)/2) = 0.0669873 of each
// grain's liquid for equal spheres, half of it against a wall (r_j -> infinity).
// Scenes refuse less liquid than min_volume_fraction (1e-320 made Willett's sqrt(R / V_b) inf and
// the force at contact nan). At that fraction, on the smallest and the largest plausible grain, with
// the least bridge_share and either law, every constant, force and energy is finite and attractive.
TEST(CapillaryBridge, AtTheLeastVolumeFractionEveryBridgeIsFiniteAndAttractive) {
  for (const CohesionModel law : {CohesionModel::soulie, CohesionModel::willett})
    for (const double share : {1e-6, 0.05, 1.0})
      for (const double r : {5e-7, 1e-3, 0.5}) {
        LiquidProperties liquid = water(80.0 * deg);
        liquid.law = law;
        liquid.volume_fraction = min_volume_fraction;
        liquid.bridge_share = share;
        for (const CapillaryBridge& b : {form_bridge(r, r, liquid), form_wall_bridge(r, liquid)}) {
          SCOPED_TRACE(testing::Message()
                       << "law " << static_cast<int>(law) << ", share " << share << ", r " << r);
          EXPECT_TRUE(std::isfinite(b.gap_scale));
          EXPECT_GT(b.rupture_distance, 0.0);
          for (const double gap : {-1e-3 * r, 0.0, 0.5 * b.rupture_distance, b.rupture_distance}) {
            EXPECT_GT(capillary_force(b, law, gap), 0.0) << gap;
            EXPECT_TRUE(std::isfinite(capillary_force(b, law, gap))) << gap;
            EXPECT_TRUE(std::isfinite(capillary_energy(b, law, gap))) << gap;
          }
        }
      }
}

TEST(BridgeVolume, TheGeometricRuleIsEasosCapSplit) {
  auto geometric = water();
  geometric.bridge_volume = BridgeVolume::geometric;
  const double r = 1e-3, v_liq = 0.02 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double equal_share = 0.5 * (1.0 - std::sqrt(3.0) / 2.0);
  EXPECT_NEAR(bridge_volume(r, r, geometric), equal_share * 2.0 * v_liq, 1e-15 * v_liq);
  expect_printed(equal_share, 0.0669873, 6);
  EXPECT_DOUBLE_EQ(wall_bridge_volume(r, geometric), 0.5 * v_liq);
  // Against a grain a million times larger, grain i's own part is within 0.15 % of the wall's half.
  const double huge = 1e6 * r;
  const double v_huge = 0.02 * 4.0 / 3.0 * std::numbers::pi * huge * huge * huge;
  const double s = r / (r + huge), huge_part = 0.5 * (1.0 - std::sqrt(1.0 - s * s)) * v_huge;
  EXPECT_NEAR(bridge_volume(r, huge, geometric) - huge_part, 0.5 * v_liq, 1e-3 * v_liq);
  // Unequal radii: the two caps differ; the rule is symmetric in i and j.
  EXPECT_DOUBLE_EQ(bridge_volume(0.9e-3, 1.1e-3, geometric), bridge_volume(1.1e-3, 0.9e-3, geometric));
  const double v_unequal = 0.02 * 4.0 / 3.0 * std::numbers::pi * (std::pow(0.9e-3, 3) + std::pow(1.1e-3, 3));
  EXPECT_GT(std::abs(bridge_volume(0.9e-3, 1.1e-3, geometric) / v_unequal - equal_share), 1e-4);
  // The share rule is unchanged: 0.05 of both grains' liquid.
  EXPECT_DOUBLE_EQ(bridge_volume(r, r, water()), 0.05 * 2.0 * v_liq);
}

TEST(BridgeVolume, TheNeighbourCutOffCoversTheLargestGeometricRupture) {
  auto geometric = water(20 * deg);
  geometric.bridge_volume = BridgeVolume::geometric;
  const double reach = max_rupture_distance(1.05e-3, geometric);
  for (double r_i = 0.95e-3; r_i <= 1.05e-3; r_i += 0.01e-3)
    for (double r_j = 0.95e-3; r_j <= 1.05e-3; r_j += 0.01e-3)
      EXPECT_LE(form_bridge(r_i, r_j, geometric).rupture_distance, reach * (1.0 + 1e-15));
}

}  // namespace
}  // namespace grainbridge::dem
