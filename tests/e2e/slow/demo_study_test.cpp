// `grainbridge demo` end to end (about 10 minutes on 2 cores, so opt-in): six quick drums through
// the real DEM, coarse-graining, analysis, calibration and prediction. Asserts the printed table
// and the errors the README reports: with theta from the fitted line, the held-out dry case within
// 10 % of the DEM's h_max, the held-out wet case within 15 %, every training case within 5 %.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/e2e/program.hpp"

namespace fs = std::filesystem;

TEST(DemoStudy, PredictsTheHeldOutCases) {
  const fs::path dir = fs::temp_directory_path() / ("gb_demo_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int status = program::run("demo --out '" + (dir / "demo").string() + "'", dir / "demo.txt");
  const std::string printed = program::read(dir / "demo.txt");
  EXPECT_EQ(status, 0) << printed;
  EXPECT_NE(printed.find("theta fit"), std::string::npos) << printed;
  const auto report = nlohmann::json::parse(program::read(dir / "demo" / "report.json"));
  ASSERT_EQ(report["cases"].size(), 6u);
  int dry_test = 0, wet_test = 0;
  for (const auto& c : report["cases"]) {
    const bool dry = c["surface_tension"].get<double>() == 0.0, test = c["role"] == "test";
    ASSERT_TRUE(c["h_max_rel_error"].is_number()) << c.dump();
    const double error = std::abs(c["h_max_rel_error"].get<double>());
    EXPECT_LE(error, test ? (dry ? 0.10 : 0.15) : 0.05) << c.dump();
    if (test) ++(dry ? dry_test : wet_test);
  }
  EXPECT_EQ(dry_test, 1);
  EXPECT_EQ(wet_test, 1);
  fs::remove_all(dir);
}
