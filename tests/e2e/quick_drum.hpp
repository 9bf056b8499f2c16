#pragma once
// The quick drum (cases/drum_quick_dry.toml, or with a liquid) run for a shortened time, then
// coarse-grained from t = 0.8 s (the surface flow is steady from ~0.9 s) and analysed with the real
// subcommands, the interface at 3 omega as in cases/sweeps/quick.toml.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace quick_drum {

namespace fs = std::filesystem;

inline int run_program(const std::string& arguments, const fs::path& log) {
  const std::string command =
      "'" + std::string(GRAINBRIDGE_BINARY) + "' " + arguments + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string log_text(const fs::path& log) {
  std::ifstream in(log);
  return {std::istreambuf_iterator<char>(in), {}};
}

// analysis.json of the case, or an empty object after a failed step (with a test failure).
inline nlohmann::json analyse(const fs::path& dir, double surface_tension, double duration) {
  fs::create_directories(dir);
  const fs::path cases = fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases";
  auto scene = toml::parse_file(
      (cases / (surface_tension > 0 ? "drum_quick_wet.toml" : "drum_quick_dry.toml")).string());
  if (surface_tension > 0) scene["liquid"].as_table()->insert_or_assign("surface_tension", surface_tension);
  scene["time"].as_table()->insert_or_assign("duration", duration);
  scene["output"].as_table()->insert_or_assign("vtk", false);
  {
    std::ofstream out(dir / "quick.toml");
    out << toml::toml_formatter(scene) << "\n";
  }
  const fs::path log = dir / "log.txt";
  const std::string q = "'";
  const std::vector<std::string> steps = {
      "run " + q + (dir / "quick.toml").string() + "' --threads 2 --out '" + (dir / "run").string() + q,
      "coarse-grain '" + (dir / "run" / "snapshots.h5").string() + "' --out '" +
          (dir / "fields.h5").string() + "' --coordinates xy --width-d 1 --from 0.8",
      "analyze '" + (dir / "fields.h5").string() + "' --out '" + (dir / "analysis.json").string() +
          "' --rpm 15 --surface-tension " + std::to_string(surface_tension) +
          " --critical-factor 3 --frames '" + (dir / "run" / "snapshots.h5").string() +
          "' --from 0.8 --no-clusters"};
  for (const auto& step : steps) {
    const int status = run_program(step, log);
    EXPECT_EQ(status, 0) << step << "\n" << log_text(log);
    if (status != 0) return nlohmann::json::object();
  }
  std::ifstream in(dir / "analysis.json");
  auto a = nlohmann::json::parse(in);
  std::cout << "quick drum, gamma = " << surface_tension
            << " N/m: theta = " << a.at("repose_angle_deg").get<double>()
            << " deg, mean slope = " << a.at("surface_slope_deg").get<double>()
            << " deg, h_max = " << a.at("h_max_d").get<double>()
            << " d, interface points = " << a.at("interface").size() << "\n";
  return a;
}

}  // namespace quick_drum
