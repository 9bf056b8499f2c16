#include "coupling/report/figures.hpp"

#include <cstdlib>
#include <system_error>

namespace grainbridge::coupling::report {

namespace fs = std::filesystem;

namespace {

// Single-quoted for /bin/sh.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int shell(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

}  // namespace

std::optional<fs::path> find_figure_script(const std::string& name) {
  const fs::path relative = fs::path("scripts") / "figures" / name;
  if (const char* env = std::getenv("GRAINBRIDGE_FIGURES_SCRIPT");
      name == "paper_figures.py" && env && fs::exists(env))
    return fs::path(env);
  std::error_code ec;
  fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (int up = 0; !ec && up < 4 && !dir.empty(); ++up, dir = dir.parent_path())
    if (fs::exists(dir / relative)) return dir / relative;
  if (fs::exists(fs::current_path() / relative)) return fs::current_path() / relative;
  return std::nullopt;
}

std::optional<std::string> draw_figures(const FigureRequest& r) {
  if (!fs::exists(r.python)) return r.python + " not found";
  if (shell(quoted(r.python) + " -c 'import matplotlib, numpy'") != 0)
    return "matplotlib or numpy missing for " + r.python;
  const auto script = r.script ? r.script : find_figure_script();
  if (!script || !fs::exists(*script)) return "the figure script under scripts/figures/ was not found";
  std::string command = quoted(r.python) + " " + quoted(script->string()) + " " +
                        quoted(r.report_json.string()) + " --out " + quoted(r.out_dir.string());
  if (r.fields_file) command += " --fields " + quoted(r.fields_file->string());
  const std::string output = r.log ? " > " + quoted(r.log->string()) + " 2>&1" : " 1>&2";
  if (std::system((command + output).c_str()) != 0)
    return "the figure script failed: " + command + (r.log ? " (output in " + r.log->string() + ")" : "");
  return std::nullopt;
}

}  // namespace grainbridge::coupling::report
