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
#include <nlohmann/json.hpp>

#include "tests/e2e/program.hpp"
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

using program::read;
using program::run;

namespace {

const fs::path data = fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "data" / "quick";

struct Workspace {
  fs::path dir = fs::temp_directory_path() / ("gb_real_fields_" + std::to_string(::getpid()));
  Workspace() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Workspace() { fs::remove_all(dir); }
};

// calibrate over the training cases as the pipeline calls it (cases/sweeps/demo.toml's options).
void calibrate(const json& cases, const fs::path& dir) {
  std::ostringstream files, gamma, rpm, theta, h_max;
  for (const auto& c : cases["cases"]) {
    if (c["role"] != "train") continue;
    files << " '" << (data / c["name"].get<std::string>() / "fields.h5").string() << "'";
    gamma << " " << c["surface_tension"].get<double>();
    rpm << " " << c["rpm"].get<double>();
    theta << " " << c["surface_slope_deg"].get<double>();
    h_max << " " << c["h_max"].get<double>();
  }
  const std::string args = "calibrate" + files.str() + " --surface-tension" + gamma.str() + " --rpm" + rpm.str() +
                           " --theta-deg" + theta.str() + " --h-max" + h_max.str() +
                           " --drum-radius 0.04 --drum-depth 0.01 --fill-fraction 0.2777778 --lifter-diameter 0.002"
                           " --shear-frame invariant --interface-factor 3 --shear-rate-factor 6 --interface-distance-d 1"
                           " --out '" + (dir / "rheology.toml").string() + "'";
  ASSERT_EQ(run(args, dir / "calibrate.txt"), 0) << read(dir / "calibrate.txt");
}

}  // namespace

TEST(RealFieldsUpscaling, CalibratedOnTrainingCasesPredictsTheHeldOutCases) {
  Workspace w;
  const json cases = json::parse(read(data / "cases.json"));
  calibrate(cases, w.dir);
  const json calibration = json::parse(read(w.dir / "calibration.json"));
  ASSERT_TRUE(calibration["theta"]["fitted"].get<bool>());
  EXPECT_GT(calibration["theta"]["r_squared"].get<double>(), 0.9);
  for (const char* measured : {"chi", "mu_w"}) EXPECT_TRUE(calibration[measured].is_object()) << measured;
  EXPECT_EQ(calibration["slope_deficit"]["cases"].get<int>(), 4);  // every training case matched, dry ones too
  int dry_test = 0, wet_test = 0;
  for (const auto& c : cases["cases"]) {
    const std::string name = c["name"];
    const fs::path out = w.dir / name;
    const int status = run("predict --rheology '" + (w.dir / "rheology.toml").string() + "' --rpm " +
                               std::to_string(c["rpm"].get<double>()) + " --surface-tension " +
                               std::to_string(c["surface_tension"].get<double>()) + " --out '" + out.string() + "'",
                           w.dir / (name + ".txt"));
    ASSERT_EQ(status, 0) << name << ": " << read(w.dir / (name + ".txt"));
    const json prediction = json::parse(read(out / "prediction.json"));
    EXPECT_NEAR(prediction["theta_deg"].get<double>(), c["surface_slope_deg"].get<double>(), 1.0) << name;  // the line
    const bool dry = c["surface_tension"].get<double>() == 0.0;
    const double error = prediction["h_max"].get<double>() / c["h_max"].get<double>() - 1.0;
    std::cout << name << " (" << c["role"].get<std::string>() << "): h_max error " << 100.0 * error << " %\n";
    if (c["role"] == "test") {
      EXPECT_LE(std::abs(error), dry ? 0.10 : 0.15) << name;
      ++(dry ? dry_test : wet_test);
    } else {
      EXPECT_LE(std::abs(error), 0.05) << name;
    }
  }
  EXPECT_EQ(dry_test, 1);
  EXPECT_EQ(wet_test, 1);
}

// A mu(I) fit that does not converge gives no rheology file and exit 1 naming the fit.
TEST(RealFieldsUpscaling, ANonConvergedFitWritesNoRheologyFile) {
  Workspace w;
  const fs::path dry = data / "gamma0_rpm10" / "fields.h5";
  const int status = run("calibrate '" + dry.string() + "' --surface-tension 0 --rpm 10 --max-fit-iterations 1 --drum-radius 0.04"
                         " --drum-depth 0.01 --interface-factor 3 --shear-rate-factor 6 --interface-distance-d 1 --out '" +
                             (w.dir / "rheology.toml").string() + "'",
                         w.dir / "calibrate.txt");
  EXPECT_EQ(status, 1) << read(w.dir / "calibrate.txt");
  EXPECT_FALSE(fs::exists(w.dir / "rheology.toml"));
  EXPECT_NE(read(w.dir / "calibrate.txt").find("did not converge"), std::string::npos) << read(w.dir / "calibrate.txt");
  EXPECT_TRUE(json::parse(read(w.dir / "calibration.json")).contains("error"));
}

// predict --map: a grid in one process, one CSV row per point, the unsolvable points with their reason.
TEST(PredictMap, AGridInOneProcess) {
  Workspace w;
  const json cases = json::parse(read(data / "cases.json"));
  calibrate(cases, w.dir);
  ASSERT_EQ(run("predict --rheology '" + (w.dir / "rheology.toml").string() +
                    "' --map --map-rpm 10 20 3 --map-surface-tension 0 0.0365 2 --out '" + (w.dir / "map").string() + "'",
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
