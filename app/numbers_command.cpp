// `grainbridge numbers`: the paper's dimensionless groups for one drum state, as JSON.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/commands.hpp"
#include "common/scales.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/report/analysis_json.hpp"

namespace grainbridge::cli {

namespace {

struct NumbersOptions {
  grainbridge::DrumState state;
  std::optional<double> drum_radius;
  double lambda = grainbridge::paper_lambda;
};

nlohmann::json numbers_output(const NumbersOptions& o) {
  grainbridge::DrumState s = o.state;
  s.drum_radius = o.drum_radius.value_or(96.0 * s.particle_radius);  // the paper's drum: R = 96 r_p
  auto out = coupling::report::numbers_json(grainbridge::dimensionless_numbers(s, o.lambda), o.lambda);
  out["inputs"] = coupling::report::drum_state_json(s);
  return out;
}

}  // namespace

void add_numbers_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<NumbersOptions>();
  auto* sub = app.add_subcommand("numbers", "Fr, Bo, We (SI and the paper's rpm convention) and C_E as JSON");
  auto& s = options->state;
  sub->add_option("--rpm", s.omega_rpm, "drum rotation rate (rpm)")->required()->check(non_negative());
  sub->add_option("--surface-tension", s.surface_tension, "liquid surface tension gamma (N/m), 0 = dry")
      ->required()
      ->check(non_negative());
  sub->add_option("--radius", options->drum_radius, "drum inner radius R (m); default 96 r_p")
      ->check(positive());
  sub->add_option("--particle-radius", s.particle_radius, "particle radius r_p (m)")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--density", s.density, "particle density (kg/m^3)")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--contact-angle-deg", s.contact_angle_deg, "liquid contact angle (degrees)")
      ->capture_default_str()
      ->check(contact_angle_degrees());
  sub->add_option("--lambda", options->lambda, "lambda in C_E = Bo^(1/2) + lambda Fr")
      ->capture_default_str()
      ->check(non_negative());
  sub->callback([options, &exit_code] {
    std::cout << numbers_output(*options).dump(2) << "\n";
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
