// `grainbridge demo` end to end (about 10 minutes on 2 cores, so opt-in): six quick drums through
// the real DEM, coarse-graining, analysis, calibration and prediction. Asserts the printed table
// and the errors the README reports: the held-out wet case within 15 % of the DEM's h_max with
// theta from the fitted line, the wet training cases within 5 %.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/e2e/program.hpp"

namespace fs = std::filesystem;

TEST(DemoStudy, PredictsTheHeldOutWetCase) {
  const fs::path dir = fs::temp_directory_path() / ("gb_demo_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int status = program::run("demo --out '" + (dir / "demo").string() + "'", dir / "demo.txt");
  const std::string printed = program::read(dir / "demo.txt");
  EXPECT_LE(status, 1) << printed;  // 1: a case the model cannot solve (the dry ones), said per case
  EXPECT_NE(printed.find("theta fit"), std::string::npos) << printed;
  const auto report = nlohmann::json::parse(program::read(dir / "demo" / "report.json"));
  ASSERT_EQ(report["cases"].size(), 6u);
  int wet_test = 0;
  for (const auto& c : report["cases"]) {
    if (c["surface_tension"].get<double>() == 0.0) continue;
    ASSERT_TRUE(c["h_max_rel_error"].is_number()) << c.dump();
    const double error = std::abs(c["h_max_rel_error"].get<double>());
    EXPECT_LE(error, c["role"] == "test" ? 0.15 : 0.05) << c.dump();
    wet_test += c["role"] == "test" ? 1 : 0;
  }
  EXPECT_EQ(wet_test, 1);
  fs::remove_all(dir);
}
