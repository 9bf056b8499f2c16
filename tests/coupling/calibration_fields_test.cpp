#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/toml_input.hpp"
#include "coupling/calibration/calibration.hpp"
#include "coupling/calibration/calibration_output.hpp"

using namespace grainbridge;
using namespace grainbridge::calibration;
namespace fs = std::filesystem;

namespace {

const MuI paper_law{0.38, 0.64, 0.279};
constexpr int n = 40;            // 40 x 40 cells of 2 mm, centres at -39 mm ... 39 mm
constexpr double d = 1.9e-3;     // so that the 2 d distances fall between cell centres
constexpr double surface_y = 0.02;  // empty above
// Rows 0 < y < 20 mm flow, rows below are the bed. With d = 1.9 mm the rows 3 ... 17 mm are
// more than 2 d from both the surface (first empty centre 21 mm) and the interface (first bed
// centre -1 mm): 8 rows of 40 cells.
constexpr int expected_cells = 8 * n;

double centre(int k) { return -0.039 + 0.002 * k; }

struct Layout {
  double cohesion = 0.0;           // Pa, built in through the capillary stress
  double capillary_pressure = 0.0; // Pa, tensile < 0
  bool with_inertial_number = true;
  bool flowing = true;             // false: a resting pile, nothing passes the selection
};

// A synthetic FIELDS.h5 whose flowing cells obey tau = mu(I) P + c exactly, the contact stress
// following the dry law and the capillary stress carrying c (effective stress, Badetti 2018).
fs::path write_fields(const fs::path& path, const Layout& layout) {
  std::vector<double> p(n * n), tau(n * n), inertial(n * n), eps(n * n), phi(n * n), p_err(n * n), tau_err(n * n);
  std::vector<double> stress(9 * n * n, 0.0), cap(9 * n * n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      const double y = centre(j);
      const double I = std::exp(std::log(0.01) + (std::log(2.0) - std::log(0.01)) * i / (n - 1));
      const bool dense = y < surface_y;
      const double p_cont = 1000.0 + 50.0 * j;
      const double mu = paper_law(I);
      const double p_cap = layout.capillary_pressure;
      const double tau_cap = layout.cohesion + mu * p_cap;
      cap[9 * k + 0] = p_cap + tau_cap;
      cap[9 * k + 4] = p_cap - tau_cap;
      stress[9 * k + 0] = p_cont + mu * p_cont + cap[9 * k + 0];
      stress[9 * k + 4] = p_cont - mu * p_cont + cap[9 * k + 4];
      p[k] = dense ? p_cont + p_cap : std::nan("");
      tau[k] = dense ? mu * p_cont + tau_cap : std::nan("");
      inertial[k] = dense ? I : std::nan("");
      eps[k] = layout.flowing && dense && y > 0.0 ? 100.0 : 0.0;
      phi[k] = !dense ? 0.0 : (y > 0.0 ? 0.55 : 0.60);
      p_err[k] = 0.005 * std::abs(p[k]);
      tau_err[k] = 0.01 * std::abs(tau[k]);
    }
  const auto file = h5::File::create(path);
  const auto root = file.create_group("fields");
  std::vector<double> axis(n);
  for (int k = 0; k < n; ++k) axis[k] = centre(k);
  root.write("grid/x", axis);
  root.write("grid/y", axis);
  root.set_attribute("mean_diameter", d);
  root.set_attribute("particle_density", 2460.0);
  root.set_attribute("width", 1.0e-3);
  const h5::Dims scalar{n, n}, tensor{n, n, 3, 3};
  root.write("pressure", p.data(), scalar);
  root.write("shear_stress", tau.data(), scalar);
  if (layout.with_inertial_number) root.write("inertial_number", inertial.data(), scalar);
  root.write("shear_strain_rate_paper", eps.data(), scalar);
  root.write("solid_fraction", phi.data(), scalar);
  root.write("pressure_error", p_err.data(), scalar);
  root.write("shear_stress_error", tau_err.data(), scalar);
  root.write("stress", stress.data(), tensor);
  root.write("stress_capillary", cap.data(), tensor);
  return path;
}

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
  const auto result = calibrate({{dry, 0.0, 1.0, 30.0}, {wet, gamma, 1.0, 32.0}}, {});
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
  EXPECT_NEAR(result.phi_bed, 0.60, 1e-12);
  EXPECT_NEAR(result.phi_layer, 0.55, 1e-12);
  EXPECT_TRUE(result.cohesive);
}

TEST(CalibrationFromFields, WritesARheologyFileInTheInterfacesLayout) {
  TempDir tmp;
  const auto dry = write_fields(tmp.path / "dry.h5", {});
  const auto wet = write_fields(tmp.path / "wet.h5", {10.0, -8.0, true});
  const auto result = calibrate({{dry, 0.0, 1.0, 30.0}, {wet, 0.073, 1.0, 33.0}}, {});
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
    calibrate({{broken, 0.0, 1.0, std::nullopt}}, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inertial_number"), std::string::npos) << e.what();
  }
}

TEST(CalibrationFromFields, WetCasesWithoutADryCaseOrHeldLawAreRejected) {
  TempDir tmp;
  const auto wet = write_fields(tmp.path / "wet.h5", {10.0, -8.0, true});
  EXPECT_THROW(calibrate({{wet, 0.073, 1.0, std::nullopt}}, {}), InputError);
  CalibrationOptions held;
  held.held_mu_i = paper_law;
  const auto result = calibrate({{wet, 0.073, 1.0, std::nullopt}}, held);
  EXPECT_FALSE(result.dry);
  EXPECT_NEAR(result.cases[0].cohesion->c.value, 10.0, 1e-8);
}

TEST(CalibrationFromFields, AFitWithoutCellsFailsButStillReportsTheSelection) {
  TempDir tmp;
  const auto resting = write_fields(tmp.path / "resting.h5", {10.0, -8.0, true, false});
  CalibrationOptions held;
  held.held_mu_i = paper_law;
  const auto result = calibrate({{resting, 0.073, 1.0, std::nullopt}}, held);
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.failure.find("0"), std::string::npos) << result.failure;
  EXPECT_EQ(result.cases[0].selection.selected, 0);
  EXPECT_GT(result.cases[0].selection.rejected_by.at(0).second, 0);
  write_calibration(result, tmp.path / "rheology.toml", tmp.path / "calibration.json");
  EXPECT_FALSE(fs::exists(tmp.path / "rheology.toml"));  // never a rheology file from a failed fit
  std::ifstream json(tmp.path / "calibration.json");
  EXPECT_TRUE(nlohmann::json::parse(json).contains("error"));
}

TEST(ThetaLine, PassesThroughCollinearPoints) {
  const auto line = fit_theta_line({{2.0, 26.0}, {3.0, 29.0}, {4.0, 32.0}});
  EXPECT_TRUE(line.fitted);
  EXPECT_NEAR(line.slope_deg, 3.0, 1e-12);
  EXPECT_NEAR(line.intercept_deg, 20.0, 1e-12);
  EXPECT_FALSE(fit_theta_line({{2.0, 26.0}}).fitted);
}
