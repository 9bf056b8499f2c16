// grainbridge predict: the continuum drum-layer prediction for one (rotation rate, surface tension)
// from a rheology file (docs/continuum.md).
// Arguments with one dash that the command does not know (e.g. -snes_monitor -snes_type newtonls)
// go to PETSc; an unknown `--` argument is refused, and PETSc options nothing read are warned of.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "app/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/output_path.hpp"
#include "common/scales.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/petsc_session.hpp"
#include "continuum/rheology_file.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/report/figures.hpp"

namespace grainbridge::cli {
namespace {

using nlohmann::json;
constexpr double deg = std::numbers::pi / 180.0;

// Values that replace the rheology file's [drum] ones: a sweep predicts every case in its own drum,
// whatever drum a given rheology file describes.
struct DrumOverrides {
  std::optional<double> radius, depth, fill_fraction, particle_diameter, density, contact_angle_deg;
};

struct PredictOptions {
  std::string rheology;
  DrumOverrides drum;
  double rpm = 0.0;
  double surface_tension = 0.0;
  std::optional<double> theta_deg;
  int cells = 200;
  std::string out;
  bool map = false;
  std::vector<double> map_rpm{5.0, 30.0, 40.0};               // MIN MAX N
  std::vector<double> map_surface_tension{0.0, 0.146, 25.0};  // N/m
};

json finite_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

grainbridge::DimensionlessNumbers numbers_for(const continuum::LayerProblem& p, const PredictOptions& o,
                                              double lambda) {
  grainbridge::DrumState state;
  state.omega_rpm = o.rpm;
  state.surface_tension = o.surface_tension;
  state.drum_radius = p.drum_radius;
  state.particle_radius = 0.5 * p.grains.diameter;
  state.density = p.grains.density;
  state.contact_angle_deg = p.contact_angle / deg;
  state.gravity = p.gravity;
  return grainbridge::dimensionless_numbers(state, lambda);
}

json parameters_json(const continuum::RheologyFile& file, const continuum::LayerProblem& p,
                     const PredictOptions& o) {
  const auto& r = p.rheology;
  json rheology = {{"model", file.model}, {"mu_s", r.dry.mu_s},   {"mu_2", r.dry.mu_2},
                   {"I_0", r.dry.I_0},    {"kappa_c", r.kappa_c}, {"kappa_p", r.kappa_p}};
  for (const auto& row : r.table)
    rheology["table"].push_back({{"eta", row.eta},
                                 {"mu_s", row.coefficients.mu_s},
                                 {"mu_2", row.coefficients.mu_2},
                                 {"I_0", row.coefficients.I_0}});
  json out = {{"rheology_file", o.rheology},
              {"rheology", rheology},
              {"layer",
               {{"phi_layer", p.phi_layer},
                {"phi_bed", p.phi_bed},
                {"chi", p.chi},
                {"mu_w", p.mu_w},
                {"slope_deficit", p.slope_deficit},
                {"slope_deficit_bond", p.slope_deficit_bond},
                {"slope_deficit_froude", p.slope_deficit_froude},
                {"slope_deficit_total", p.total_slope_deficit()},
                {"closure", p.closure == continuum::FrictionClosure::T1 ? "T1" : "T2"},
                {"inertia", p.inertia},
                {"scheme", p.scheme == continuum::SourceScheme::trapezoid ? "trapezoid" : "implicit_euler"},
                {"upstream_offset", p.upstream_offset},
                {"h_min_d", p.h_min_d}}},
              {"drum",
               {{"radius", p.drum_radius},
                {"depth", p.drum_depth},
                {"fill_fraction", p.fill_fraction},
                {"particle_diameter", p.grains.diameter},
                {"density", p.grains.density},
                {"contact_angle_deg", p.contact_angle / deg},
                {"gravity", p.gravity}}},
              {"rpm", o.rpm},
              {"surface_tension", o.surface_tension},
              {"cells", p.cells},
              {"version", GRAINBRIDGE_VERSION}};
  if (file.theta_fit)
    out["theta_fit"] = {{"intercept_deg", file.theta_fit->intercept_deg},
                        {"slope_deg", file.theta_fit->slope_deg},
                        {"lambda", file.theta_fit->lambda}};
  return out;
}

std::string profile_csv(const continuum::LayerSolution& s) {
  std::ostringstream csv;
  csv << "s,h,u_mean,u_surface,plug_depth\n";
  char line[160];
  for (std::size_t i = 0; i < s.s.size(); ++i) {
    std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g\n", s.s[i], s.h[i], s.u_mean[i],
                  s.u_surface[i], s.plug_depth[i]);
    csv << line;
  }
  return csv.str();
}

// PETSc options given but read by nothing in the solve (a misspelling such as -snes_monitr, or an
// option of a solver that did not run): a warning each, on stderr and in the report.
std::vector<std::string> unused_option_warnings(const std::vector<std::string>& petsc_options) {
  std::vector<std::string> out;
  if (petsc_options.empty()) return out;
  for (const auto& option : continuum::unused_petsc_options())
    out.push_back("PETSc option " + option +
                  " was given but never used (misspelt, or not read by this solver)");
  for (const auto& warning : out) std::cerr << "grainbridge: warning: " << warning << "\n";
  return out;
}

// One (rpm, surface tension) point: the problem, its numbers and theta (from the option or the
// file's [theta] line in C_E with the file's lambda).
struct PointProblem {
  continuum::LayerProblem problem;
  grainbridge::DimensionlessNumbers numbers;
  double theta_deg = 0.0;
};

void check_theta_source(const continuum::RheologyFile& file, const PredictOptions& o) {
  if (!o.theta_deg && !file.theta_fit)
    throw InputError(o.rheology + ": no [theta] table (intercept_deg, slope_deg) and no --theta-deg given");
}

// The problem with the file's setup, its [drum] as the options replace it, and the grid, before any
// point's values.
continuum::LayerProblem setup_problem(const continuum::RheologyFile& file, const PredictOptions& o) {
  continuum::LayerProblem p = file.problem;
  const auto& d = o.drum;
  p.drum_radius = d.radius.value_or(p.drum_radius);
  p.drum_depth = d.depth.value_or(p.drum_depth);
  p.fill_fraction = d.fill_fraction.value_or(p.fill_fraction);
  p.grains.diameter = d.particle_diameter.value_or(p.grains.diameter);
  p.grains.density = d.density.value_or(p.grains.density);
  if (d.contact_angle_deg) p.contact_angle = *d.contact_angle_deg * deg;
  p.cells = o.cells;
  return p;
}

PointProblem point_problem(const continuum::RheologyFile& file, const PredictOptions& o) {
  check_theta_source(file, o);
  PointProblem out{setup_problem(file, o), {}, 0.0};
  out.numbers =
      numbers_for(out.problem, o, file.theta_fit ? file.theta_fit->lambda : grainbridge::paper_lambda);
  out.theta_deg = o.theta_deg ? *o.theta_deg : file.theta_fit->theta_deg(out.numbers.C_E);
  out.problem.theta = out.theta_deg * deg;
  out.problem.omega = grainbridge::rpm_to_rad_per_s(o.rpm);
  out.problem.surface_tension = o.surface_tension;
  return out;
}

// InputError when the point's theta (from the option or the fit) is not an angle in (0, 90) deg.
void check_point_theta(const PointProblem& point, const PredictOptions& o) {
  if (point.theta_deg > 0.0 && point.theta_deg < 90.0) return;
  std::ostringstream msg;
  msg << "theta = " << point.theta_deg << " deg";
  if (!o.theta_deg) msg << " (the file's [theta] line at C_E = " << point.numbers.C_E << ")";
  msg << ": expected an angle in (0, 90) deg";
  throw InputError(msg.str());
}

void predict(const PredictOptions& o, const std::vector<std::string>& petsc_options) {
  const auto start = std::chrono::steady_clock::now();
  const auto file = continuum::read_rheology_file(o.rheology);
  const auto point = point_problem(file, o);
  check_point_theta(point, o);
  const auto& problem = point.problem;
  const auto& numbers = point.numbers;
  json report = {{"theta_deg", point.theta_deg},
                 {"theta_source", o.theta_deg ? "option" : "fit"},
                 {"Fr", numbers.Fr},
                 {"Bo", numbers.Bo},
                 {"C_E", numbers.C_E},
                 {"We", finite_or_null(numbers.We)},
                 {"We_paper", finite_or_null(numbers.We_paper)},
                 {"parameters", parameters_json(file, problem, o)}};
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  continuum::LayerSolution solution;
  try {
    solution = continuum::DrumLayerModel(petsc_options).solve(problem);
  } catch (const RunError& e) {
    // A failed case leaves a record saying why, and no profile that could be mistaken for it.
    report["converged"] = false;
    report["error"] = e.what();
    report["warnings"] = unused_option_warnings(petsc_options);
    report["wall_time"] = elapsed();
    std::filesystem::remove(dir / "profile.csv");
    write_text_atomically(dir / "prediction.json", report.dump(2) + "\n");
    throw;
  }
  for (const auto& warning : solution.warnings) std::cerr << "grainbridge: warning: " << warning << "\n";
  for (auto& warning : unused_option_warnings(petsc_options)) solution.warnings.push_back(std::move(warning));
  const double d = problem.grains.diameter;
  report.update({{"h_max", solution.h_max},
                 {"h_max_d", solution.h_max / d},
                 {"s_at_h_max", solution.s_at_h_max},
                 {"s_start", solution.s_start},
                 {"converged", solution.converged},
                 {"converged_reason", solution.converged_reason},
                 {"snes_iterations", solution.snes_iterations},
                 {"residual_norm_initial", solution.residual_norm_initial},
                 {"residual_norm_final", solution.residual_norm_final},
                 {"inlet", solution.inlet_from_rest ? "from_rest" : "local_equilibrium"},
                 {"warnings", solution.warnings}});
  for (const auto& step : solution.steps)
    report["continuation"].push_back({{"chi", step.chi},
                                      {"cohesion_fraction", step.cohesion_fraction},
                                      {"h_max", step.h_max},
                                      {"snes_iterations", step.snes_iterations}});
  write_text_atomically(dir / "profile.csv", profile_csv(solution));
  report["wall_time"] = elapsed();
  write_text_atomically(dir / "prediction.json", report.dump(2) + "\n");
  std::cout << "h_max = " << solution.h_max << " m (" << solution.h_max / d
            << " d) at s = " << solution.s_at_h_max << " m, theta = " << point.theta_deg << " deg; wrote "
            << (dir / "prediction.json").string() << "\n";
}

// A map's levels per axis: 1000 x 1000 solves take hours; 1e8 had run without end.
constexpr int max_map_levels = 1000;

// MIN MAX N: N evenly spaced values (N = 1: MIN).
std::vector<double> levels(const std::vector<double>& range, const char* option) {
  if (range.size() != 3 || !(range[2] >= 1.0 && range[2] <= max_map_levels) ||
      range[2] != std::floor(range[2]) || range[1] < range[0])
    throw InputError(std::string("option ") + option +
                     ": expected MIN MAX N with MIN <= MAX and N a whole number in [1, " +
                     std::to_string(max_map_levels) + "]");
  const int n = static_cast<int>(range[2]);
  std::vector<double> out;
  for (int k = 0; k < n; ++k)
    out.push_back(n == 1 ? range[0] : range[0] + (range[1] - range[0]) * k / (n - 1));
  return out;
}

std::string csv_field(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

// The (surface tension, rpm) grid in one process: one PETSc start, then one solve per point. What
// is wrong for every point (the file, the ranges, a missing theta, a PETSc option) is bad input
// before any row; a point whose own values fail a check, or whose solve fails, gets a row with an
// empty h_max and its reason. A map without one solved point is a failed run (exit 1), its map.csv
// kept for the reasons.
void predict_map(PredictOptions o, const std::vector<std::string>& petsc_options) {
  const auto start = std::chrono::steady_clock::now();
  const auto file = continuum::read_rheology_file(o.rheology);
  const auto rpms = levels(o.map_rpm, "--map-rpm");
  const auto gammas = levels(o.map_surface_tension, "--map-surface-tension");
  for (double w : rpms)
    if (!(w > 0.0)) throw InputError("option --map-rpm: expected speeds > 0 rpm");
  if (gammas.front() < 0.0)
    throw InputError("option --map-surface-tension: expected surface tensions >= 0 N/m");
  check_theta_source(file, o);
  continuum::check_layer_setup(setup_problem(file, o));
  const continuum::DrumLayerModel model(petsc_options);
  std::ostringstream csv;
  csv << "rpm,surface_tension,Fr,Bo,C_E,theta_deg,h_max,h_max_d,converged,wall_time,error\n";
  int solved = 0;
  std::string first_error;
  for (double gamma : gammas)
    for (double rpm : rpms) {
      o.rpm = rpm;
      o.surface_tension = gamma;
      const auto point_start = std::chrono::steady_clock::now();
      const auto point = point_problem(file, o);
      std::string error;
      continuum::LayerSolution solution;
      try {
        check_point_theta(point, o);
        continuum::check_layer_point(point.problem);
      } catch (const InputError& e) {
        error = e.what();
      }
      if (error.empty()) try {
          solution = model.solve(point.problem);
          ++solved;
        } catch (const RunError& e) {
          error = e.what();
        }
      if (first_error.empty()) first_error = error;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - point_start).count();
      char line[256];
      std::snprintf(line, sizeof line, "%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,", rpm, gamma, point.numbers.Fr,
                    point.numbers.Bo, point.numbers.C_E, point.theta_deg);
      csv << line;
      if (error.empty()) {
        std::snprintf(line, sizeof line, "%.8g,%.8g,%d,", solution.h_max,
                      solution.h_max / point.problem.grains.diameter, solution.converged ? 1 : 0);
        csv << line;
      } else {
        csv << ",,0,";  // no h_max: the reason is in the row
      }
      std::snprintf(line, sizeof line, "%.4g,", wall);
      csv << line << (error.empty() ? "" : csv_field(error)) << "\n";
    }
  (void)unused_option_warnings(petsc_options);
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  write_text_atomically(dir / "map.csv", csv.str());
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t points = rpms.size() * gammas.size();
  std::cout << "map: " << solved << " of " << points << " points solved in " << total << " s ("
            << 1e3 * total / static_cast<double>(points) << " ms per point); wrote "
            << (dir / "map.csv").string() << "\n";
  coupling::report::FigureRequest figure;
  figure.script = coupling::report::find_figure_script("predict_map.py");
  figure.report_json = dir / "map.csv";
  figure.out_dir = dir;
  if (!figure.script)
    std::cerr << "grainbridge: map.png not drawn: scripts/figures/predict_map.py not found\n";
  else if (const auto why = coupling::report::draw_figures(figure))
    std::cerr << "grainbridge: map.png not drawn: " << *why << "\n";
  else
    std::cout << "wrote " << (dir / "map.png").string() << "\n";
  if (solved == 0)
    throw RunError("map: not one of its " + std::to_string(points) +
                   " points solved (map.csv gives each point's reason); the first: " + first_error);
}

void add_drum_options(CLI::App* sub, DrumOverrides& d) {
  const std::string instead = " instead of the rheology file's [drum] ";
  sub->add_option("--drum-radius", d.radius, "m" + instead + "radius")->check(positive());
  sub->add_option("--drum-depth", d.depth, "m" + instead + "depth")->check(positive());
  sub->add_option("--fill-fraction", d.fill_fraction,
                  "bulk volume over drum volume" + instead + "fill_fraction")
      ->check(number_in(continuum::fill_fraction_bounds));
  sub->add_option("--particle-diameter", d.particle_diameter, "m" + instead + "particle_diameter")
      ->check(positive());
  sub->add_option("--density", d.density, "particle density, kg/m^3" + instead + "density")
      ->check(positive());
  sub->add_option("--contact-angle-deg", d.contact_angle_deg, "theta_C" + instead + "contact_angle_deg")
      ->check(contact_angle_degrees());
}

}  // namespace

