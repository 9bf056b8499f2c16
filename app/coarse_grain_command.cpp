// `grainbridge coarse-grain INPUT... --out FIELDS.h5`: particle frames (our snapshots or other
// codes' dumps) to time-averaged continuum fields. Two passes over the input: the first finds the
// bounding box and the mean diameter (defaults are in diameters), the second coarse-grains.
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>

#include "app/commands.hpp"
#include "coarse_grain/coarse_grainer.hpp"
#include "coarse_grain/fields/derived_fields.hpp"
#include "coarse_grain/readers/read_frames.hpp"
#include "coarse_grain/settings.hpp"
#include "common/error.hpp"
#include "common/input_path.hpp"
#include "common/output_path.hpp"
#include "common/toml_input.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "dem/io/recorded_scene.hpp"

namespace grainbridge::cli {

namespace {

namespace cg = coarse_grain;

struct CoarseGrainArguments {
  std::vector<std::string> inputs, contact_dumps, contact_columns, line_origin, line_direction;
  std::string out, vti, config, kernel, coordinates, fields, format = "auto", slab;
  std::optional<double> width, width_d, spacing, spacing_d, from, to, density, surface_tension,
      contact_angle_deg, depth, z_min, z_max, strip_width, time_step;
  std::optional<int> threads;
};

Eigen::Vector3d planar_vector(const std::vector<std::string>& values, const char* option) {
  if (values.size() != 2) throw InputError(std::string(option) + ": expected two numbers X Y (m)");
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int k = 0; k < 2; ++k)
    if (!CLI::detail::lexical_cast(values[k], v[k]) || !std::isfinite(v[k]))
      throw InputError(std::string(option) + ": expected two finite numbers X Y (m), got " + values[0] + " " +
                       values[1]);
  return v;
}

// No surface tension given: the liquid the snapshot inputs record, when they all record one and the
// same (a dry run's 0 included), so that a dry case's fields say so. Inputs that record none (dumps,
// a bed wetted by a restart) or a scene this version cannot read leave it unknown, as before.
void take_recorded_liquid(cg::CoarseGrainSettings& s, const std::vector<std::string>& inputs,
                          bool contact_angle_given) {
  std::optional<dem::RecordedLiquid> shared;
  for (const auto& input : inputs) {
    std::optional<dem::RecordedLiquid> liquid;
    try {
      liquid = dem::recorded_liquid(input);
    } catch (const InputError&) {
      return;
    }
    if (!liquid || (shared && (liquid->surface_tension != shared->surface_tension ||
                               liquid->contact_angle_deg != shared->contact_angle_deg)))
      return;
    shared = liquid;
  }
  if (!shared) return;
  s.surface_tension = shared->surface_tension;
  if (!contact_angle_given) s.contact_angle = shared->contact_angle_deg * std::numbers::pi / 180.0;
  std::cout << "surface tension " << shared->surface_tension << " N/m";
  if (!contact_angle_given) std::cout << ", contact angle " << shared->contact_angle_deg << " deg";
  std::cout << ": as the scene " << (inputs.size() == 1 ? inputs.front() : "of every input") << " records\n";
}

// The [coarse_grain] table first, then every option given on the command line over it.
cg::CoarseGrainSettings make_settings(CoarseGrainArguments& a, cg::ReadOptions& read) {
  cg::CoarseGrainSettings s;
  bool contact_angle_given = a.contact_angle_deg.has_value();
  if (!a.config.empty()) {
    const auto doc = TomlDocument::load(a.config);
    const auto root = doc.root();
    const auto table = root.table("coarse_grain");
    if (!table) throw InputError(a.config + ": expected a [coarse_grain] table");
    cg::read_settings(*table, s);
    if (a.format == "auto")
      a.format = table->choice("format", "auto", {"auto", "grainbridge", "liggghts", "lammps"});
    if (!a.density && table->has("density"))
      a.density = table->required_number("density", Bounds::positive());
    if (!a.time_step && table->has("time_step"))
      a.time_step = table->required_number("time_step", Bounds::positive());
    if (a.vti.empty()) a.vti = table->string("vti", "");
    contact_angle_given = contact_angle_given || table->has("contact_angle_deg");
    table->finish();
  }
  if (!a.kernel.empty()) s.kernel = cg::parse_kernel_type(a.kernel);
  if (!a.coordinates.empty()) s.coordinates = cg::parse_coordinate_kind(a.coordinates);
  if (!a.fields.empty()) s.fields = cg::split_field_list(a.fields);
  cg::check_field_names(s.fields);  // before reading any input
  if (!a.slab.empty()) s.slab = a.slab;
  const auto take = [](std::optional<double>& target, const std::optional<double>& given) {
    if (given) target = given;
  };
  if (a.width || a.width_d) s.width = a.width, s.width_d = a.width_d;
  if (a.spacing || a.spacing_d) s.spacing = a.spacing, s.spacing_d = a.spacing_d;
  take(s.surface_tension, a.surface_tension);
  if (a.contact_angle_deg) s.contact_angle = *a.contact_angle_deg * std::numbers::pi / 180.0;
  take(s.depth, a.depth);
  take(s.z_min, a.z_min);
  take(s.z_max, a.z_max);
  if (a.from) s.time_from = *a.from;
  if (a.to) s.time_to = *a.to;
  if (a.threads) s.threads = *a.threads;
  if (!a.line_origin.empty()) s.line.origin = planar_vector(a.line_origin, "--line-origin");
  if (!a.line_direction.empty()) s.line.direction = planar_vector(a.line_direction, "--line-direction");
  if (a.strip_width) s.line.strip_width = *a.strip_width;
  if (s.coordinates == cg::CoordinateKind::line && !(s.line.strip_width > 0.0))
    throw InputError(
        "--coordinates line: expected --strip-width W > 0 (m; strip_width in a --config file), the width "
        "across the line that is averaged (the line itself has defaults: --line-origin 0 0, "
        "--line-direction 0 1)");
  if (!s.surface_tension) take_recorded_liquid(s, a.inputs, contact_angle_given);
  read.format = cg::parse_dump_format(a.format);
  read.density = a.density;
  read.time_step = a.time_step;
  read.time_from = s.time_from;
  read.time_to = s.time_to;
  for (const auto& p : a.contact_dumps) read.contact_dumps.emplace_back(p);
  read.contact_columns = a.contact_columns;
  return s;
}

void run(CoarseGrainArguments& a) {
  const std::vector<std::filesystem::path> inputs(a.inputs.begin(), a.inputs.end());
  check_distinct_inputs(inputs, "input");  // one file given twice would count its frames twice
  check_distinct_inputs({a.contact_dumps.begin(), a.contact_dumps.end()}, "--contacts file");
  cg::ReadOptions read;
  const cg::CoarseGrainSettings settings = make_settings(a, read);
  std::vector<NamedPath> read_paths;
  for (const auto& p : inputs) read_paths.push_back({p, "the input"});
  for (const auto& p : read.contact_dumps) read_paths.push_back({p, "the --contacts input"});
  prepare_file_path(a.out, "--out");
  check_writes_apart(a.out, "--out", read_paths);
  if (!a.vti.empty()) {
    prepare_file_path(a.vti, "--vti");
    read_paths.push_back({a.out, "--out"});
    check_writes_apart(a.vti, "--vti", read_paths);
  }
  cg::FrameSummary summary;
  cg::for_each_frame(inputs, read, [&](const Frame& f) { summary.add(f); });
  if (summary.frames == 0) throw InputError("coarse-grain: no frames between --from and --to in the input");
  cg::CoarseGrainer grainer(cg::resolve(settings, summary));
  cg::for_each_frame(inputs, read, [&](const Frame& f) { grainer.add(f); });
  const cg::Fields fields = grainer.finish();
  cg::write_fields(fields, a.out);
  if (!a.vti.empty()) cg::write_fields_vti(fields, a.vti);
  const auto& g = fields.grid;
  std::cout << "coarse-grained " << grainer.frames() << " frames on " << g.n[0] << " x " << g.n[1] << " x "
            << g.n[2] << " points (" << cg::kernel_name(grainer.config().kernel) << ", width "
            << grainer.config().width << " m) -> " << a.out << "\n";
}

}  // namespace

