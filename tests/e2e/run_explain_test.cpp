// `grainbridge run --explain`: every effect with on/off and its reason (a preset named beside the
// capillary force), the contact sub-models, and the summary.json a run leaves: status, step count,
// the simulated time as steps x time step, the effects and models that ran and a positive speed.
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dem/contact/contact_lanes.hpp"
#include "program.hpp"

namespace fs = std::filesystem;

TEST(RunExplain, NamesEveryEffectAndTheSummaryAddsUp) {
  const fs::path dir = fs::temp_directory_path() / ("gb_explain_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto scene =
      toml::parse_file((fs::path(GRAINBRIDGE_SOURCE_DIR) / "cases" / "drum_quick_wet.toml").string());
  scene["particles"].as_table()->insert_or_assign("count", 300);
  scene["drum"].as_table()->insert_or_assign("radius", 0.02);
  scene["liquid"].as_table()->insert_or_assign("preset", "liggghts_easo");
  scene["output"].as_table()->insert_or_assign("vtk", false);
  {
    std::ofstream out(dir / "scene.toml");
    out << toml::toml_formatter(scene) << "\n";
  }
  const int status =
      program::run("run '" + (dir / "scene.toml").string() + "' --explain --steps 200 --threads 1 --out '" +
                       (dir / "run").string() + "'",
                   dir / "log.txt");
  const auto log = program::read(dir / "log.txt");
  ASSERT_EQ(status, 0) << log;
  for (const char* line :
       {"gravity: on", "drum_rotation: on", "lifters: on", "rolling_resistance: on",
        "capillary: on, liquid.surface_tension > 0, contact.cohesion = \"soulie\" (preset "
        "\"liggghts_easo\": bridge_volume = \"geometric\"",
        "lubrication: off, liquid.viscosity = 0", "planes: off", "normal model hertz: Hertz spring",
        "tangential model mindlin:", "rolling model epsd2:", "cohesion model soulie: Soulie et al."})
    EXPECT_NE(log.find(line), std::string::npos) << line << "\n" << log;

  std::ifstream in(dir / "run" / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "stopped: --steps 200 done");  // the scene runs longer than 200 steps
  EXPECT_EQ(summary["steps"].get<long>(), 200);
  EXPECT_EQ(summary["steps_this_run"].get<long>(), 200);
  EXPECT_EQ(summary["particles"].get<long>(), 300);
  EXPECT_NEAR(summary["simulated_time"].get<double>(), 200 * summary["time_step"].get<double>(), 1e-12);
  EXPECT_GT(summary["particle_steps_per_second"].get<double>(), 0.0);
  const auto& effects = summary["effects"];
  EXPECT_NE(std::find(effects.begin(), effects.end(), "capillary"), effects.end()) << effects;
  EXPECT_EQ(std::find(effects.begin(), effects.end(), "lubrication"), effects.end()) << effects;
  EXPECT_EQ(summary["threads"].get<int>(), 1);
  EXPECT_EQ(summary["thread_speeds"], nlohmann::json::array({1.0}));  // one block, nothing to measure
  EXPECT_EQ(summary["thread_speeds_particles"], nlohmann::json::array({1.0}));
  for (const char* part : {"neighbours", "pairs", "walls_and_sums", "integration", "output"}) {
    ASSERT_TRUE(summary["timing"].contains(part)) << part;
    EXPECT_GE(summary["timing"][part].get<double>(), 0.0) << part;
  }
  // The run wrote its last frame and checkpoint, within its wall time.
  EXPECT_GT(summary["timing"]["output"].get<double>(), 0.0);
  EXPECT_LT(summary["timing"]["output"].get<double>(), summary["wall_time"].get<double>());
  // Hertz without lubrication: the AVX lanes wherever the processor has them.
  EXPECT_EQ(summary["pair_kernel"], grainbridge::dem::pack_kernel_available() ? "avx" : "scalar");
  // The case file puts bridges on the mantle and lifters ([drum] wall_bridges = true, over the
  // preset): the wall contacts take the scalar wet law.
  EXPECT_EQ(summary["wall_kernel"], "scalar");
  const nlohmann::json models = {
      {"normal", "hertz"}, {"tangential", "mindlin"}, {"rolling", "epsd2"}, {"cohesion", "soulie"}};
  EXPECT_EQ(summary["contact_models"], models);
  fs::remove_all(dir);
}