void add_predict_command(CLI::App& app, int& /*exit_code*/) {
  auto options = std::make_shared<PredictOptions>();
  auto* sub = app.add_subcommand("predict",
                                 "continuum prediction of the flowing layer (mu(I) with cohesion, PETSc); "
                                 "further arguments such as -snes_monitor are passed to PETSc");
  sub->add_option("--rheology", options->rheology, "rheology TOML file")
      ->required()
      ->check(input_file("a rheology TOML file"));
  auto* rpm = sub->add_option("--rpm", options->rpm, "drum rotation rate (rpm)")->check(positive());
  auto* gamma =
      sub->add_option("--surface-tension", options->surface_tension, "liquid surface tension gamma (N/m)")
          ->check(non_negative());
  sub->add_option("--theta-deg", options->theta_deg,
                  "dynamic angle of the free surface (deg); default: the file's [theta] fit in C_E")
      ->check(number_in(Bounds::open(0.0, 90.0)));
  sub->add_option("--cells", options->cells, "grid cells N along the surface (default 200)")
      ->check(whole_number_in(continuum::min_cells, continuum::max_cells));
  add_drum_options(sub, options->drum);
  sub->add_option("--out", options->out,
                  "output directory (prediction.json, profile.csv; with --map map.csv, map.png)")
      ->required();
  auto* map = sub->add_flag("--map", options->map,
                            "solve a (surface tension, rpm) grid in one process: map.csv and map.png");
  sub->add_option("--map-rpm", options->map_rpm, "MIN MAX N: the map's speeds (rpm; default 5 30 40)")
      ->expected(3)
      ->check(positive())
      ->needs(map);
  sub->add_option("--map-surface-tension", options->map_surface_tension,
                  "MIN MAX N: the map's surface tensions (N/m; default 0 0.146 25)")
      ->expected(3)
      ->check(non_negative())
      ->needs(map);
  rpm->excludes(map);
  gamma->excludes(map);
  sub->allow_extras();
  sub->callback([options, sub] {
    // Only PETSc's options have one dash: a `--` argument left over is a misspelt option of
    // predict's own (--theta for --theta-deg had solved at the fitted theta).
    for (const auto& extra : sub->remaining())
      if (extra.rfind("--", 0) == 0)
        throw InputError("predict: unknown option " + extra +
                         " (predict's options are listed by --help; PETSc options take one dash)");
    check_directory_path(options->out, "--out");
    if (options->map) return predict_map(*options, sub->remaining());
    if (sub->count("--rpm") == 0 || sub->count("--surface-tension") == 0)
      throw InputError("predict: --rpm and --surface-tension are required (or --map for a grid)");
    predict(*options, sub->remaining());
  });
}

}  // namespace grainbridge::cli
