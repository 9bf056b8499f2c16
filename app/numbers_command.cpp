// `grainbridge numbers`: the paper's dimensionless groups for one drum state, as JSON.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/scales.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/report/analysis_json.hpp"
#include "dem/scene/plausibility.hpp"

namespace grainbridge::cli {

namespace {

struct NumbersOptions {
  grainbridge::DrumState state;
  std::optional<double> drum_radius;
  double lambda = grainbridge::paper_lambda;
};

// The scenes' limit on the drum speed (dem/scene/plausibility.hpp); 1e300 rpm gave Fr = null.
void check_speed(const grainbridge::DrumState& s) {
  const double omega = grainbridge::rpm_to_rad_per_s(s.omega_rpm);
  if (omega * omega * s.drum_radius / s.gravity <= dem::max_froude) return;
  const double max_rpm =
      std::sqrt(dem::max_froude * s.gravity / s.drum_radius) * 60.0 / (2.0 * std::numbers::pi);
  std::ostringstream msg;
  msg << "--rpm: expected at most " << max_rpm << " rpm (omega^2 R / g <= " << dem::max_froude
      << ", far into centrifuging, for R = " << s.drum_radius << " m), got " << s.omega_rpm;
  throw InputError(msg.str());
}

// Each option is finite, but a group can still overflow (a surface tension of 1e308 N/m); JSON
// would print it as null. Fr is bounded by check_speed; dry, We is infinite by definition.
void check_finite(const grainbridge::DimensionlessNumbers& n, const grainbridge::DrumState& s,
                  double lambda) {
  std::string overflowed;
  const auto check = [&](const char* name, double value) {
    if (!std::isfinite(value)) overflowed += (overflowed.empty() ? "" : ", ") + std::string(name);
  };
  check("Bo", n.Bo);
  check("C_E", n.C_E);
  if (s.surface_tension > 0.0) {
    check("We", n.We);
    check("We_paper", n.We_paper);
  }
  if (overflowed.empty()) return;
  std::ostringstream msg;
  msg << overflowed << " overflow for --rpm " << s.omega_rpm << " --surface-tension " << s.surface_tension
      << " --radius " << s.drum_radius << " --particle-radius " << s.particle_radius << " --density "
      << s.density << " --contact-angle-deg " << s.contact_angle_deg << " --lambda " << lambda
      << ": expected the options of a drum whose numbers are finite";
  throw InputError(msg.str());
}

nlohmann::json numbers_output(const NumbersOptions& o) {
  grainbridge::DrumState s = o.state;
  s.drum_radius = o.drum_radius.value_or(96.0 * s.particle_radius);  // the paper's drum: R = 96 r_p
  check_speed(s);
  const auto numbers = grainbridge::dimensionless_numbers(s, o.lambda);
  check_finite(numbers, s, o.lambda);
  auto out = coupling::report::numbers_json(numbers, o.lambda);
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
