// The quick dry drum, shortened to 0.3 s settle + 1 s of rotation at 15 rpm (about a minute on 2
// cores), run, coarse-grained over its steady part and analysed with the real subcommands: the
// surface flow must give a dynamic angle of repose and a flowing layer in the range the full case
// gives (docs/analysis.md; ~35 degrees and ~5 d).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <toml++/toml.h>

namespace fs = std::filesystem;

namespace {

int run_program(const std::string& arguments, const fs::path& log) {
  const std::string command = "'" + std::string(GRAINBRIDGE_BINARY) + "' " + arguments + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string log_text(const fs::path& log) {
  std::ifstream in(log);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST(QuickDrumEndToEnd, DryDrumHasAPlausibleAngleAndFlowingLayer) {
  const fs::path dir = fs::temp_directory_path() / ("gb_e2e_quick_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto scene = toml::parse_file((fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_dry.toml").string());
  scene["time"].as_table()->insert_or_assign("duration", 1.0);
  scene["output"].as_table()->insert_or_assign("vtk", false);
  {
    std::ofstream out(dir / "quick.toml");
    out << toml::toml_formatter(scene) << "\n";
  }
  const fs::path log = dir / "log.txt";

  ASSERT_EQ(run_program("run '" + (dir / "quick.toml").string() + "' --threads 2 --out '" + (dir / "run").string() + "'", log), 0)
      << log_text(log);
  ASSERT_EQ(run_program("coarse-grain '" + (dir / "run" / "snapshots.h5").string() + "' --out '" + (dir / "fields.h5").string() +
                            "' --coordinates xy --width-d 1 --from 0.8",
                        log),
            0)
      << log_text(log);
  ASSERT_EQ(run_program("analyze '" + (dir / "fields.h5").string() + "' --out '" + (dir / "analysis.json").string() +
                            "' --rpm 15 --surface-tension 0 --critical-factor 3",
                        log),
            0)
      << log_text(log);
  std::ifstream in(dir / "analysis.json");
  const auto a = nlohmann::json::parse(in);
  const double theta = a.at("repose_angle_deg").get<double>();
  const double h_max_d = a.at("h_max_d").get<double>();
  std::cout << "quick dry drum: theta = " << theta << " deg, mean slope = " << a.at("surface_slope_deg").get<double>()
            << " deg, h_max = " << h_max_d << " d, interface points = " << a.at("interface").size() << "\n";
  EXPECT_GE(theta, 15.0);
  EXPECT_LE(theta, 50.0);
  EXPECT_TRUE(std::isfinite(h_max_d));
  EXPECT_GE(h_max_d, 2.0);   // a layer of a few diameters, not a skin
  EXPECT_LE(h_max_d, 10.0);  // and not the whole bed (20 d radius, ~28 % fill)
  EXPECT_GE(a.at("interface").size(), 20u);
  fs::remove_all(dir);
}
