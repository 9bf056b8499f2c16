// Forms B and C of the cohesive rheology (docs/continuum.md) against their defining identities, and the
// rheology file: its reader and its writer, which reads back to the same doubles.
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

// drum.contact_angle_deg took 90 degrees, which every scene and option refuses (cos(pi / 2) is
// 6e-17, not 0): it takes their range, [0, 90), on read.
TEST(RheologyFile, AContactAngleOfNinetyDegreesOrMoreIsRefusedOnRead) {
  const auto drum = [](const std::string& angle) {
    return parse_rheology_file("[rheology]\nmodel = \"mu_i\"\n[drum]\ncontact_angle_deg = " + angle + "\n",
                               "r.toml");
  };
  EXPECT_DOUBLE_EQ(drum("89.5").problem.contact_angle, 89.5 * M_PI / 180.0);
  for (const char* angle : {"90.0", "120.0", "-1.0"})
    EXPECT_THAT([&] { drum(angle); },
                testing::ThrowsMessage<InputError>(testing::HasSubstr(
                    "r.toml:4: key 'drum.contact_angle_deg': expected a number in [0, 90), got " +
                    std::string(angle).substr(0, std::string(angle).find(".0")))))
        << angle;
}

// h_min_d = 1000 had been read and solved to h_max = 2000 d in a drum 20 d across.
TEST(RheologyFile, HMinDAboveOneDiameterIsRefused) {
  EXPECT_THAT([] { parse_rheology_file("[rheology]\n[layer]\nh_min_d = 5.0\n", "r.toml"); },
              testing::ThrowsMessage<InputError>(
                  testing::AllOf(testing::HasSubstr("r.toml:3"), testing::HasSubstr("key 'layer.h_min_d'"),
                                 testing::HasSubstr("a number in (0, 1], got 5"))));
  EXPECT_DOUBLE_EQ(parse_rheology_file("[rheology]\n[layer]\nh_min_d = 1.0\n", "r.toml").problem.h_min_d,
                   1.0);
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

// The theta line is an angle only where it is used: C_E > 0 always, and a steep line fitted far
// from C_E = 0 crosses zero there (calibrate's --theta-deg 5 20 60 85 gave -17.5 deg). predict
// checks the angle at each point it solves.
TEST(RheologyFile, AThetaLineMayCrossZeroBelowTheCeItIsUsedAt) {
  const auto file =
      parse_rheology_file("[rheology]\n[theta]\nintercept_deg = -17.5\nslope_deg = 20.0\n", "r.toml");
  ASSERT_TRUE(file.theta_fit);
  EXPECT_DOUBLE_EQ(file.theta_fit->theta_deg(2.0), 22.5);
  EXPECT_THAT(
      [] { parse_rheology_file("[rheology]\n[theta]\nintercept_deg = nan\nslope_deg = 1.0\n", "r.toml"); },
      testing::ThrowsMessage<InputError>(testing::HasSubstr("theta.intercept_deg")));
}

// Every value the file carries, none of them a default, and numbers that 6 digits would round.
RheologyFile unusual_file(const std::string& model) {
  RheologyFile f;
  f.model = model;
  LayerProblem& p = f.problem;
  p.rheology.dry = {0.38123456789, 0.6431, 1.0 / 3.0};
  if (model == "mu_i_effective_pressure") p.rheology.form = RheologyForm::effective_pressure;
  if (model == "mu_i_tabulated") p.rheology.form = RheologyForm::tabulated;
  p.rheology.kappa_c = model == "mu_i_cohesive" ? 0.123456789 : 0.0;
  p.rheology.kappa_p = model == "mu_i_effective_pressure" ? 0.7 : 0.0;
  if (model == "mu_i_tabulated") p.rheology.table = {{0.0, {0.3, 0.6, 0.2}}, {2.5, {0.41, 0.7, 0.25}}};
  p.phi_layer = 0.5512345;
  p.phi_bed = 0.6;
  p.chi = 1.1;
  p.mu_w = 0.25;
  p.slope_deficit = -0.0123;
  p.slope_deficit_bond = 0.002;
  p.slope_deficit_froude = 0.5;
  p.closure = FrictionClosure::T2;
  p.inertia = false;
  p.scheme = SourceScheme::implicit_euler;
  p.upstream_offset = 0.02;
  p.h_min_d = 0.1;
  p.drum_radius = 0.04;
  p.drum_depth = 0.01;
  p.fill_fraction = 0.27847;
  p.grains = {2.0e-3, 2500.0};
  p.contact_angle = 0.3;
  p.gravity = 9.80665;
  f.theta_fit = ThetaFit{31.5, 2.25, 9.0};
  return f;
}

void expect_same(const RheologyFile& a, const RheologyFile& b) {
  const LayerProblem &p = a.problem, &q = b.problem;
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(p.rheology.form, q.rheology.form);
  if (a.model != "mu_i_tabulated") {
    EXPECT_EQ(p.rheology.dry.mu_s, q.rheology.dry.mu_s);
    EXPECT_EQ(p.rheology.dry.mu_2, q.rheology.dry.mu_2);
    EXPECT_EQ(p.rheology.dry.I_0, q.rheology.dry.I_0);
  }
  EXPECT_EQ(p.rheology.kappa_c, q.rheology.kappa_c);
  EXPECT_EQ(p.rheology.kappa_p, q.rheology.kappa_p);
  ASSERT_EQ(p.rheology.table.size(), q.rheology.table.size());
  for (std::size_t k = 0; k < p.rheology.table.size(); ++k) {
    EXPECT_EQ(p.rheology.table[k].eta, q.rheology.table[k].eta);
    EXPECT_EQ(p.rheology.table[k].coefficients.mu_2, q.rheology.table[k].coefficients.mu_2);
  }
  for (auto member :
       {&LayerProblem::phi_layer, &LayerProblem::phi_bed, &LayerProblem::chi, &LayerProblem::mu_w,
        &LayerProblem::slope_deficit, &LayerProblem::slope_deficit_bond, &LayerProblem::slope_deficit_froude,
        &LayerProblem::upstream_offset, &LayerProblem::h_min_d, &LayerProblem::drum_radius,
        &LayerProblem::drum_depth, &LayerProblem::fill_fraction, &LayerProblem::gravity})
    EXPECT_EQ(p.*member, q.*member);
  EXPECT_EQ(p.closure, q.closure);
  EXPECT_EQ(p.inertia, q.inertia);
  EXPECT_EQ(p.scheme, q.scheme);
  EXPECT_EQ(p.grains.diameter, q.grains.diameter);
  EXPECT_EQ(p.grains.density, q.grains.density);
  EXPECT_DOUBLE_EQ(p.contact_angle, q.contact_angle);  // through degrees: within an ulp or two
  ASSERT_EQ(a.theta_fit.has_value(), b.theta_fit.has_value());
  EXPECT_EQ(a.theta_fit->intercept_deg, b.theta_fit->intercept_deg);
  EXPECT_EQ(a.theta_fit->slope_deg, b.theta_fit->slope_deg);
  EXPECT_EQ(a.theta_fit->lambda, b.theta_fit->lambda);
}

TEST(RheologyFile, WriterReadsBackToTheSameDoublesForEveryModel) {
  for (const char* model : {"mu_i", "mu_i_cohesive", "mu_i_effective_pressure", "mu_i_tabulated"}) {
    SCOPED_TRACE(model);
    const RheologyFile f = unusual_file(model);
    expect_same(f, parse_rheology_file(rheology_file_text(f), "written.toml"));
  }
}

TEST(RheologyFile, WriterPutsTheNotesBesideTheirKeys) {
  RheologyFileNotes notes;
  notes.header = {"made by a test"};
  notes.comments = {{"rheology.mu_s", "95 % interval [0.37, 0.39]"}, {"theta", "fitted over 4 cases"}};
  const std::string text = rheology_file_text(unusual_file("mu_i"), notes);
  EXPECT_EQ(text.rfind("# made by a test\n", 0), 0u) << text;
  EXPECT_THAT(text, ::testing::HasSubstr("mu_s = 0.38123456789  # 95 % interval [0.37, 0.39]\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("[theta]  # fitted over 4 cases\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("\nfill_fraction = 0.27847\n"));
}

}  // namespace
}  // namespace grainbridge::continuum
