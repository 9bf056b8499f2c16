// `grainbridge predict` end to end through the installed binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/scales.hpp"

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct CommandResult {
  int status;
  std::string err;
};

CommandResult predict(const std::string& arguments, const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path err = dir / "stderr.txt";
  const std::string command = std::string(GRAINBRIDGE_BINARY) + " predict " + arguments + " --out " +
                              (dir / "out").string() + " >/dev/null 2>" + err.string();
  const int raw = std::system(command.c_str());
  return {WEXITSTATUS(raw), read_text(err)};
}

const std::string case_file = std::string(GRAINBRIDGE_SOURCE_DIR) + "/cases/rheology/jop_glass_beads.toml";

TEST(PredictCommand, WritesPredictionJsonAndProfileCsv) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_ok";
  fs::remove_all(dir);
  const CommandResult run =
      predict("--rheology " + case_file + " --rpm 15 --surface-tension 0.0365 --cells 100", dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(read_text(dir / "out" / "prediction.json"));
  for (const char* key : {"h_max", "h_max_d", "s_at_h_max", "theta_deg", "Fr", "Bo", "C_E", "We", "We_paper",
                          "converged", "snes_iterations", "residual_norm_final", "wall_time", "parameters"})
    EXPECT_TRUE(json.contains(key)) << key;
  EXPECT_TRUE(json["converged"].get<bool>());
  EXPECT_NEAR(json["h_max_d"].get<double>(), json["h_max"].get<double>() / 2.02e-3, 1e-9);
  EXPECT_NEAR(json["theta_deg"].get<double>(), 30.0 + 1.5 * json["C_E"].get<double>(),
              1e-9);  // the file's fit

  std::ifstream csv(dir / "out" / "profile.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "s,h,u_mean,u_surface,plug_depth");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 4);
    EXPECT_EQ(line.find("nan"), std::string::npos);
  }
  EXPECT_EQ(rows, 101);
}

TEST(PredictCommand, ThetaOptionOverridesTheFitAndPetscOptionsArePassedOn) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_theta";
  fs::remove_all(dir);
  const CommandResult run = predict(
      "--rheology " + case_file +
          " --rpm 15 --surface-tension 0 --theta-deg 31 --cells 50 -snes_type newtonls -snes_max_it 20",
      dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(read_text(dir / "out" / "prediction.json"));
  EXPECT_DOUBLE_EQ(json["theta_deg"].get<double>(), 31.0);
  EXPECT_TRUE(json["We"].is_null());  // dry: infinite Weber number
}

// Every argument predict did not know went to PETSc, which ignored it: --theta 60 (for --theta-deg)
// solved at the fitted theta with exit 0, and --cell 8 -snes_monitr at 200 cells without a monitor.
TEST(PredictCommand, AMisspeltOptionOfPredictIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_misspelt";
  fs::remove_all(dir);
  for (const auto& [arguments, unknown] :
       {std::pair{" --theta 60", "--theta"}, std::pair{" --cell 8 -snes_monitr", "--cell"}}) {
    const CommandResult run =
        predict("--rheology " + case_file + " --rpm 15 --surface-tension 0.0365" + arguments, dir);
    EXPECT_EQ(run.status, 2) << arguments << ": " << run.err;
    EXPECT_NE(run.err.find(std::string("unknown option ") + unknown + " "), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "prediction.json")) << arguments;
  }
}

