// `grainbridge study SPEC.toml --out DIR`: what accuracy costs in time. Each knob's levels are run
// through the pipeline and compared with the knob's most accurate level (docs/study.md).
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/output_path.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/pipeline/child_process.hpp"
#include "coupling/pipeline/output_lock.hpp"
#include "coupling/pipeline/study.hpp"

namespace grainbridge::cli {

void add_study_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string spec, out, executable, reuse;
    int threads = 0, jobs = 1;
    bool resume = false;
  };
  auto args = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "study",
      "accuracy against cost: run each knob's levels (modulus, time step, window, CG, grid) and advise");
  sub->add_option("SPEC", args->spec, "study spec (TOML)")
      ->required()
      ->check(input_file("a study spec (TOML)"));
  sub->add_option("--out", args->out,
                  "output directory (study.csv, study.json, advice.txt, pareto_*.png, levels/)")
      ->required();
  sub->add_option("--threads", args->threads, "DEM threads per run (default: the run's default)")
      ->check(thread_count());
  sub->add_option("--jobs", args->jobs, "a level's cases run at once, each with --threads")
      ->check(whole_number_in(1, 1000000));
  sub->add_flag("--resume", args->resume, "keep the steps whose outputs already exist in --out");
  sub->add_option("--reuse", args->reuse,
                  "a study.csv of this spec: its levels are taken as measured, only the others run")
      ->check(input_file("a study.csv"));
  sub->add_option("--exe", args->executable,
                  "program that runs the steps (default: $GRAINBRIDGE_PIPELINE_EXE or this one)");
  sub->callback([args, &exit_code] {
    auto spec = pipeline::read_study_spec(args->spec);
    if (args->threads > 0) spec.pipeline.threads = args->threads;
    pipeline::StudyRun run;
    run.executable =
        args->executable.empty() ? pipeline::pipeline_executable() : std::filesystem::path(args->executable);
    if (!std::filesystem::exists(run.executable))
      throw InputError("option --exe: " + run.executable.string() + " not found");
    check_directory_path(args->out, "--out");
    run.out = std::filesystem::absolute(args->out);
    run.resume = args->resume;
    run.jobs = args->jobs;
    if (!args->reuse.empty()) run.reuse = std::filesystem::absolute(args->reuse);
    const pipeline::OutputLock lock(run.out);
    const auto levels = pipeline::study_settings(spec).size();
    std::cout << "grainbridge study " << spec.name << ": up to " << levels << " level(s) of "
              << spec.pipeline.cases.size() << " case(s) into " << run.out.string() << std::endl;
    auto outcome = pipeline::run_study(spec, run);
    pipeline::write_study_report(spec, run, outcome);
    std::cout << pipeline::study_advice(spec, outcome) << "results: " << (run.out / "study.csv").string()
              << ", study.json, advice.txt (figures " << outcome.figures << ")\n";
    int failed = 0;
    for (const auto& r : outcome.rows) failed += r.status == "ok" ? 0 : 1;
    exit_code = failed == 0 ? 0 : 1;
  });
}

}  // namespace grainbridge::cli
