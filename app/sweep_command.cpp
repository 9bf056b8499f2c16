// `grainbridge sweep SPEC.toml --out DIR`: DEM, coarse-graining, analysis, calibration on the
// train cases and the continuum prediction of every case, with a report (docs/pipeline.md).
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/pipeline/child_process.hpp"
#include "coupling/pipeline/cluster_scripts.hpp"
#include "coupling/pipeline/pipeline_command.hpp"
#include "coupling/pipeline/sweep.hpp"

namespace grainbridge::cli {

void add_sweep_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string spec;
    pipeline::PipelineOptions options;
  };
  auto args = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "sweep", "run a (surface tension x rpm) sweep: DEM, CG, analysis, calibration, prediction, report");
  sub->add_option("SPEC", args->spec, "sweep spec (TOML)")
      ->required()
      ->check(input_file("a sweep spec (TOML)"));
  pipeline::add_pipeline_options(sub, args->options, true);
  pipeline::add_cluster_options(sub, args->options);
  sub->callback([args, &exit_code] {
    auto spec = pipeline::read_sweep_spec(args->spec);
    const auto& o = args->options;
    if (!o.emit.empty()) {
      for (const auto& file : pipeline::emit_cluster_scripts(spec, args->spec, o, o.emit[0], o.emit[1]))
        std::cout << "wrote " << file.string() << "\n";
      exit_code = 0;
      return;
    }
    exit_code = pipeline::run_and_report(spec, o);
  });
}

}  // namespace grainbridge::cli
