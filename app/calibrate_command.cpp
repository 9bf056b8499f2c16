// `grainbridge calibrate FIELDS.h5... --out rheology.toml`: fit the mu(I)-with-cohesion rheology
// to coarse-grained fields; options in docs/calibration.md.
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/shear_frame_option.hpp"
#include "coarse_grain/fields/fields.hpp"
#include "common/error.hpp"
#include "common/input_path.hpp"
#include "common/output_path.hpp"
#include "continuum/rheology_file.hpp"
#include "coupling/calibration/calibration.hpp"
#include "coupling/calibration/calibration_output.hpp"
#include "coupling/command_line/option_checks.hpp"

namespace grainbridge::cli {

namespace {

namespace cal = grainbridge::calibration;

struct CalibrateArgs {
  std::vector<std::string> fields;
  std::string out, json, dry, mu_from;
  std::vector<double> surface_tension, rpm, theta_deg, h_max;
  double dry_rpm = 0.0;
  cal::CalibrationOptions options;
};

// One value for every file, or a single value for all of them.
double per_file(const std::vector<double>& values, std::size_t k) {
  return values.size() == 1 ? values[0] : values.at(k);
}

void check_counts(const std::vector<double>& values, std::size_t files, const char* option) {
  if (!values.empty() && values.size() != 1 && values.size() != files)
    throw InputError(std::string("option ") + option + ": expected one value or one per fields file (" +
                     std::to_string(files) + ")");
}

double surface_tension_from_file(const std::string& path) {
  const auto parameters = coarse_grain::read_fields_parameters(path);
  if (const auto it = parameters.find("surface_tension"); it != parameters.end()) {
    if (!Bounds::non_negative().contains(it->second))
      throw InputError(path + ": surface_tension attribute " + std::to_string(it->second) + ": expected " +
                       Bounds::non_negative().describe() + ": give --surface-tension");
    return it->second;
  }
  throw InputError(
      path +
      ": no surface_tension attribute (coarse-grain records the one given with --surface-tension "
      "or the one a snapshots.h5 records; dumps record none): give --surface-tension, 0 for a "
      "dry case");
}

// mu(I) to hold, and the fallbacks for what calibration cannot measure, from a rheology file
// (read by the one reader of that format).
void hold_from_rheology_file(const std::string& path, cal::CalibrationOptions& o) {
  const auto file = continuum::read_rheology_file(path);
  const auto& dry = file.problem.rheology.dry;
  o.held_mu_i = dry;
  auto& u = o.unmeasured;
  u.chi = file.problem.chi;
  u.mu_w = file.problem.mu_w;
  if (file.theta_fit) {
    u.theta.intercept_deg = file.theta_fit->intercept_deg;
    u.theta.slope_deg = file.theta_fit->slope_deg;
    u.theta.lambda = file.theta_fit->lambda;
  }
  u.source = "from " + path;
}

std::vector<cal::CaseInput> case_inputs(const CalibrateArgs& a) {
  const std::size_t n = a.fields.size();
  check_counts(a.surface_tension, n, "--surface-tension");
  check_counts(a.rpm, n, "--rpm");
  if (!a.theta_deg.empty() && a.theta_deg.size() != n)
    throw InputError("option --theta-deg: expected one value per fields file");
  if (!a.h_max.empty() && a.h_max.size() != n)
    throw InputError("option --h-max: expected one value per fields file");
  if (a.rpm.empty()) throw InputError("option --rpm: required (the drum speed of the fields, rpm)");
  std::vector<cal::CaseInput> cases;
  for (std::size_t k = 0; k < n; ++k) {
    cal::CaseInput c;
    c.fields = a.fields[k];
    c.surface_tension =
        a.surface_tension.empty() ? surface_tension_from_file(a.fields[k]) : per_file(a.surface_tension, k);
    c.omega_rpm = per_file(a.rpm, k);
    if (!a.theta_deg.empty()) c.theta_deg = a.theta_deg[k];
    if (!a.h_max.empty()) c.h_max = a.h_max[k];
    cases.push_back(c);
  }
  if (!a.dry.empty())
    cases.push_back({a.dry, 0.0, a.dry_rpm > 0.0 ? a.dry_rpm : cases.front().omega_rpm, std::nullopt,
                     std::nullopt, "--dry (the fields of a dry case)"});
  std::vector<std::filesystem::path> fields;
  for (const auto& c : cases) fields.push_back(c.fields);
  check_distinct_inputs(fields, "case");
  return cases;
}

void print_summary(const cal::CalibrationResult& r, const std::string& out, const std::string& json) {
  for (const auto& c : r.cases) {
    std::cout << c.input.fields.string() << ": gamma = " << c.input.surface_tension << " N/m, "
              << c.input.omega_rpm << " rpm: " << c.selection.selected << " of " << c.selection.cells
              << " cells used";
    if (c.cohesion)
      std::cout << ", c = " << c.cohesion->c.value << " +- " << c.cohesion->c.half_width_95 << " Pa";
    std::cout << "\n";
    for (const auto& w : c.selection.warnings)
      std::cerr << "grainbridge: warning: " << c.input.fields.string() << ": " << w << "\n";
  }
  std::cout << "mu_s = " << r.mu_i.mu_s << ", mu_2 = " << r.mu_i.mu_2 << ", I_0 = " << r.mu_i.I_0
            << ", kappa_c = " << r.kappa_c.value << "\nwrote " << out << " and " << json << "\n";
}

void add_options(CLI::App* sub, CalibrateArgs& a) {
  sub->add_option("fields", a.fields, "coarse-grained fields files (xy)")
      ->required()
      ->check(input_file("a fields file"));
  sub->add_option("--out", a.out, "rheology TOML to write")->required();
  sub->add_option("--json", a.json, "calibration report (default: calibration.json beside --out)");
  sub->add_option("--dry", a.dry, "fields of a dry case (surface tension 0) for the mu(I) fit")
      ->check(input_file("a fields file"));
  sub->add_option("--dry-rpm", a.dry_rpm, "drum speed of the --dry case (default: that of the first file)")
      ->check(positive());
  sub->add_option("--mu-from", a.mu_from, "hold mu_s, mu_2, I_0 from this rheology file when no case is dry")
      ->check(input_file("a rheology TOML file"));
  sub->add_option("--surface-tension", a.surface_tension,
                  "N/m, one or one per file (default: the file's attribute)")
      ->check(non_negative());
  sub->add_option("--rpm", a.rpm, "drum speed, rpm, one or one per file")->required()->check(positive());
  sub->add_option("--theta-deg", a.theta_deg, "measured surface slope per file (deg): the theta-vs-C_E line")
      ->check(number_in(Bounds::open(0.0, 90.0)));
  sub->add_option("--h-max", a.h_max, "the DEM's h_max per file (m): the layer model's slope deficit")
      ->check(positive());
  auto& o = a.options;
  auto& s = o.selection;
  sub->add_option("--interface-factor", s.interface_factor, "flowing: |eps_s| > this x omega")
      ->capture_default_str()
      ->check(positive());
  add_shear_frame_option(sub, o.shear_frame);
  sub->add_option("--shear-rate-factor", s.shear_rate_factor, "flowing: gamma_dot > this x omega")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("shear_rate_factor")));
  sub->add_option("--surface-distance-d", s.surface_distance_d, "diameters below the free surface")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("surface_distance_d")));
  sub->add_option("--bed-fraction", s.bed_fraction, "phi > this x phi_bed")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("bed_fraction")));
  sub->add_option("--interface-distance-d", s.interface_distance_d, "diameters above the interface")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("interface_distance_d")));
  sub->add_option("--min-inertial-number", s.min_inertial_number, "I above this")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("min_inertial_number")));
  sub->add_option("--max-mu-error", s.max_mu_relative_error, "relative block error of mu below this")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("max_mu_error")));
  sub->add_option("--wall-distance-widths", o.wall_distance_widths, "CG widths from the mantle and bulges")
      ->capture_default_str()
      ->check(number_in(cal::selection_bounds("wall_distance_widths")));
  sub->add_option("--max-fit-iterations", o.max_fit_iterations,
                  "Levenberg-Marquardt iterations of the mu(I) fit")
      ->capture_default_str()
      ->check(whole_number_in(1, 1000000));
  sub->add_option("--particle-diameter", o.particle_diameter, "m (default: the file's mean_diameter)")
      ->check(positive());
  sub->add_option("--density", o.particle_density, "kg/m^3 (default: the file's particle_density)")
      ->check(positive());
  sub->add_option("--contact-angle-deg", o.contact_angle_deg,
                  "theta_C of F0 = 2 pi gamma r_p cos(theta_C) (default: the fields files' own, else 0)")
      ->check(contact_angle_degrees());
  sub->add_option("--drum-radius", o.drum.radius, "m")->capture_default_str()->check(positive());
  sub->add_option("--drum-depth", o.drum.depth, "m")->capture_default_str()->check(positive());
  // The rheology file's bound: a larger fill fraction failed only after the fit, at writing the file.
  sub->add_option("--fill-fraction", o.drum.fill_fraction, "bulk volume over drum volume")
      ->capture_default_str()
      ->check(number_in(continuum::fill_fraction_bounds));
  sub->add_option("--lifter-diameter", o.drum.lifter_diameter, "m")
      ->capture_default_str()
      ->check(non_negative());
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& /*exit_code*/) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* sub = app.add_subcommand("calibrate", "fit mu(I) and the cohesion kappa_c to coarse-grained fields");
  add_options(sub, *args);
  sub->callback([args] {
    auto& a = *args;
    const std::filesystem::path out(a.out);
    const std::filesystem::path json =
        a.json.empty() ? out.parent_path() / "calibration.json" : std::filesystem::path(a.json);
    std::vector<NamedPath> read_paths;
    for (const auto& f : a.fields) read_paths.push_back({f, "the input"});
    if (!a.dry.empty()) read_paths.push_back({a.dry, "the --dry input"});
    if (!a.mu_from.empty()) read_paths.push_back({a.mu_from, "the --mu-from input"});
    const std::string json_what = a.json.empty() ? "the report beside --out," : "--json";
    check_file_path(out, "--out");
    check_file_path(json, json_what);
    check_writes_apart(out, "--out", read_paths);
    read_paths.push_back({out, "--out"});
    check_writes_apart(json, json_what, read_paths);
    if (!a.mu_from.empty()) hold_from_rheology_file(a.mu_from, a.options);
    const auto result = cal::calibrate(case_inputs(a), a.options);
    cal::write_calibration(result, out, json);
    if (!result.ok())
      throw RunError(result.failure + " (selection per case in " + cal::failure_report_path(json).string() +
                     (std::filesystem::exists(out) ? "; the earlier " + out.string() + " and " +
                                                         json.filename().string() + " are left as they were"
                                                   : "") +
                     ")");
    print_summary(result, out.string(), json.string());
  });
}

}  // namespace grainbridge::cli
