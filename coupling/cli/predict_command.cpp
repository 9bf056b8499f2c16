// grainbridge predict: the continuum drum-layer prediction for one (rotation rate, surface tension)
// from a rheology file (interfaces.md, "Rheology parameters and continuum predictions").
// Arguments the command does not know (e.g. -snes_monitor -snes_type newtonls) go to PETSc.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/rheology_file.hpp"
#include "coupling/cli/commands.hpp"
#include "coupling/dimensionless_numbers.hpp"

namespace grainbridge::cli {
namespace {

using nlohmann::json;
constexpr double deg = std::numbers::pi / 180.0;

struct PredictOptions {
  std::string rheology;
  double rpm = 0.0;
  double surface_tension = 0.0;
  std::optional<double> theta_deg;
  int cells = 200;
  std::string out;
};

json finite_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

coupling::DimensionlessNumbers numbers_for(const continuum::LayerProblem& p, const PredictOptions& o) {
  coupling::DrumState state;
  state.omega_rpm = o.rpm;
  state.surface_tension = o.surface_tension;
  state.drum_radius = p.drum_radius;
  state.particle_radius = 0.5 * p.grains.diameter;
  state.density = p.grains.density;
  state.contact_angle_deg = p.contact_angle / deg;
  state.gravity = p.gravity;
  return coupling::dimensionless_numbers(state);
}

json parameters_json(const continuum::RheologyFile& file, const continuum::LayerProblem& p, const PredictOptions& o) {
  const auto& r = p.rheology;
  json rheology = {{"model", file.model}, {"mu_s", r.dry.mu_s}, {"mu_2", r.dry.mu_2}, {"I_0", r.dry.I_0},
                   {"kappa_c", r.kappa_c}, {"kappa_p", r.kappa_p}};
  for (const auto& row : r.table)
    rheology["table"].push_back({{"eta", row.eta}, {"mu_s", row.coefficients.mu_s},
                                 {"mu_2", row.coefficients.mu_2}, {"I_0", row.coefficients.I_0}});
  json out = {
      {"rheology_file", o.rheology},
      {"rheology", rheology},
      {"layer",
       {{"phi_layer", p.phi_layer}, {"phi_bed", p.phi_bed}, {"chi", p.chi}, {"mu_w", p.mu_w},
        {"closure", p.closure == continuum::FrictionClosure::T1 ? "T1" : "T2"}, {"inertia", p.inertia},
        {"scheme", p.scheme == continuum::SourceScheme::trapezoid ? "trapezoid" : "implicit_euler"},
        {"upstream_offset", p.upstream_offset}, {"h_min_d", p.h_min_d}}},
      {"drum",
       {{"radius", p.drum_radius}, {"depth", p.drum_depth}, {"fill_fraction", p.fill_fraction},
        {"particle_diameter", p.grains.diameter}, {"density", p.grains.density},
        {"contact_angle_deg", p.contact_angle / deg}, {"gravity", p.gravity}}},
      {"rpm", o.rpm},
      {"surface_tension", o.surface_tension},
      {"cells", p.cells},
      {"version", GRAINBRIDGE_VERSION}};
  if (file.theta_fit)
    out["theta_fit"] = {{"intercept_deg", file.theta_fit->intercept_deg}, {"slope_deg", file.theta_fit->slope_deg}};
  return out;
}

std::string profile_csv(const continuum::LayerSolution& s) {
  std::ostringstream csv;
  csv << "s,h,u_mean,u_surface,plug_depth\n";
  char line[160];
  for (std::size_t i = 0; i < s.s.size(); ++i) {
    std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g\n", s.s[i], s.h[i], s.u_mean[i], s.u_surface[i],
                  s.plug_depth[i]);
    csv << line;
  }
  return csv.str();
}

void predict(const PredictOptions& o, const std::vector<std::string>& petsc_options) {
  const auto start = std::chrono::steady_clock::now();
  const auto file = continuum::read_rheology_file(o.rheology);
  continuum::LayerProblem problem = file.problem;
  const auto numbers = numbers_for(problem, o);
  if (!o.theta_deg && !file.theta_fit)
    throw InputError(o.rheology + ": no [theta] table (intercept_deg, slope_deg) and no --theta-deg given");
  const double theta_deg = o.theta_deg ? *o.theta_deg : file.theta_fit->theta_deg(numbers.C_E);
  if (!(theta_deg > 0.0 && theta_deg < 90.0))
    throw InputError("theta = " + std::to_string(theta_deg) + " deg: expected an angle in (0, 90) deg");
  problem.theta = theta_deg * deg;
  problem.omega = coupling::rpm_to_rad_per_s(o.rpm);
  problem.surface_tension = o.surface_tension;
  problem.cells = o.cells;

  json report = {{"theta_deg", theta_deg}, {"theta_source", o.theta_deg ? "option" : "fit"},
                 {"Fr", numbers.Fr}, {"Bo", numbers.Bo}, {"C_E", numbers.C_E},
                 {"We", finite_or_null(numbers.We)}, {"We_paper", finite_or_null(numbers.We_paper)},
                 {"parameters", parameters_json(file, problem, o)}};
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  continuum::LayerSolution solution;
  try {
    solution = continuum::DrumLayerModel(petsc_options).solve(problem);
  } catch (const RunError& e) {
    // A failed case leaves a record saying why, and no profile that could be mistaken for it.
    report["converged"] = false;
    report["error"] = e.what();
    report["wall_time"] = elapsed();
    std::filesystem::remove(dir / "profile.csv");
    write_text_atomically(dir / "prediction.json", report.dump(2) + "\n");
    throw;
  }
  const double d = problem.grains.diameter;
  report.update({{"h_max", solution.h_max}, {"h_max_d", solution.h_max / d}, {"s_at_h_max", solution.s_at_h_max},
                 {"s_start", solution.s_start}, {"converged", solution.converged},
                 {"converged_reason", solution.converged_reason}, {"snes_iterations", solution.snes_iterations},
                 {"residual_norm_initial", solution.residual_norm_initial},
                 {"residual_norm_final", solution.residual_norm_final}});
  for (const auto& step : solution.steps)
    report["continuation"].push_back({{"chi", step.chi}, {"cohesion_fraction", step.cohesion_fraction},
                                      {"h_max", step.h_max}, {"snes_iterations", step.snes_iterations}});
  write_text_atomically(dir / "profile.csv", profile_csv(solution));
  report["wall_time"] = elapsed();
  write_text_atomically(dir / "prediction.json", report.dump(2) + "\n");
  std::cout << "h_max = " << solution.h_max << " m (" << solution.h_max / d << " d) at s = " << solution.s_at_h_max
            << " m, theta = " << theta_deg << " deg; wrote " << (dir / "prediction.json").string() << "\n";
}

}  // namespace

void add_predict_command(CLI::App& app, int& /*exit_code*/) {
  auto options = std::make_shared<PredictOptions>();
  auto* sub = app.add_subcommand("predict",
                                 "continuum prediction of the flowing layer (mu(I) with cohesion, PETSc); "
                                 "further arguments such as -snes_monitor are passed to PETSc");
  sub->add_option("--rheology", options->rheology, "rheology TOML file")->required()->check(CLI::ExistingFile);
  sub->add_option("--rpm", options->rpm, "drum rotation rate (rpm)")->required()->check(CLI::PositiveNumber);
  sub->add_option("--surface-tension", options->surface_tension, "liquid surface tension gamma (N/m)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--theta-deg", options->theta_deg,
                  "dynamic angle of the free surface (deg); default: the file's [theta] fit in C_E");
  sub->add_option("--cells", options->cells, "grid cells N along the surface (default 200)")
      ->check(CLI::Range(4, 1000000));
  sub->add_option("--out", options->out, "output directory (prediction.json, profile.csv)")->required();
  sub->allow_extras();
  sub->callback([options, sub] { predict(*options, sub->remaining()); });
}

}  // namespace grainbridge::cli
