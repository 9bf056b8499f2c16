// The upscaling on real DEM fields (tests/data/quick: the six cases of `grainbridge demo`, made by
// scripts/make_test_fields.py): the real `calibrate` on the four training cases, the real
// `predict` of every case with theta from the fitted theta(C_E) line. Targets (README, "Does the
// continuum predict the DEM?"): held-out cases within 10 % (dry) and 15 % (wet) of the DEM's
// h_max, training cases within 5 %.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "tests/e2e/program.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

using program::read;
using program::run;

namespace {

const fs::path data_root = fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "data";
const fs::path data = data_root / "quick";
// The drum each data set was run in (the base scene's [drum] and fill), as the sweep passes it.
const std::string quick_drum =
    " --drum-radius 0.04 --drum-depth 0.01 --fill-fraction 0.2784722 --lifter-diameter 0.002";
const std::string medium_drum =
    " --drum-radius 0.096 --drum-depth 0.01 --fill-fraction 0.3 --lifter-diameter 0.002";

struct Workspace {
  fs::path dir = fs::temp_directory_path() / ("gb_real_fields_" + std::to_string(::getpid()));
  Workspace() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Workspace() { fs::remove_all(dir); }
};

// calibrate over the training cases as the pipeline calls it (the sweep specs' options).
void calibrate(const json& cases, const fs::path& data, const std::string& drum, const fs::path& dir) {
  std::ostringstream files, gamma, rpm, theta, h_max;
  for (const auto& c : cases["cases"]) {
    if (c["role"] != "train") continue;
    files << " '" << (data / c["name"].get<std::string>() / "fields.h5").string() << "'";
    gamma << " " << c["surface_tension"].get<double>();
    rpm << " " << c["rpm"].get<double>();
    theta << " " << c["surface_slope_deg"].get<double>();
    h_max << " " << c["h_max"].get<double>();
  }
  const std::string args =
      "calibrate" + files.str() + " --surface-tension" + gamma.str() + " --rpm" + rpm.str() + " --theta-deg" +
      theta.str() + " --h-max" + h_max.str() + drum +
      " --shear-frame invariant --interface-factor 3 --shear-rate-factor 6 --interface-distance-d 1"
      " --out '" +
      (dir / "rheology.toml").string() + "'";
  ASSERT_EQ(run(args, dir / "calibrate.txt"), 0) << read(dir / "calibrate.txt");
}

}  // namespace

namespace {

struct Counts {
  int dry_test = 0, wet_test = 0, train = 0;
};

// What a data set is held to beyond the h_max targets. theta from the line is a reported
// quantity, not a target: a tolerance is asserted only where the line is good. A known miss is a
// training case measured above the 5 % in-sample target (README says which and why); it is still
// bounded, so that a regression shows.
struct Expectations {
  std::optional<double> theta_tolerance_deg;
  std::optional<double> min_theta_r_squared;
  std::map<std::string, double> known_in_sample_misses;  // case -> bound on |error|
};

// Calibrates on a data set's training cases and predicts every case, asserting the targets.
Counts predicts_within_targets(const fs::path& data, const std::string& drum, const Expectations& e) {
  Workspace w;
  const json cases = json::parse(read(data / "cases.json"));
  calibrate(cases, data, drum, w.dir);
  Counts n;
  const json calibration = json::parse(read(w.dir / "calibration.json"));
  EXPECT_TRUE(calibration["theta"]["fitted"].get<bool>());
  std::cout << "theta line: lambda " << calibration["theta"]["lambda"] << ", R^2 "
            << calibration["theta"]["r_squared"] << ", rms " << calibration["theta"]["rms_deg"] << " deg\n";
  if (e.min_theta_r_squared) {
    EXPECT_GT(calibration["theta"]["r_squared"].get<double>(), *e.min_theta_r_squared);
  }
  for (const char* measured : {"chi", "mu_w"}) EXPECT_TRUE(calibration[measured].is_object()) << measured;
  for (const auto& c : cases["cases"]) {
    const std::string name = c["name"];
    const fs::path out = w.dir / name;
    const int status =
        run("predict --rheology '" + (w.dir / "rheology.toml").string() + "' --rpm " +
                std::to_string(c["rpm"].get<double>()) + " --surface-tension " +
                std::to_string(c["surface_tension"].get<double>()) + " --out '" + out.string() + "'",
            w.dir / (name + ".txt"));
    EXPECT_EQ(status, 0) << name << ": " << read(w.dir / (name + ".txt"));
    if (status != 0) continue;
    const json prediction = json::parse(read(out / "prediction.json"));
    const double theta_error = prediction["theta_deg"].get<double>() - c["surface_slope_deg"].get<double>();
    if (e.theta_tolerance_deg) {
      EXPECT_LE(std::abs(theta_error), *e.theta_tolerance_deg) << name;
    }
    const bool dry = c["surface_tension"].get<double>() == 0.0;
    const double error = prediction["h_max"].get<double>() / c["h_max"].get<double>() - 1.0;
    std::cout << name << " (" << c["role"].get<std::string>() << "): h_max error " << 100.0 * error
              << " %, theta error " << theta_error << " deg\n";
    if (c["role"] == "test") {
      EXPECT_LE(std::abs(error), dry ? 0.10 : 0.15) << name;
      ++(dry ? n.dry_test : n.wet_test);
    } else {
      const auto miss = e.known_in_sample_misses.find(name);
      EXPECT_LE(std::abs(error), miss == e.known_in_sample_misses.end() ? 0.05 : miss->second) << name;
      ++n.train;
    }
  }
  // every training case matched by the slope deficit, dry ones too
  EXPECT_EQ(calibration["slope_deficit"]["cases"].get<int>(), n.train);
  return n;
}

}  // namespace

