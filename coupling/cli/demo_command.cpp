// `grainbridge demo --out DIR`: the quick wet drum end to end (docs/pipeline.md).
#include <iostream>
#include <memory>

#include "common/error.hpp"
#include "common/toml_input.hpp"
#include "coupling/cli/commands.hpp"
#include "coupling/pipeline/pipeline_command.hpp"

namespace grainbridge::cli {

namespace {

namespace fs = std::filesystem;

fs::path default_rheology() {
  for (const char* name : {"default.toml", "jop_glass_beads.toml"})
    if (auto p = pipeline::find_case_file(fs::path("cases") / "rheology" / name)) return *p;
  throw InputError("no default rheology found in cases/rheology/: give --rheology FILE");
}

// cases/sweeps/demo.toml; with --scene, that scene and the case it describes.
pipeline::SweepSpec demo_spec(const std::string& scene_option, const std::string& rheology_option) {
  const auto found = pipeline::find_case_file("cases/sweeps/demo.toml");
  if (!found) throw InputError("cases/sweeps/demo.toml not found from here or the program's directory");
  pipeline::SweepSpec spec = pipeline::read_sweep_spec(*found);
  if (!rheology_option.empty()) spec.rheology = fs::path(rheology_option);
  if (!spec.rheology) spec.rheology = default_rheology();
  if (!scene_option.empty()) {
    spec.base_scene = scene_option;
    const auto scene = TomlDocument::load(spec.base_scene);
    pipeline::SweepCase c;
    c.surface_tension = scene.raw()["liquid"]["surface_tension"].value_or(0.0);
    c.omega_rpm = scene.raw()["drum"]["speed_rpm"].value_or(15.0);
    c.role = "train";
    spec.cases = {c};
  }
  spec.description =
      "The quick wet drum end to end: one DEM run, coarse-graining, analysis, calibration of the cohesion\n"
      "with mu(I) held from " + spec.rheology->string() + ", and the continuum prediction of the same case\n"
      "(in-sample: the case is also the calibration case). Settings: cases/sweeps/demo.toml. For held-out\n"
      "cases run `grainbridge sweep`.";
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
  auto* sub = app.add_subcommand("demo", "the quick wet drum end to end: DEM, CG, analysis, calibration, prediction, report");
  pipeline::add_pipeline_options(sub, args->options, false);
  sub->add_option("--scene", args->scene, "scene (default: that of cases/sweeps/demo.toml)")->check(CLI::ExistingFile);
  sub->add_option("--rheology", args->rheology, "rheology for mu(I) and as fallback (default: cases/rheology/)")->check(CLI::ExistingFile);
  sub->callback([args, &exit_code] {
    exit_code = pipeline::run_and_report(demo_spec(args->scene, args->rheology), args->options);
  });
}

}  // namespace grainbridge::cli
