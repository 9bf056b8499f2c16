// Forms B and C of the cohesive rheology (docs/continuum.md) against their defining identities, and the
// rheology file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "common/error.hpp"
#include "continuum/inclined_layer.hpp"
#include "continuum/rheology_file.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double g = 9.81, d = 2.02e-3, rho_p = 2460.0, phi = 0.55;
const MuICoefficients jop{0.382, 0.643, 0.279};

// Form B with kappa_p = 0.5: sigma_c = sigma* / 2.
std::unique_ptr<Rheology> effective_pressure_rheology(double sigma_star) {
  RheologySpec spec;
  spec.form = RheologyForm::effective_pressure;
  spec.kappa_p = 0.5;
  return make_rheology(spec, {d, rho_p}, sigma_star);
}

TEST(EffectivePressure, StressIsDryFrictionTimesShiftedPressure) {
  const double sigma_star = capillary_stress_scale(0.0365, d), sigma_c = 0.5 * sigma_star;
  const auto rheology = effective_pressure_rheology(sigma_star);
  const double p = 120.0, I = 0.2;
  const double rate = I * std::sqrt((p + sigma_c) / rho_p) / d;
  const double tau = jop.friction(I) * (p + sigma_c);
  EXPECT_NEAR(rheology->shear_rate(p, tau) / rate, 1.0, 1e-12);
  EXPECT_NEAR(rheology->stress_ratio_for_shear_rate(p, rate), tau / p, 1e-12);
}

TEST(EffectivePressure, PlugDepthAndInverseMatchTheirDefinitions) {
  const double sigma_star = capillary_stress_scale(0.146, d), sigma_c = 0.5 * sigma_star;
  const auto rheology = effective_pressure_rheology(sigma_star);
  const double theta = 30.0 * M_PI / 180.0, t = std::tan(theta);
  const InclinedLayer layer(*rheology, phi, rho_p, g * std::cos(theta));
  // t P = mu_s (P + sigma_c) at the base of the plug.
  const double zeta_p = jop.mu_s * sigma_c / (phi * rho_p * g * std::cos(theta) * (t - jop.mu_s));
  EXPECT_NEAR(layer.plug_depth(t) / zeta_p, 1.0, 1e-12);
  EXPECT_EQ(layer.flux(zeta_p, t), 0.0);
  const double h = 3.0 * zeta_p;
  EXPECT_NEAR(layer.friction_for_flux(layer.flux(h, t), h), t, 1e-10);
}

TEST(TabulatedCoefficients, SingleRowIsTheDryLaw) {
  RheologySpec spec;
  spec.form = RheologyForm::tabulated;
  spec.table = {{0.0, jop}};
  const auto tabulated = make_rheology(spec, {d, rho_p}, capillary_stress_scale(0.1, d));
  const auto dry = make_rheology(RheologySpec{}, {d, rho_p}, 0.0);
  for (double p : {1.0, 50.0, 400.0})
    for (double ratio : {0.4, 0.5, 0.6})
      EXPECT_DOUBLE_EQ(tabulated->shear_rate(p, ratio * p), dry->shear_rate(p, ratio * p));
}

TEST(TabulatedCoefficients, InterpolatesLinearlyInEtaAndClampsAtTheEnds) {
  RheologySpec spec;
  spec.form = RheologyForm::tabulated;
  spec.table = {{0.0, {0.40, 0.70, 0.3}}, {2.0, {0.60, 0.90, 0.3}}};
  const double sigma_star = 100.0;
  const auto rheology = make_rheology(spec, {d, rho_p}, sigma_star);
  EXPECT_NEAR(rheology->yield_ratio(sigma_star / 1.0), 0.50, 1e-14);  // eta = 1
  EXPECT_NEAR(rheology->limit_ratio(sigma_star / 1.0), 0.80, 1e-14);
  EXPECT_NEAR(rheology->yield_ratio(sigma_star / 10.0), 0.60, 1e-14);  // eta = 10, clamped
  // The generic plug search finds where the yield ratio meets t.
  EXPECT_NEAR(rheology->yield_ratio(rheology->yield_pressure(0.55)), 0.55, 1e-9);
}

TEST(RheologyFile, UnknownKeyNamesFileLineAndKey) {
  EXPECT_THAT(
      [] { parse_rheology_file("[rheology]\nmodel = \"mu_i\"\nkappa_c = 0.3\n", "r.toml"); },
      testing::ThrowsMessage<InputError>(testing::HasSubstr("r.toml:3: unknown key 'rheology.kappa_c'")));
}

TEST(RheologyFile, BadValuesAreRefusedWithWhatWasExpected) {
  EXPECT_THAT([] { parse_rheology_file("[rheology]\nmu_s = 0.7\nmu_2 = 0.6\n", "r.toml"); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("key 'rheology.mu_2'")));
  EXPECT_THAT([] { parse_rheology_file("[rheology]\n[layer]\nclosure = \"T3\"\n", "r.toml"); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("key 'layer.closure'")));
}

TEST(RheologyFile, ReadsEveryTable) {
  const auto file = parse_rheology_file(
      "[rheology]\nmodel = \"mu_i_cohesive\"\nkappa_c = 0.2\n[layer]\nmu_w = 0.1\nscheme = "
      "\"implicit_euler\"\n"
      "[drum]\nfill_fraction = 0.4\n[theta]\nintercept_deg = 30.0\nslope_deg = 2.0\n",
      "r.toml");
  EXPECT_DOUBLE_EQ(file.problem.rheology.kappa_c, 0.2);
  EXPECT_DOUBLE_EQ(file.problem.mu_w, 0.1);
  EXPECT_EQ(file.problem.scheme, SourceScheme::implicit_euler);
  EXPECT_DOUBLE_EQ(file.problem.fill_fraction, 0.4);
  ASSERT_TRUE(file.theta_fit);
  EXPECT_DOUBLE_EQ(file.theta_fit->theta_deg(2.0), 34.0);
}

}  // namespace
}  // namespace grainbridge::continuum