void add_coarse_grain_command(CLI::App& app, int& /*exit_code*/) {
  auto* sub =
      app.add_subcommand("coarse-grain", "coarse-grain particle frames into continuum fields (FIELDS.h5)");
  auto args = std::make_shared<CoarseGrainArguments>();
  auto& a = *args;
  sub->add_option("inputs", a.inputs,
                  "snapshots.h5, run directories' snapshot files or LIGGGHTS/LAMMPS dumps")
      ->required();
  sub->add_option("--out", a.out, "output fields file (HDF5)")->required();
  sub->add_option("--config", a.config,
                  "TOML file with a [coarse_grain] table (options given here override it)");
  sub->add_option("--kernel", a.kernel, "gauss | lucy | heaviside (default gauss)");
  auto* width =
      sub->add_option("--width", a.width, "kernel width in m (Gauss w, Lucy support c, Heaviside bin)")
          ->check(positive());
  sub->add_option("--width-d", a.width_d, "kernel width in mean diameters (default 0.5 / 1.7 / 2)")
      ->excludes(width)
      ->check(positive());
  auto* spacing = sub->add_option("--spacing", a.spacing, "grid spacing in m")->check(positive());
  sub->add_option("--spacing-d", a.spacing_d,
                  "grid spacing in mean diameters (default w/2; one bin for heaviside)")
      ->excludes(spacing)
      ->check(positive());
  sub->add_option("--coordinates", a.coordinates, "xy (cross-section averaged over z, default) | xyz | line");
  sub->add_option("--fields", a.fields, "comma-separated field names (default: all the data supports)");
  sub->add_option("--from", a.from, "first time (s), inclusive")->check(finite());
  sub->add_option("--to", a.to, "last time (s), inclusive")->check(finite());
  sub->add_option("--format", a.format, "auto | grainbridge | liggghts | lammps");
  sub->add_option("--density", a.density, "particle density (kg/m^3) for dumps without a mass column")
      ->check(positive());
  sub->add_option("--time-step", a.time_step, "s per dump timestep, for dumps that store steps only")
      ->check(positive());
  sub->add_option("--contacts", a.contact_dumps, "pair-local dumps with the contacts, matched by timestep");
  sub->add_option(
      "--contact-columns", a.contact_columns,
      "names for unnamed c_ID[k] columns: the LIGGGHTS compute, e.g. pair/gran/local, wall/gran/local, "
      "or pair/gran/local:id,force,delta with its keywords; one for every --contacts file or one per file");
  sub->add_option("--surface-tension", a.surface_tension,
                  "N/m (0: dry), recorded in the fields; above 0 enables reduced_pressure = P d^2 / F0, "
                  "F0 = 2 pi gamma r_p cos(theta_C); default: the scene a snapshots.h5 records")
      ->check(non_negative());
  sub->add_option("--contact-angle-deg", a.contact_angle_deg,
                  "theta_C of F0 (degrees; default: the recorded scene's with its surface tension, else 0)")
      ->check(contact_angle_degrees());
  sub->add_option("--vti", a.vti, "also write the fields as VTK image data for ParaView");
  sub->add_option("--slab", a.slab, "whole (default) | core: |z - T/2| < T/2 - 2d");
  sub->add_option("--depth", a.depth,
                  "drum depth T in m (end plates at 0 and T; default: the particles' z extent)")
      ->check(positive());
  sub->add_option("--z-min", a.z_min, "lower end of the averaging slab (m)")->check(finite());
  sub->add_option("--z-max", a.z_max, "upper end of the averaging slab (m)")->check(finite());
  sub->add_option("--line-origin", a.line_origin, "X Y: a point of the profile line (m)")->expected(2);
  sub->add_option("--line-direction", a.line_direction, "X Y: direction of the profile line")->expected(2);
  sub->add_option("--strip-width", a.strip_width, "width of the strip averaged across the line (m)")
      ->check(non_negative());
  sub->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")->check(thread_count());
  sub->callback([args] { run(*args); });
}

}  // namespace grainbridge::cli
