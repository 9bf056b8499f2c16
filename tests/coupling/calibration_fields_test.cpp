#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/toml_input.hpp"
#include "continuum/rheology_file.hpp"
#include "coupling/calibration/calibration.hpp"
#include "coupling/calibration/calibration_output.hpp"
#include "tests/e2e/synthetic_fields.hpp"

using namespace grainbridge;
using namespace grainbridge::calibration;
namespace fs = std::filesystem;

namespace {

using namespace synthetic;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("gb_calibration_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

TEST(CalibrationFromFields, SelectsTheCoreOfTheFlowingLayerAndRecoversTheRheology) {
  TempDir tmp;
  const double gamma = 0.073;
  const double sigma_star = capillary_stress_scale(gamma, d);
  const double c = 0.4 * sigma_star;
  const auto dry = write_fields(tmp.path / "dry.h5", {});
  const auto wet = write_fields(tmp.path / "wet.h5", {c, -8.0, true});
  const auto result =
      calibrate({{dry, 0.0, 1.0, 30.0, std::nullopt}, {wet, gamma, 1.0, 32.0, std::nullopt}}, {});
  ASSERT_EQ(result.cases.size(), 2u);
  EXPECT_EQ(result.cases[0].selection.selected, expected_cells);
  EXPECT_EQ(result.cases[1].selection.selected, expected_cells);
  ASSERT_TRUE(result.dry);
  EXPECT_NEAR(result.mu_i.mu_s, 0.38, 1e-6);
  EXPECT_NEAR(result.mu_i.mu_2, 0.64, 1e-6);
  EXPECT_NEAR(result.mu_i.I_0, 0.279, 1e-6);
  ASSERT_TRUE(result.cases[1].cohesion);
  EXPECT_NEAR(result.cases[1].cohesion->c.value, c, 1e-6 * c);
  EXPECT_NEAR(result.kappa_c.value, 0.4, 1e-6);
  ASSERT_TRUE(result.cases[1].capillary_cohesion);
  EXPECT_NEAR(result.cases[1].capillary_cohesion->value, c, 1e-6 * c);
  ASSERT_TRUE(result.phi_bed && result.phi_layer);
  EXPECT_NEAR(result.phi_bed->value, 0.60, 1e-12);
  EXPECT_NEAR(result.phi_layer->value, 0.55, 1e-12);
  EXPECT_NEAR(result.phi_layer->half_width_95, 0.0, 1e-12);  // both cases hold the same layer
  EXPECT_TRUE(result.cohesive);
}

TEST(CalibrationFromFields, WritesARheologyFileInTheInterfacesLayout) {
  TempDir tmp;
  const auto dry = write_fields(tmp.path / "dry.h5", {});
  const auto wet = write_fields(tmp.path / "wet.h5", {10.0, -8.0, true});
  const auto result =
      calibrate({{dry, 0.0, 1.0, 30.0, std::nullopt}, {wet, 0.073, 1.0, 33.0, std::nullopt}}, {});
  write_calibration(result, tmp.path / "rheology.toml", tmp.path / "calibration.json");
  const auto doc = TomlDocument::load(tmp.path / "rheology.toml");
  const auto root = doc.root();
  const auto rheology = root.table("rheology");
  ASSERT_TRUE(rheology);
  EXPECT_EQ(rheology->string("model", ""), "mu_i_cohesive");
  EXPECT_NEAR(rheology->required_number("mu_s"), 0.38, 1e-5);
  EXPECT_NEAR(rheology->required_number("kappa_c"), result.kappa_c.value, 1e-5 * result.kappa_c.value);
  for (const char* table : {"layer", "drum", "theta"}) EXPECT_TRUE(root.table(table)) << table;
  // two cases, two angles: the theta line goes through both points
  EXPECT_TRUE(result.theta.fitted);
  std::ifstream json(tmp.path / "calibration.json");
  const auto j = nlohmann::json::parse(json);
  EXPECT_EQ(j["cases"][1]["cells_used"], expected_cells);
  EXPECT_EQ(j["mu_s"]["interval95"].size(), 2u);
}

TEST(CalibrationFromFields, AMissingDatasetIsAnInputErrorNamingIt) {
  TempDir tmp;
  const auto broken = write_fields(tmp.path / "broken.h5", {0.0, 0.0, false});
  try {
    calibrate({{broken, 0.0, 1.0, std::nullopt, std::nullopt}}, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inertial_number"), std::string::npos) << e.what();
  }
}

TEST(CalibrationFromFields, WetCasesWithoutADryCaseOrHeldLawAreRejected) {
  TempDir tmp;
  const auto wet = write_fields(tmp.path / "wet.h5", {10.0, -8.0, true});
  EXPECT_THROW(calibrate({{wet, 0.073, 1.0, std::nullopt, std::nullopt}}, {}), InputError);
  CalibrationOptions held;
  held.held_mu_i = paper_law;
  const auto result = calibrate({{wet, 0.073, 1.0, std::nullopt, std::nullopt}}, held);
  EXPECT_FALSE(result.dry);
  EXPECT_NEAR(result.cases[0].cohesion->c.value, 10.0, 1e-8);
}

TEST(CalibrationFromFields, AFitWithoutCellsFailsButStillReportsTheSelection) {
  TempDir tmp;
  const auto resting = write_fields(tmp.path / "resting.h5", {10.0, -8.0, true, false});
  CalibrationOptions held;
  held.held_mu_i = paper_law;
  const auto result = calibrate({{resting, 0.073, 1.0, std::nullopt, std::nullopt}}, held);
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.failure.find("got 0"), std::string::npos) << result.failure;
  EXPECT_EQ(result.cases[0].selection.selected, 0);
  EXPECT_GT(result.cases[0].selection.rejected_by.at(0).second, 0);
  write_calibration(result, tmp.path / "rheology.toml", tmp.path / "calibration.json");
  EXPECT_FALSE(fs::exists(tmp.path / "rheology.toml"));     // never a rheology file from a failed fit
  EXPECT_FALSE(fs::exists(tmp.path / "calibration.json"));  // the report of a good fit's name
  std::ifstream json(tmp.path / "calibration.failed.json");
  EXPECT_TRUE(nlohmann::json::parse(json).contains("error"));
}

// theta = 20 + 3 (Bo^(1/2) + 12 Fr) exactly, on three cases that share one Bond number: lambda
// cannot be separated from the slope, so the paper's 12 is kept.
TEST(ThetaLine, PassesThroughCollinearPointsWithThePapersLambda) {
  std::vector<ThetaPoint> points;
  for (double fr : {0.1, 0.15, 0.2}) points.push_back({1.0, fr, 20.0 + 3.0 * (1.0 + 12.0 * fr)});
  const auto line = fit_theta_line(points);
  EXPECT_TRUE(line.fitted);
  EXPECT_FALSE(line.lambda_fitted);
  EXPECT_DOUBLE_EQ(line.lambda, 12.0);
  EXPECT_NEAR(line.slope_deg, 3.0, 1e-10);
  EXPECT_NEAR(line.intercept_deg, 20.0, 1e-10);
  EXPECT_NEAR(line.r_squared, 1.0, 1e-12);
  EXPECT_FALSE(fit_theta_line({{1.0, 0.1, 26.0}}).fitted);
}

// With Bo and Fr both varying the lambda that collapses the cases is recovered: theta = 31 + 2.5
// (Bo^(1/2) + 7 Fr) on a 2 x 2 grid plus one more case.
TEST(ThetaLine, RecoversTheLambdaThatCollapsesTheCases) {
  std::vector<ThetaPoint> points;
  for (double bo : {0.0, 1.5, 3.0})
    for (double fr : {0.1, 0.2}) points.push_back({bo, fr, 31.0 + 2.5 * (std::sqrt(bo) + 7.0 * fr)});
  const auto line = fit_theta_line(points);
  ASSERT_TRUE(line.lambda_fitted);
  EXPECT_NEAR(line.lambda, 7.0, 1e-9);
  EXPECT_NEAR(line.slope_deg, 2.5, 1e-9);
  EXPECT_NEAR(line.intercept_deg, 31.0, 1e-9);
  EXPECT_NEAR(line.rms_deg, 0.0, 1e-9);
  EXPECT_LT(line.r_squared_paper, 1.0);  // lambda = 12 does not collapse them
}

// Fields coarse-grained at theta_C = 60 deg record it, and calibration divides c by the same
// sigma* = pi gamma d cos(theta_C) / d^2: kappa_c comes back exactly. A contradicting
// --contact-angle-deg is refused rather than mixing two scales.
TEST(CalibrationFromFields, TakesTheContactAngleTheFieldsWereCoarseGrainedWith) {
  TempDir tmp;
  const double gamma = 0.073, theta_c = std::numbers::pi / 3;
  const double c = 0.4 * capillary_stress_scale(gamma, d, theta_c);
  const auto dry = write_fields(tmp.path / "dry.h5", {});
  const auto wet = write_fields(tmp.path / "wet.h5", {c, -8.0, true});
  h5::File::open(wet, true).group("fields").set_attribute("contact_angle", theta_c);
  const std::vector<CaseInput> cases{{dry, 0.0, 1.0, 30.0, std::nullopt},
                                     {wet, gamma, 1.0, 32.0, std::nullopt}};
  const auto result = calibrate(cases, {});
  EXPECT_NEAR(result.kappa_c.value, 0.4, 1e-6);
  // the rheology file carries the angle, so that a prediction rebuilds the same sigma*
  write_calibration(result, tmp.path / "rheology.toml", tmp.path / "calibration.json");
  EXPECT_NEAR(continuum::read_rheology_file(tmp.path / "rheology.toml").problem.contact_angle, theta_c, 1e-6);
  CalibrationOptions given;
  given.contact_angle_deg = 60.0;
  EXPECT_NEAR(calibrate(cases, given).kappa_c.value, 0.4, 1e-6);
  given.contact_angle_deg = 0.0;
  EXPECT_THROW(calibrate(cases, given), InputError);
}
