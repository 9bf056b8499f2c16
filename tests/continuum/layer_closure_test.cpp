// The drum layer's closures against identities they must keep: the Bagnold closure T2 equals the
// uniform-layer inverse T1 for a dry layer, the slope deficit lowers the driving slope by itself,
// and the cohesive rheologies' inverse and limit ratio match their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "continuum/inclined_layer.hpp"
#include "continuum/layer_physics.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr double d = 2.02e-3, rho_p = 2460.0, g = 9.81;
const MuICoefficients jop{0.382, 0.643, 0.279};

LayerProblem dry_drum(FrictionClosure closure) {
  LayerProblem p;
  p.rheology.dry = jop;
  p.grains = {d, rho_p};
  p.theta = 29.0 * deg;
  p.omega = 1.5708;
  p.closure = closure;
  return p;
}

// A dry uniform layer is Bagnold's: its base shears at exactly (5/2) q / h^2 and its surface moves
// at (5/3) q / h, the two numbers T2 takes, so T2's basal friction and surface speed are T1's.
// A T2 with another factor at the base or the surface had passed every test.
TEST(BagnoldClosure, EqualsTheUniformLayerInverseForADryLayer) {
  const LayerProblem p1 = dry_drum(FrictionClosure::T1), p2 = dry_drum(FrictionClosure::T2);
  const LayerPhysics t1(p1, 1.0, 1.25), t2(p2, 1.0, 1.25);  // they keep a reference to their problem
  for (const double s : {-0.05, 0.0, 0.04})
    for (const double h_d : {2.0, 6.0, 15.0}) {
      const double h = h_d * d, q = t1.flux(s, h);
      ASSERT_GT(q, 0.0);
      EXPECT_NEAR(t2.basal_friction_for_flux(q, h), t1.basal_friction_for_flux(q, h), 1e-7)
          << "s " << s << " h/d " << h_d;
      EXPECT_NEAR(t2.surface_and_plug(s, h).surface_velocity / t1.surface_and_plug(s, h).surface_velocity,
                  1.0, 1e-6)
          << "s " << s << " h/d " << h_d;
    }
}

// S = g h cos(theta) [tan(theta) - delta - T_b - mu_w h / W]: a deficit delta takes g h cos(theta)
// delta from the source at every (q, h). A deficit that added to the driving slope had passed,
// since the calibration fits the deficit's sign along with its size.
TEST(SlopeDeficit, LowersTheSourceByGravityTimesThicknessTimesTheDeficit) {
  const LayerProblem p = dry_drum(FrictionClosure::T1);
  LayerProblem p_deficit = p;
  p_deficit.slope_deficit = 0.02;
  const LayerPhysics without(p, 1.0, 1.25), with(p_deficit, 1.0, 1.25);
  for (const double h_d : {3.0, 10.0}) {
    const double h = h_d * d, q = without.flux(0.0, h);
    EXPECT_NEAR(with.source_for_flux(q, h) - without.source_for_flux(q, h), -g * std::cos(p.theta) * h * 0.02,
                1e-12)
        << "h/d " << h_d;
  }
}

// Bo = gamma cos(theta_C) / (rho_p g r_p^2) with the grain radius r_p = d / 2, which the Bond
// term of the deficit takes as Bo^(1/2); with the diameter for the radius it had passed.
TEST(SlopeDeficit, BondTermTakesTheBondNumberOfTheGrainRadius) {
  LayerProblem p = dry_drum(FrictionClosure::T1);
  p.surface_tension = 0.0365;
  p.contact_angle = 30.0 * deg;
  const double bond = 0.0365 * std::cos(30.0 * deg) / (rho_p * g * 0.25 * d * d);
  EXPECT_NEAR(p.bond_number() / bond, 1.0, 1e-14);
  p.slope_deficit = 0.01, p.slope_deficit_bond = 0.002, p.slope_deficit_froude = 0.05;
  const double froude = p.omega * p.omega * p.drum_radius / p.gravity;
  EXPECT_NEAR(p.total_slope_deficit(), 0.01 + 0.002 * std::sqrt(bond) + 0.05 * froude, 1e-15);
}

// Form A: tau = mu(I) P + c. The inverse in the shear rate must return the stress ratio the shear
// rate came from, cohesion included: with c in place of c / P it had passed, the T1 inverse and
// the dry tests not going through it.
TEST(CohesiveStress, StressRatioForShearRateInvertsTheShearRate) {
  RheologySpec spec;
  spec.dry = jop;
  spec.kappa_c = 0.3;
  const auto rheology = make_rheology(spec, {d, rho_p}, capillary_stress_scale(0.146, d));
  for (const double p : {5.0, 50.0, 500.0})
    for (const double share : {0.1, 0.5, 0.9}) {
      const double lo = rheology->yield_ratio(p), hi = rheology->limit_ratio(p);
      const double t = lo + share * (hi - lo);
      const double rate = rheology->shear_rate(p, t * p);
      ASSERT_GT(rate, 0.0);
      EXPECT_NEAR(rheology->stress_ratio_for_shear_rate(p, rate), t, 1e-10 * t)
          << "P " << p << " share " << share;
    }
}

// Form B: tau = mu(I_eff) (P + sigma_c). The shear rate diverges where tau / (P + sigma_c) reaches
// mu_2, so the limit ratio is mu_2 (P + sigma_c) / P: finite just below it, infinite at it.
TEST(EffectivePressure, LimitRatioIsWhereTheShearRateDiverges) {
  RheologySpec spec;
  spec.form = RheologyForm::effective_pressure;
  spec.dry = jop;
  spec.kappa_p = 0.5;
  const double sigma_c = 0.5 * capillary_stress_scale(0.146, d);
  const auto rheology = make_rheology(spec, {d, rho_p}, capillary_stress_scale(0.146, d));
  for (const double p : {5.0, 50.0, 500.0}) {
    const double limit = rheology->limit_ratio(p);
    EXPECT_NEAR(limit, jop.mu_2 * (p + sigma_c) / p, 1e-12 * limit) << "P " << p;
    EXPECT_TRUE(std::isfinite(rheology->shear_rate(p, (1.0 - 1e-9) * limit * p))) << "P " << p;
    EXPECT_FALSE(std::isfinite(rheology->shear_rate(p, limit * p))) << "P " << p;
  }
}

// A cohesive layer only just thicker than its plug moves almost as one block: its shape factor
// <u^2> / <u>^2 tends to 1. Without the plug's share plug u_plug^2 it had fallen to about the
// sheared fraction of the depth; the dry Bagnold test (no plug) had not seen it.
TEST(ShapeFactor, IsOneForALayerThatIsAlmostAllPlug) {
  RheologySpec spec;
  spec.dry = jop;
  spec.kappa_c = 0.3;
  const auto rheology = make_rheology(spec, {d, rho_p}, capillary_stress_scale(0.146, d));
  const double theta = 30.0 * deg, t = std::tan(theta);
  const InclinedLayer layer(*rheology, 0.55, rho_p, g * std::cos(theta));
  const double plug = layer.plug_depth(t);
  ASSERT_GT(plug, 5.0 * d);
  EXPECT_NEAR(layer.shape_factor(1.01 * plug, t), 1.0, 5e-3);
  EXPECT_GT(layer.shape_factor(1.01 * plug, t), 1.0);  // any shear makes <u^2> exceed <u>^2
}

}  // namespace
}  // namespace grainbridge::continuum
