// A one-case sweep with the real subcommands on a tiny wet drum (300 beads, 0.05 s settle, 0.1 s
// of rotation; about 9 s on 2 cores, so it runs by default): every step runs and leaves its
// files. The drum is too short to flow, so calibration may fail and the prediction with it; the
// report must say so per case rather than abort.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/scales.hpp"
#include "coupling/pipeline/sweep_spec.hpp"

namespace fs = std::filesystem;

namespace {

// The case directory the pipeline names after the scene's surface tension and rotation rate.
std::string pipeline_case_name(const toml::table& scene) {
  grainbridge::pipeline::SweepCase c;
  c.surface_tension = scene["liquid"]["surface_tension"].value_or(0.0);
  c.omega_rpm = scene["drum"]["speed_rpm"].value_or(0.0);
  return c.name();
}

}  // namespace

TEST(SweepEndToEnd, TinyWetDrumGoesThroughEveryStep) {
  const fs::path dir = fs::temp_directory_path() / ("gb_e2e_real_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cases = fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases";
  auto scene = toml::parse_file((cases / "drum_quick_wet.toml").string());
  scene["particles"].as_table()->insert_or_assign("count", 300);
  scene["drum"].as_table()->insert_or_assign("radius", 0.02);
  scene["drum"].as_table()->insert_or_assign("lifters", 4);
  scene["time"].as_table()->insert_or_assign("settle", 0.05);
  scene["time"].as_table()->insert_or_assign("duration", 0.1);
  scene["output"].as_table()->insert_or_assign("snapshot_interval", 0.01);
  scene["output"].as_table()->insert_or_assign("vtk", false);
  {
    std::ofstream out(dir / "tiny.toml");
    out << toml::toml_formatter(scene) << "\n";
  }
  {
    std::ofstream spec(dir / "spec.toml");
    spec << "base_scene = \"tiny.toml\"\nrheology = \""
         << (cases / "rheology" / "jop_glass_beads.toml").string() << "\"\n[grid]\nsurface_tension = ["
         << scene["liquid"]["surface_tension"].value_or(0.0) << "]\nrpm = ["
         << scene["drum"]["speed_rpm"].value_or(0.0) << "]\n";
  }
  const std::string command = std::string("'") + GRAINBRIDGE_BINARY + "' sweep '" +
                              (dir / "spec.toml").string() + "' --threads 2 --out '" +
                              (dir / "out").string() + "' > '" + (dir / "demo.txt").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_LE(WEXITSTATUS(status), 1);
  const fs::path c = dir / "out" / "cases" / pipeline_case_name(scene);
  EXPECT_TRUE(fs::exists(c / "run" / "summary.json"));
  EXPECT_TRUE(fs::exists(c / "fields.h5"));
  EXPECT_TRUE(fs::exists(c / "analysis.json"));
  std::ifstream in(dir / "out" / "report.json");
  const auto report = nlohmann::json::parse(in);
  ASSERT_EQ(report["cases"].size(), 1u);
  const auto& r = report["cases"][0];
  EXPECT_TRUE(r["theta_deg_dem"].is_number());
  EXPECT_TRUE(r["dem_wall_time"].is_number());
  EXPECT_NEAR(r["C_E"].get<double>(),
              std::sqrt(r["Bo"].get<double>()) + grainbridge::paper_lambda * r["Fr"].get<double>(), 1e-9);
  if (r["status"] == "ok")
    EXPECT_TRUE(r["h_max_continuum"].is_number());
  else
    EXPECT_TRUE(r["status"].get<std::string>().rfind("failed at predict", 0) == 0 ||
                r["status"].get<std::string>().rfind("not predicted", 0) == 0)
        << r["status"];
  EXPECT_TRUE(fs::exists(dir / "out" / "README.txt"));
  fs::remove_all(dir);
}
