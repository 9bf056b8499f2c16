// `grainbridge calibrate` output is a rheology file that `grainbridge predict --rheology` accepts:
// the real program on synthetic fields with known mu(I) and cohesion.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "coarse_grain/fields/fields.hpp"
#include "tests/e2e/program.hpp"
#include "tests/e2e/synthetic_fields.hpp"

namespace fs = std::filesystem;

using program::read;
using program::run;

TEST(CalibrateThenPredict, TheCalibratedRheologyFileIsAcceptedByPredict) {
  const fs::path dir = fs::temp_directory_path() / ("gb_e2e_calpred_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  synthetic::write_fields(dir / "dry.h5", {});
  synthetic::write_fields(dir / "wet.h5", {12.0, -8.0, true});
  ASSERT_EQ(run("calibrate '" + (dir / "dry.h5").string() + "' '" + (dir / "wet.h5").string() +
                    "' --surface-tension 0 0.073 --rpm 1 --theta-deg 30 33 --out '" +
                    (dir / "rheology.toml").string() + "'",
                dir / "calibrate.txt"),
            0)
      << read(dir / "calibrate.txt");
  const auto calibration = nlohmann::json::parse(read(dir / "calibration.json"));
  EXPECT_NEAR(calibration["mu_s"]["value"].get<double>(), 0.38, 1e-6);
  EXPECT_NEAR(calibration["cases"][1]["c"]["value"].get<double>(), 12.0, 1e-6);
  // exit 0 (converged) or 1 (no steady layer for these numbers), never 2 (file rejected)
  const int predict = run("predict --rheology '" + (dir / "rheology.toml").string() +
                              "' --rpm 15 --surface-tension 0.073 --out '" + (dir / "predict").string() + "'",
                          dir / "predict.txt");
  EXPECT_TRUE(predict == 0 || predict == 1) << "exit " << predict << ": " << read(dir / "predict.txt");
  fs::remove_all(dir);
}

// Fields without a surface_tension attribute (coarse-grained from dumps, or before coarse-grain
// recorded a dry run's 0, as this file was): the error says where the attribute comes from and
// what to give, where it had said only "give --surface-tension".
TEST(CalibrateThenPredict, FieldsWithoutSurfaceTensionAskForIt) {
  const fs::path dir = fs::temp_directory_path() / ("gb_e2e_calnogamma_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path dry =
      fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "data" / "quick" / "gamma0_rpm10" / "fields.h5";
  EXPECT_EQ(run("calibrate '" + dry.string() + "' --rpm 10 --theta-deg 32 --out '" +
                    (dir / "rheology.toml").string() + "'",
                dir / "calibrate.txt"),
            2);
  EXPECT_NE(read(dir / "calibrate.txt")
                .find("no surface_tension attribute (coarse-grain records the one given with "
                      "--surface-tension or the one a snapshots.h5 records; dumps record none): give "
                      "--surface-tension, 0 for a dry case"),
            std::string::npos)
      << read(dir / "calibrate.txt");
  fs::remove_all(dir);
}

// coarse-grain takes the surface tension a run's snapshots.h5 records when none is given: 0 for a
// dry run, so that its fields say they are dry, and the wet scene's own; one given wins.
TEST(CalibrateThenPredict, CoarseGrainRecordsTheRunsOwnSurfaceTension) {
  const fs::path dir = fs::temp_directory_path() / ("gb_e2e_cggamma_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cases = fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases";
  const auto recorded = [&](const std::string& scene, const std::string& options) {
    const fs::path run_dir = dir / scene, fields = dir / (scene + std::to_string(options.size()) + ".h5");
    if (!fs::exists(run_dir / "snapshots.h5")) {
      EXPECT_EQ(run("run '" + (cases / scene).string() + "' --steps 0 --out '" + run_dir.string() + "'",
                    dir / "run.txt"),
                0)
          << read(dir / "run.txt");
    }
    EXPECT_EQ(run("coarse-grain '" + (run_dir / "snapshots.h5").string() + "' --out '" + fields.string() +
                      "' " + options,
                  dir / "cg.txt"),
              0)
        << read(dir / "cg.txt");
    return grainbridge::coarse_grain::read_fields_parameters(fields).at("surface_tension");
  };
  EXPECT_EQ(recorded("drum_quick_dry.toml", ""), 0.0);
  EXPECT_NE(read(dir / "cg.txt").find("surface tension 0 N/m, contact angle 0 deg: as the scene "),
            std::string::npos)
      << read(dir / "cg.txt");
  EXPECT_EQ(recorded("drum_quick_wet.toml", ""), 0.0365);  // the scene's [liquid] surface_tension
  EXPECT_EQ(recorded("drum_quick_wet.toml", "--surface-tension 0.073"), 0.073);
  fs::remove_all(dir);
}

// --dry takes its file as a dry case's fields: wet fields given there were refused with
// "--surface-tension gives 0 N/m", an option nobody had given.
TEST(CalibrateThenPredict, WetFieldsGivenAsDryNameDry) {
  const fs::path dir = fs::temp_directory_path() / ("gb_e2e_calwetdry_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path quick = fs::path(GRAINBRIDGE_SOURCE_DIR) / "tests" / "data" / "quick";
  const fs::path wet = quick / "gamma0.0365_rpm10" / "fields.h5",
                 wet2 = quick / "gamma0.0365_rpm20" / "fields.h5";
  EXPECT_EQ(run("calibrate '" + wet.string() + "' --rpm 10 --dry '" + wet2.string() + "' --out '" +
                    (dir / "rheology.toml").string() + "'",
                dir / "calibrate.txt"),
            2);
  const std::string log = read(dir / "calibrate.txt");
  EXPECT_NE(log.find(wet2.string() + ": coarse-grained with surface tension 0.0365 N/m, --dry (the fields of "
                                     "a dry case) gives 0 N/m"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("--surface-tension gives"), std::string::npos) << log;
  fs::remove_all(dir);
}