TEST(PredictCommand, APetscOptionNothingReadIsWarnedOfAndABadValueIsABadInput) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_petsc_left";
  fs::remove_all(dir);
  const CommandResult run =
      predict("--rheology " + case_file +
                  " --rpm 15 --surface-tension 0.0365 --cells 20 -snes_monitr -snes_max_it 20",
              dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string warning = "PETSc option -snes_monitr was given but never used";
  EXPECT_NE(run.err.find("grainbridge: warning: " + warning), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("-snes_max_it"), std::string::npos) << run.err;  // read: no warning
  const auto json = nlohmann::json::parse(read_text(dir / "out" / "prediction.json"));
  int petsc_warnings = 0;
  for (const auto& entry : json["warnings"]) {
    const auto text = entry.get<std::string>();
    if (text.find("PETSc option") == std::string::npos) continue;
    ++petsc_warnings;
    EXPECT_NE(text.find(warning), std::string::npos) << text;
  }
  EXPECT_EQ(petsc_warnings, 1) << json["warnings"];

  const CommandResult bogus = predict(
      "--rheology " + case_file + " --rpm 15 --surface-tension 0.0365 --cells 20 -snes_type bogus", dir);
  EXPECT_EQ(bogus.status, 2) << bogus.err;
  EXPECT_NE(bogus.err.find("PETSc option -snes_type bogus: PETSc refused the value"), std::string::npos)
      << bogus.err;
}

TEST(PredictCommand, UnknownRheologyKeyExitsWithTwoNamingTheKey) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = read_text(case_file);
  text.replace(text.find("I_0 = 0.279"), 11, "I_zero = 0.279");
  std::ofstream(dir / "bad.toml") << text;
  const CommandResult run =
      predict("--rheology " + (dir / "bad.toml").string() + " --rpm 15 --surface-tension 0.01", dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("rheology.I_zero"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("bad.toml:"), std::string::npos) << run.err;
}

// A sweep's case predicted with a given rheology file had taken that file's drum (R = 0.097 m for a
// 0.04 m drum): its C_E, theta and h_max were the other drum's. The options replace [drum]: C_E is
// common/scales' for the drum given, and the smaller drum, whose bed feeds less flux, has the
// thinner layer.
TEST(PredictCommand, DrumOptionsReplaceTheFilesDrum) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_drum";
  fs::remove_all(dir);
  const std::string point = "--rheology " + case_file + " --rpm 15 --surface-tension 0.01";
  ASSERT_EQ(predict(point, dir / "file").status, 0);
  const auto own = nlohmann::json::parse(read_text(dir / "file" / "out" / "prediction.json"));
  const CommandResult run = predict(point +
                                        " --drum-radius 0.04 --drum-depth 0.01 --fill-fraction 0.28 "
                                        "--particle-diameter 0.002 --density 2500 --contact-angle-deg 20",
                                    dir / "quick");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto quick = nlohmann::json::parse(read_text(dir / "quick" / "out" / "prediction.json"));
  const auto& drum = quick["parameters"]["drum"];
  EXPECT_EQ(drum["radius"], 0.04);
  EXPECT_EQ(drum["depth"], 0.01);
  EXPECT_EQ(drum["fill_fraction"], 0.28);
  EXPECT_EQ(drum["particle_diameter"], 0.002);
  EXPECT_EQ(drum["density"], 2500.0);
  EXPECT_NEAR(drum["contact_angle_deg"].get<double>(), 20.0, 1e-12);
  grainbridge::DrumState state;
  state.omega_rpm = 15.0;
  state.surface_tension = 0.01;
  state.drum_radius = 0.04;
  state.particle_radius = 0.001;
  state.density = 2500.0;
  state.contact_angle_deg = 20.0;
  const auto numbers = grainbridge::dimensionless_numbers(state);  // the file's lambda: the paper's 12
  EXPECT_NEAR(quick["C_E"].get<double>(), numbers.C_E, 1e-12 * numbers.C_E);
  EXPECT_NEAR(quick["Fr"].get<double>(), numbers.Fr, 1e-12 * numbers.Fr);
  EXPECT_NEAR(quick["theta_deg"].get<double>(), 30.0 + 1.5 * numbers.C_E, 1e-9);
  EXPECT_NE(quick["C_E"].get<double>(), own["C_E"].get<double>());
  EXPECT_NEAR(quick["h_max_d"].get<double>(), quick["h_max"].get<double>() / 0.002, 1e-9);
  EXPECT_LT(quick["h_max"].get<double>(), 0.6 * own["h_max"].get<double>());
  EXPECT_EQ(predict(point + " --fill-fraction 0.7", dir / "full").status, 2);
}

