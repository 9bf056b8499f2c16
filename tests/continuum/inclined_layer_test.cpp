// R-3 (docs/continuum.md, "Verification"): the uniform inclined layer against its closed forms.
#include "continuum/inclined_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace grainbridge::continuum {
namespace {

constexpr double g = 9.81;
constexpr double deg = std::numbers::pi / 180.0;

RheologySpec form_a(MuICoefficients mu, double kappa_c = 0.0) {
  RheologySpec spec;
  spec.dry = mu;
  spec.kappa_c = kappa_c;
  return spec;
}

struct Bagnold {  // section 3.2 worked case
  double theta = 25.0 * deg;
  double d = 2.02e-3;
  double h = 20.0 * 2.02e-3;
  double phi = 0.6;
  double rho_p = 2450.0;
  // tan 20.9 deg and tan 32.76 deg unrounded: the printed 0.823 m/s needs them.
  MuICoefficients mu{0.38186, 0.64347, 0.279};
  double I() const { return mu.inertial_number(std::tan(theta)); }
  double u_s() const { return 2.0 / 3.0 * I() / d * std::sqrt(phi * g * std::cos(theta)) * std::pow(h, 1.5); }
};

TEST(BagnoldLayer, MatchesClosedFormsAndPrintedValues) {
  const Bagnold b;
  const auto rheology = make_rheology(form_a(b.mu), {b.d, b.rho_p}, 0.0);
  const InclinedLayer layer(*rheology, b.phi, b.rho_p, g * std::cos(b.theta));
  const double t = std::tan(b.theta);
  const double u_s = layer.surface_velocity(b.h, t);
  const double u_mean = layer.flux(b.h, t) / b.h;
  const double I_numeric =
      layer.shear_rate(0.5 * b.h, t) * b.d / std::sqrt(layer.pressure(0.5 * b.h) / b.rho_p);

  EXPECT_NEAR(I_numeric / b.I(), 1.0, 1e-12);
  EXPECT_NEAR(u_s / b.u_s(), 1.0, 1e-6);
  EXPECT_NEAR(u_mean / (0.6 * b.u_s()), 1.0, 1e-6);
  EXPECT_NEAR(u_mean / u_s, 0.6, 1e-6);
  EXPECT_NEAR(layer.shape_factor(b.h, t), 1.25, 1e-6);
  // The document's three-digit values.
  EXPECT_NEAR(b.I(), 0.1330, 5e-5);
  EXPECT_NEAR(u_s, 0.823, 5e-4);
  EXPECT_NEAR(u_mean, 0.494, 5e-4);
  EXPECT_NEAR(u_mean / std::sqrt(g * b.h * std::cos(b.theta)), 0.824, 5e-4);  // Fr_h
}

TEST(BagnoldLayer, VelocityProfileFollowsThreeHalvesLaw) {
  const Bagnold b;
  const auto rheology = make_rheology(form_a(b.mu), {b.d, b.rho_p}, 0.0);
  const InclinedLayer layer(*rheology, b.phi, b.rho_p, g * std::cos(b.theta));
  for (double x : {0.1, 0.3, 0.5, 0.9}) {
    const double expected = b.u_s() * (1.0 - std::pow(x, 1.5));
    EXPECT_NEAR(layer.velocity(x * b.h, b.h, std::tan(b.theta)) / expected, 1.0, 1e-6) << "zeta/h = " << x;
  }
}

struct CohesiveCase {  // section 4.3 example: phi = 0.55, kappa_c = 0.3, theta = 30 deg
  double gamma;
  double c_expected;
  double plug_d_expected;
};

class CohesivePlug : public testing::TestWithParam<CohesiveCase> {};

TEST_P(CohesivePlug, PlugDepthEqualsFormulaAndHasNoShear) {
  const double d = 2.02e-3, rho_p = 2460.0, phi = 0.55, theta = 30.0 * deg;
  const MuICoefficients mu{0.382, 0.643, 0.279};
  const RheologySpec spec = form_a(mu, 0.3);
  const double c = spec.kappa_c * capillary_stress_scale(GetParam().gamma, d);
  const auto rheology = make_rheology(spec, {d, rho_p}, capillary_stress_scale(GetParam().gamma, d));
  const InclinedLayer layer(*rheology, phi, rho_p, g * std::cos(theta));
  const double t = std::tan(theta);
  const double zeta_p = c / (phi * rho_p * g * std::cos(theta) * (t - mu.mu_s));

  EXPECT_NEAR(c, GetParam().c_expected, 0.05);
  EXPECT_NEAR(zeta_p / d, GetParam().plug_d_expected, 0.05);
  EXPECT_NEAR(layer.plug_depth(t) / zeta_p, 1.0, 1e-12);
  EXPECT_EQ(layer.shear_rate(0.999 * zeta_p, t), 0.0);
  EXPECT_GT(layer.shear_rate(1.001 * zeta_p, t), 0.0);
  const double h = 2.0 * zeta_p;
  EXPECT_DOUBLE_EQ(layer.velocity(0.0, h, t), layer.velocity(0.5 * zeta_p, h, t));  // rigid plug
  EXPECT_EQ(layer.flux(zeta_p, t), 0.0);
  EXPECT_EQ(layer.flux(0.5 * zeta_p, t), 0.0);
  EXPECT_GT(layer.flux(1.01 * zeta_p, t), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Section43Examples, CohesivePlug,
                         testing::Values(CohesiveCase{0.0365, 17.0, 3.75}, CohesiveCase{0.146, 68.1, 15.0}));

// Near the limit ratio mu_2 + c / P(h) a cohesive layer shears hardest at its base. With t = limit -
// delta and P = G zeta, mu_2 - (t - c / P) = c (h - zeta) / (G zeta h) + delta, so towards the base
// the flux integrand zeta gamma_dot tends to h I_0 (mu_2 - mu_s) sqrt(P_h / rho_p) / d / (alpha x +
// delta), x = h - zeta, alpha = c / (G h^2): Q grows as B ln(1 / delta) with B = h I_0 (mu_2 - mu_s)
// sqrt(P_h / rho_p) / (d alpha). The 16-point rule alone had stopped growing at delta ~ 1e-3 t, so
// that T1 held such layers at the limit ratio and u_surface fell below u_mean.
TEST(CohesiveLayer, FluxGrowsAsTheLogarithmOfTheGapToTheLimitRatio) {
  const double d = 2.02e-3, rho_p = 2460.0, phi = 0.55, theta = 30.0 * deg;
  const MuICoefficients mu{0.382, 0.643, 0.279};
  const RheologySpec spec = form_a(mu, 0.3);
  const double c = spec.kappa_c * capillary_stress_scale(0.0365, d);
  const auto rheology = make_rheology(spec, {d, rho_p}, capillary_stress_scale(0.0365, d));
  const InclinedLayer layer(*rheology, phi, rho_p, g * std::cos(theta));
  const double G = phi * rho_p * g * std::cos(theta);
  for (const double h_d : {8.0, 20.0}) {
    const double h = h_d * d, P_h = G * h, limit = mu.mu_2 + c / P_h;
    ASSERT_NEAR(layer.limit_ratio(h), limit, 1e-15);
    const double alpha = c / (G * h * h);
    const double B = h * mu.I_0 * (mu.mu_2 - mu.mu_s) * std::sqrt(P_h / rho_p) / (d * alpha);
    for (const double delta : {1e-6, 1e-8, 1e-10}) {
      const double closer = 1e-2 * delta;
      const double growth = layer.flux(h, limit - closer) - layer.flux(h, limit - delta);
      EXPECT_NEAR(growth / (B * std::log(delta / closer)), 1.0, 1e-3) << "h/d " << h_d << " delta " << delta;
      const double t = limit - delta;
      EXPECT_GT(layer.surface_velocity(h, t), layer.flux(h, t) / h) << "h/d " << h_d << " delta " << delta;
      EXPECT_NEAR(layer.friction_for_flux(layer.flux(h, t), h), t, 1e-3 * delta) << h_d << " " << delta;
    }
  }
}

TEST(FrictionForFlux, InvertsTheFluxOnAGridOfDepthsAndSlopes) {
  const double d = 2.02e-3, rho_p = 2460.0, phi = 0.55;
  RheologySpec spec = form_a({0.382, 0.643, 0.279});
  for (double kappa_c : {0.0, 0.3}) {
    spec.kappa_c = kappa_c;
    const auto rheology = make_rheology(spec, {d, rho_p}, capillary_stress_scale(0.0365, d));
    const InclinedLayer layer(*rheology, phi, rho_p, g * std::cos(28.0 * deg));
    for (double h_d : {2.0, 5.0, 10.0, 20.0, 40.0}) {
      for (double theta_deg = 20.95; theta_deg < 32.7; theta_deg += 0.5) {
        const double t = std::tan(theta_deg * deg), h = h_d * d;
        const double q = layer.flux(h, t);
        if (q <= 0.0) continue;  // inside the plug: no flux to invert
        EXPECT_NEAR(layer.friction_for_flux(q, h), t, 1e-10)
            << "kappa_c " << kappa_c << " h/d " << h_d << " theta " << theta_deg;
      }
    }
  }
}

TEST(FrictionForFlux, ZeroFluxGivesTheStopRatio) {
  const auto rheology = make_rheology(form_a({0.382, 0.643, 0.279}), {2e-3, 2460.0}, 0.0);
  const InclinedLayer layer(*rheology, 0.6, 2460.0, g);
  EXPECT_DOUBLE_EQ(layer.friction_for_flux(0.0, 0.01), 0.382);
}

}  // namespace
}  // namespace grainbridge::continuum
