// `grainbridge report RUNS... --out DIR`: the table across runs, the paper's fits and figures.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "app/commands.hpp"
#include "coarse_grain/fields/fields.hpp"
#include "common/error.hpp"
#include "common/input_path.hpp"
#include "common/output_path.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/report/figures.hpp"
#include "coupling/report/run_report.hpp"

namespace grainbridge::cli {

namespace fs = std::filesystem;
namespace cg = coarse_grain;
namespace report = coupling::report;

namespace {

struct ReportOptions {
  std::vector<fs::path> runs;
  fs::path out;
  std::optional<fs::path> fields;
  bool no_figures = false;
  std::string python = "/usr/bin/python3";
};

fs::path analysis_file(const fs::path& run) {
  if (!fs::is_directory(run)) return run;
  if (!fs::exists(run / "analysis.json"))
    throw InputError(run.string() + ": expected analysis.json in the run directory (grainbridge analyze " +
                     run.string() + " --out " + (run / "analysis.json").string() + ")");
  return run / "analysis.json";
}

// The eps_dot_s map is drawn over (x, y): a 3D or line fields file had died in the figure script
// with a traceback, after the tables were written. A file that is not one is bad input too.
void check_map_fields(const fs::path& path) {
  const auto fields = cg::read_fields(path);
  if (fields.grid.resolved_dimensions == 2) return;
  const auto label = fields.labels.find("coordinates");
  const std::string coordinates =
      label != fields.labels.end() ? label->second : std::to_string(fields.grid.resolved_dimensions) + "D";
  throw InputError("option --fields: " + path.string() + " holds " + coordinates +
                   " fields; expected xy fields (coarse-grain --coordinates xy) for the eps_dot_s map");
}

void make_report(const ReportOptions& o) {
  check_directory_path(o.out, "--out");
  if (o.fields) check_map_fields(*o.fields);  // before any work
  std::vector<fs::path> analyses;
  for (const auto& run : o.runs) analyses.push_back(analysis_file(run));
  check_distinct_inputs(analyses, "run");
  std::vector<report::RunRecord> records;
  for (const auto& a : analyses) records.push_back(report::read_run_record(a));
  const auto built = report::build_report(std::move(records));
  report::write_report(built, o.out);
  std::cout << "wrote " << (o.out / "report.csv").string() << " and " << (o.out / "report.json").string()
            << "\n";
  if (o.no_figures) return;
  report::FigureRequest figures;
  figures.report_json = o.out / "report.json";
  figures.out_dir = o.out;
  figures.fields_file = o.fields;
  figures.python = o.python;
  const auto problem = report::draw_figures(figures);
  if (problem) std::cerr << "grainbridge: warning: figures skipped: " << *problem << "\n";
}

}  // namespace

void add_report_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand(
      "report", "table, fits (theta vs C_E, lambda, Pearson h_max-alpha) and figures over runs");
  sub->add_option("RUNS", o->runs, "analysis.json files or run directories holding one")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--out", o->out, "directory for report.csv, report.json and the PNG figures")->required();
  sub->add_option("--fields", o->fields, "a fields file for the eps_dot_s map with surface and interface")
      ->check(input_file("a fields file"));
  sub->add_flag("--no-figures", o->no_figures, "write the tables only");
  sub->add_option("--python", o->python, "Python with matplotlib for the figures")->capture_default_str();
  sub->callback([o, &exit_code] {
    make_report(*o);
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