TEST(PredictCommand, FillAboveOneHalfIsABadInputSayingSo) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_fill";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = read_text(case_file);
  text.replace(text.find("fill_fraction = 0.30"), 20, "fill_fraction = 0.60");
  std::ofstream(dir / "full.toml") << text;
  const CommandResult run =
      predict("--rheology " + (dir / "full.toml").string() + " --rpm 15 --surface-tension 0.01", dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("above one half"), std::string::npos) << run.err;
}

// h_min_d = 1000 had exited 0 "converged" with h_max = 2000 d; 0.5 fits below no closing thickness
// at the ends of this file's grid (1.26 d) once the grid reaches within 0.1 % of them.
TEST(PredictCommand, HMinDOutsideItsRangeOrAboveTheClosingThicknessIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_h_min";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = read_text(case_file);
  text.replace(text.find("inertia = true"), 14, "inertia = true\nh_min_d = 1000.0");
  std::ofstream(dir / "thick.toml") << text;
  const CommandResult thick =
      predict("--rheology " + (dir / "thick.toml").string() + " --rpm 15 --surface-tension 0.0365", dir);
  EXPECT_EQ(thick.status, 2) << thick.err;
  EXPECT_NE(thick.err.find("thick.toml:"), std::string::npos) << thick.err;
  EXPECT_NE(thick.err.find("key 'layer.h_min_d': expected a number in (0, 1]"), std::string::npos)
      << thick.err;
  text.replace(text.find("h_min_d = 1000.0"), 16, "h_min_d = 0.5\nupstream_offset = 0.001");
  std::ofstream(dir / "tight.toml") << text;
  const CommandResult tight =
      predict("--rheology " + (dir / "tight.toml").string() + " --rpm 15 --surface-tension 0.0365", dir);
  EXPECT_EQ(tight.status, 1) << tight.err;
  EXPECT_NE(tight.err.find("layer.h_min_d = 0.5 puts the lower bound on h"), std::string::npos) << tight.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "profile.csv"));
}

TEST(PredictCommand, UnsolvableCaseExitsWithOneAndRecordsWhy) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_shallow";
  fs::remove_all(dir);
  const CommandResult run =
      predict("--rheology " + case_file + " --rpm 15 --surface-tension 0.146 --theta-deg 15", dir);
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("below the stop angle"), std::string::npos) << run.err;  // tan 15 deg < mu_s
  const auto json = nlohmann::json::parse(read_text(dir / "out" / "prediction.json"));
  EXPECT_FALSE(json["converged"].get<bool>());
  EXPECT_FALSE(fs::exists(dir / "out" / "profile.csv"));
}

// map.csv's rows as fields; the last (error) field keeps its quotes.
std::vector<std::vector<std::string>> map_rows(const fs::path& csv_path) {
  std::istringstream csv(read_text(csv_path));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "rpm,surface_tension,Fr,Bo,C_E,theta_deg,h_max,h_max_d,converged,wall_time,error");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> fields;
    std::size_t from = 0;
    for (int k = 0; k < 10; ++k) {
      const std::size_t comma = line.find(',', from);
      fields.push_back(line.substr(from, comma - from));
      from = comma + 1;
    }
    fields.push_back(line.substr(from));
    rows.push_back(fields);
  }
  return rows;
}

