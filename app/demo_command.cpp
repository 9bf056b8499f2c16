// `grainbridge demo --out DIR`: the quick drums end to end, calibrated on four cases and predicting
// two held out (docs/pipeline.md).
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/pipeline/pipeline_command.hpp"

namespace grainbridge::cli {

namespace {

namespace fs = std::filesystem;

// cases/sweeps/demo.toml; with --scene, the same study (its grid of cases) on that scene.
pipeline::SweepSpec demo_spec(const std::string& scene_option, const std::string& rheology_option) {
  const auto found = pipeline::find_case_file("cases/sweeps/demo.toml");
  if (!found) throw InputError("cases/sweeps/demo.toml not found from here or the program's directory");
  pipeline::SweepSpec spec = pipeline::read_sweep_spec(*found);
  if (!rheology_option.empty()) spec.rheology = fs::path(rheology_option);
  if (!scene_option.empty()) spec.base_scene = scene_option;
  return spec;
}

}  // namespace

void add_demo_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string scene, rheology;
    pipeline::PipelineOptions options;
  };
  auto args = std::make_shared<Args>();
  args->options.out = "demo-out";
  auto* sub = app.add_subcommand("demo",
                                 "a small study on the quick drums: DEM, CG, analysis, calibration on 4 "
                                 "cases, prediction of 2 held out");
  pipeline::add_pipeline_options(sub, args->options, false);
  sub->add_option("--scene", args->scene, "scene (default: that of cases/sweeps/demo.toml)")
      ->check(input_file("a scene TOML file"));
  sub->add_option("--rheology", args->rheology,
                  "rheology file for the fallbacks of what calibration cannot measure")
      ->check(input_file("a rheology TOML file"));
  sub->callback([args, &exit_code] {
    exit_code = pipeline::run_and_report(demo_spec(args->scene, args->rheology), args->options);
  });
}

}  // namespace grainbridge::cli
