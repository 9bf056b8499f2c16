// `grainbridge run SCENE`: run a DEM scene and write its output directory.
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/output_path.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "dem/scene/scene.hpp"
#include "dem/simulation/run.hpp"

namespace grainbridge::cli {

namespace {
struct RunArguments {
  std::string scene;
  std::string out;
  int threads = 0;
  std::int64_t steps = -1;
  std::string restart;
  bool explain = false;
};
}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<RunArguments>();
  auto* sub =
      app.add_subcommand("run", "run a DEM scene (snapshots, VTK, energy.csv, checkpoint.h5, summary.json)");
  sub->add_option("SCENE", a->scene, "scene file (TOML)")->required();
  sub->add_option("--out", a->out, "output directory (default: the scene's output.directory)");
  sub->add_option("--threads", a->threads, "OpenMP threads (default: all cores)")->check(thread_count());
  sub->add_option("--steps", a->steps, "run exactly N steps from where the run starts")
      ->check(whole_number_in(0, static_cast<std::int64_t>(dem::max_steps)));
  sub->add_option("--restart", a->restart, "continue from this checkpoint.h5");
  sub->add_flag("--explain", a->explain, "print which effects are on and off, and why");
  sub->callback([a, &exit_code] {
    const dem::Scene scene = dem::parse_scene(a->scene);
    for (const auto& w : scene.warnings) std::cerr << "grainbridge: warning: " << w << "\n";
    dem::RunOptions o;
    o.output_directory = a->out.empty() ? scene.output.directory : a->out;
    check_directory_can_be_made(o.output_directory,
                                a->out.empty() ? a->scene + ": output.directory" : "--out");
    o.threads = a->threads;
    if (a->steps >= 0) o.steps = a->steps;
    if (!a->restart.empty()) o.restart = a->restart;
    o.explain = a->explain;
    dem::run_scene(scene, o, std::cerr);
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
