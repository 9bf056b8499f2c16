#pragma once
// The paper's figures drawn by scripts/figures/paper_figures.py with the system Python
// (/usr/bin/python3 with matplotlib). Figures are optional: without Python or matplotlib the
// tables stand alone and the caller gets the reason.
#include <filesystem>
#include <optional>
#include <string>

namespace grainbridge::coupling::report {

struct FigureRequest {
  std::filesystem::path report_json;  // written by write_report (or the data the script draws)
  std::filesystem::path out_dir;
  std::optional<std::filesystem::path> fields_file;  // adds the eps_dot_s map with the lines
  std::optional<std::filesystem::path> script;       // default: found beside the program
  std::string python = "/usr/bin/python3";
  std::optional<std::filesystem::path> log;  // the script's output; default: standard error
};

// std::nullopt on success, otherwise why the figures were skipped or failed.
std::optional<std::string> draw_figures(const FigureRequest& request);

// scripts/figures/NAME above the program's directory or in the working directory; for
// paper_figures.py $GRAINBRIDGE_FIGURES_SCRIPT first.
std::optional<std::filesystem::path> find_figure_script(const std::string& name = "paper_figures.py");

}  // namespace grainbridge::coupling::report