// One point that failed an input check (theta from the fit at 100 N/m: 125 deg) had ended the
// whole map with exit 2 and no map.csv; a point the solver could not solve had h_max = nan.
TEST(PredictCommand, MapGivesAnUnsolvablePointAnEmptyHMaxAndItsReason) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_map_points";
  fs::remove_all(dir);
  const CommandResult run = predict(
      "--rheology " + case_file + " --map --map-rpm 15 20 2 --map-surface-tension 0 100 2 --cells 20", dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const auto rows = map_rows(dir / "out" / "map.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    const bool wet = row[1] == "100";
    EXPECT_EQ(row[6].empty(), wet) << row[6];  // h_max
    EXPECT_EQ(row[7].empty(), wet) << row[7];  // h_max_d
    EXPECT_EQ(row[8], wet ? "0" : "1");
    if (wet)
      EXPECT_NE(row[10].find("(the file's [theta] line at C_E = "), std::string::npos) << row[10];
    else
      EXPECT_EQ(row[10], "");
  }
  const CommandResult shallow =
      predict("--rheology " + case_file +
                  " --map --map-rpm 15 20 2 --map-surface-tension 0 0.1 2 --cells 20 --theta-deg 15",
              dir);
  // Not one point solved: a failed map (it had exited 0), its rows kept for the reasons.
  EXPECT_EQ(shallow.status, 1) << shallow.err;
  EXPECT_NE(shallow.err.find("map: not one of its 4 points solved (map.csv gives each point's reason); "
                             "the first: "),
            std::string::npos)
      << shallow.err;
  EXPECT_NE(shallow.err.find("below the stop angle"), std::string::npos) << shallow.err;
  EXPECT_EQ(read_text(dir / "out" / "map.csv").find("nan"), std::string::npos);
  for (const auto& row : map_rows(dir / "out" / "map.csv")) {
    EXPECT_EQ(row[6], "");
    EXPECT_NE(row[10].find("below the stop angle"), std::string::npos) << row[10];
  }
  fs::create_directories(dir);
  std::string text = read_text(case_file);
  text.replace(text.find("inertia = true"), 14, "inertia = true\nslope_deficit = 0.1");
  std::ofstream(dir / "deficit.toml") << text;
  const CommandResult deficit =
      predict("--rheology " + (dir / "deficit.toml").string() +
                  " --map --map-rpm 15 20 2 --map-surface-tension 0 0.1 1 --theta-deg 3",
              dir);
  EXPECT_EQ(deficit.status, 1) << deficit.err;
  for (const auto& row : map_rows(dir / "out" / "map.csv"))
    EXPECT_NE(row[10].find("layer slope deficit = 0.1"), std::string::npos) << row[10];
}

// What is wrong for every point is still bad input before any row: a PETSc option's value, a grain
// too large for the drum.
TEST(PredictCommand, MapRefusesWhatIsBadForEveryPointUpFront) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_map_bad";
  fs::remove_all(dir);
  const CommandResult bogus = predict(
      "--rheology " + case_file + " --map --map-rpm 15 20 2 --map-surface-tension 0 0.1 2 -snes_type bogus",
      dir);
  EXPECT_EQ(bogus.status, 2) << bogus.err;
  EXPECT_NE(bogus.err.find("-snes_type bogus"), std::string::npos) << bogus.err;
  std::string text = read_text(case_file);
  text.replace(text.find("particle_diameter = 2.02e-3"), 27, "particle_diameter = 0.05");
  std::ofstream(dir / "coarse.toml") << text;
  const CommandResult coarse = predict("--rheology " + (dir / "coarse.toml").string() +
                                           " --map --map-rpm 15 20 2 --map-surface-tension 0 0.1 2",
                                       dir);
  EXPECT_EQ(coarse.status, 2) << coarse.err;
  EXPECT_NE(coarse.err.find("drum.particle_diameter: expected a grain of at most 0.2 x"), std::string::npos)
      << coarse.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "map.csv"));
}

// Steeper than atan(mu_2) everywhere: the layer is born from rest at the upper end and accelerates
// along its whole length. predict answers, says how it started, and warns.
TEST(PredictCommand, SteepDryLayerStartsFromRestAndWarns) {
  const fs::path dir = fs::temp_directory_path() / "grainbridge_predict_steep";
  fs::remove_all(dir);
  const CommandResult run =
      predict("--rheology " + case_file + " --rpm 15 --surface-tension 0 --theta-deg 60", dir);
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("warning: no thin layer is in local equilibrium even at the centre"),
            std::string::npos)
      << run.err;
  const auto json = nlohmann::json::parse(read_text(dir / "out" / "prediction.json"));
  EXPECT_EQ(json["inlet"], "from_rest");
  EXPECT_EQ(json["warnings"].size(), 1u);
  EXPECT_TRUE(fs::exists(dir / "out" / "profile.csv"));
}

}  // namespace