TEST(RealFieldsUpscaling, QuickDrumsCalibratedOnTrainingCasesPredictTheHeldOutCases) {
  // theta from the line: RMS 0.36 deg over the training cases, 0.5 deg at most on the held-out ones
  const Counts n = predicts_within_targets(data, quick_drum, {1.5, 0.9, {}});
  EXPECT_EQ(n.dry_test, 1);
  EXPECT_EQ(n.wet_test, 1);
  EXPECT_EQ(n.train, 4);
}

// tests/data/medium: the medium sweep (R = 48 d, 5 d deep), the 20 rpm cases held out. theta from
// the line: R^2 = 0.96, RMS 1.2 deg, 2.2 deg at most on any case (README, "Does the continuum
// predict the DEM?").
TEST(RealFieldsUpscaling, MediumDrumsCalibratedOnTrainingCasesPredictTheHeldOutCases) {
  const Counts n = predicts_within_targets(data_root / "medium", medium_drum, {3.0, 0.9, {}});
  EXPECT_EQ(n.dry_test, 1);
  EXPECT_EQ(n.wet_test, 3);
  EXPECT_EQ(n.train, 8);
}

// A mu(I) fit that does not converge gives no rheology file and exit 1 naming the fit.
TEST(RealFieldsUpscaling, ANonConvergedFitWritesNoRheologyFile) {
  Workspace w;
  const fs::path dry = data / "gamma0_rpm10" / "fields.h5";
  const int status = run(
      "calibrate '" + dry.string() +
          "' --surface-tension 0 --rpm 10 --max-fit-iterations 1 --drum-radius 0.04"
          " --drum-depth 0.01 --interface-factor 3 --shear-rate-factor 6 --interface-distance-d 1 --out '" +
          (w.dir / "rheology.toml").string() + "'",
      w.dir / "calibrate.txt");
  EXPECT_EQ(status, 1) << read(w.dir / "calibrate.txt");
  EXPECT_FALSE(fs::exists(w.dir / "rheology.toml"));
  EXPECT_NE(read(w.dir / "calibrate.txt").find("did not converge"), std::string::npos)
      << read(w.dir / "calibrate.txt");
  EXPECT_TRUE(json::parse(read(w.dir / "calibration.failed.json")).contains("error"));
  EXPECT_FALSE(fs::exists(w.dir / "calibration.json"));
}

// Dry cells of one rotation rate see no saturation of mu(I): mu_2 and I_0 ran off together to
// 7e9 and 2e10 with intervals of zero width, and exit 0. Such a law is refused, naming it.
TEST(RealFieldsUpscaling, OneDryRotationRateGivesNoRheologyButADegenerateLawNamed) {
  Workspace w;
  const int status =
      run("calibrate '" + (data / "gamma0_rpm10" / "fields.h5").string() +
              "' --surface-tension 0 --rpm 10 --interface-factor 3 --shear-rate-factor 6 --out '" +
              (w.dir / "rheology.toml").string() + "'",
          w.dir / "calibrate.txt");
  EXPECT_EQ(status, 1) << read(w.dir / "calibrate.txt");
  EXPECT_NE(read(w.dir / "calibrate.txt").find("degenerate law (mu_s = "), std::string::npos)
      << read(w.dir / "calibrate.txt");
  EXPECT_NE(read(w.dir / "calibrate.txt").find("two or more rotation rates"), std::string::npos);
  EXPECT_FALSE(fs::exists(w.dir / "rheology.toml"));
}

// A wrong --rpm (0.1 for fields of 10 rpm) makes the end plates' friction negative in the layer
// measure. The fit fails naming the key and the likely cause, not the line of an internal file.
TEST(RealFieldsUpscaling, ACalibrationOutsideTheRheologyRangesFailsNamingTheKey) {
  Workspace w;
  const int status =
      run("calibrate '" + (data / "gamma0.0365_rpm10" / "fields.h5").string() + "' --rpm 0.1 --mu-from '" +
              (fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "rheology" / "jop_glass_beads.toml").string() +
              "' --out '" + (w.dir / "rheology.toml").string() + "'",
          w.dir / "calibrate.txt");
  const std::string text = read(w.dir / "calibrate.txt");
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("outside its ranges: key 'layer.mu_w'"), std::string::npos) << text;
  EXPECT_EQ(text.find("calibrated rheology:"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(w.dir / "rheology.toml"));
}

// The fields record the surface tension and F0 they were coarse-grained with (not the angle): a
// case given another gamma, or an angle that changes F0, would put kappa_c on another scale.
TEST(RealFieldsUpscaling, ASurfaceTensionOrContactAngleContradictingTheFieldsIsRefused) {
  Workspace w;
  const std::string calibrate =
      "calibrate '" + (data / "gamma0.0365_rpm10" / "fields.h5").string() + "' --rpm 10 --mu-from '" +
      (fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "rheology" / "jop_glass_beads.toml").string() +
      "' --out '" + (w.dir / "rheology.toml").string() + "'";
  EXPECT_EQ(run(calibrate + " --surface-tension 0.073", w.dir / "gamma.txt"), 2);
  EXPECT_NE(read(w.dir / "gamma.txt").find("coarse-grained with surface tension 0.0365 N/m"),
            std::string::npos)
      << read(w.dir / "gamma.txt");
  EXPECT_EQ(run(calibrate + " --surface-tension 0.0365 --contact-angle-deg 30", w.dir / "angle.txt"), 2);
  EXPECT_NE(read(w.dir / "angle.txt").find("the capillary scales would differ"), std::string::npos)
      << read(w.dir / "angle.txt");
  EXPECT_FALSE(fs::exists(w.dir / "rheology.toml"));
}

// A failed fit leaves an earlier good rheology file and its report as they were (the rheology's
// comment points to that report), and the next good fit removes the failure report.
TEST(RealFieldsUpscaling, AFailedFitLeavesTheEarlierGoodPairAlone) {
  Workspace w;
  const std::string calibrate =
      "calibrate '" + (data / "gamma0_rpm10" / "fields.h5").string() + "' '" +
      (data / "gamma0_rpm20" / "fields.h5").string() +
      "' --surface-tension 0 0 --rpm 10 20 --drum-radius 0.04 --drum-depth 0.01 --interface-factor 3"
      " --shear-rate-factor 6 --interface-distance-d 1 --out '" +
      (w.dir / "rheology.toml").string() + "'";
  ASSERT_EQ(run(calibrate, w.dir / "good.txt"), 0) << read(w.dir / "good.txt");
  const std::string rheology = read(w.dir / "rheology.toml"), report = read(w.dir / "calibration.json");
  EXPECT_EQ(run(calibrate + " --max-fit-iterations 1", w.dir / "bad.txt"), 1) << read(w.dir / "bad.txt");
  EXPECT_NE(read(w.dir / "bad.txt").find("are left as they were"), std::string::npos)
      << read(w.dir / "bad.txt");
  EXPECT_EQ(read(w.dir / "rheology.toml"), rheology);
  EXPECT_EQ(read(w.dir / "calibration.json"), report);
  EXPECT_TRUE(json::parse(read(w.dir / "calibration.failed.json")).contains("error"));
  ASSERT_EQ(run(calibrate, w.dir / "good.txt"), 0) << read(w.dir / "good.txt");
  EXPECT_FALSE(fs::exists(w.dir / "calibration.failed.json"));
}

// predict --map: a grid in one process, one CSV row per point, the unsolvable points with their reason.
TEST(PredictMap, AGridInOneProcess) {
  Workspace w;
  const json cases = json::parse(read(data / "cases.json"));
  calibrate(cases, data, quick_drum, w.dir);
  ASSERT_EQ(run("predict --rheology '" + (w.dir / "rheology.toml").string() +
                    "' --map --map-rpm 10 20 3 --map-surface-tension 0 0.0365 2 --out '" +
                    (w.dir / "map").string() + "'",
                w.dir / "map.txt"),
            0)
      << read(w.dir / "map.txt");
  std::istringstream csv(read(w.dir / "map" / "map.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "rpm,surface_tension,Fr,Bo,C_E,theta_deg,h_max,h_max_d,converged,wall_time,error");
  int rows = 0, solved = 0;
  while (std::getline(csv, line)) {
    ++rows;
    solved += line.find(",1,") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(rows, 6);
  EXPECT_GE(solved, 2);  // the wet points
  EXPECT_NE(read(w.dir / "map.txt").find("ms per point"), std::string::npos);
}
