#include "coupling/pipeline/sweep_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <functional>
#include <iomanip>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <tuple>

#include "common/error.hpp"
#include "common/thread_limit.hpp"
#include "common/toml_input.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/rheology_file.hpp"
#include "coupling/calibration/cell_selection.hpp"
#include "coupling/pipeline/sweep.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

namespace {

// The shortest text that reads back as `v`, to tell apart values that number_text does not, and
// to pass a spec's value to a step as it was written.
std::string exact_text(double v) {
  std::array<char, 32> text{};
  return {text.data(), std::to_chars(text.data(), text.data() + text.size(), v).ptr};
}

void option(std::vector<std::string>& out, const std::string& flag, const std::optional<double>& v) {
  if (v) out.insert(out.end(), {flag, exact_text(*v)});
}

std::optional<double> optional_number(const TomlTable& t, const char* key, Bounds b = Bounds::any()) {
  if (!t.has(key)) return std::nullopt;
  return t.number(key, 0.0, b);
}

std::vector<std::string> coarse_grain_options(const TomlTable& t) {
  std::vector<std::string> out;
  out.insert(out.end(), {"--kernel", t.choice("kernel", "gauss", {"gauss", "lucy", "heaviside"})});
  option(out, "--width-d", optional_number(t, "width_d", Bounds::positive()));
  option(out, "--spacing-d", optional_number(t, "spacing_d", Bounds::positive()));
  option(out, "--from", optional_number(t, "from", Bounds::non_negative()));
  option(out, "--to", optional_number(t, "to", Bounds::positive()));
  if (t.has("slab")) out.insert(out.end(), {"--slab", t.choice("slab", "whole", {"whole", "core"})});
  return out;
}

std::vector<std::string> calibrate_options(const TomlTable& t) {
  std::vector<std::string> out;
  for (const auto& [key, bounds] : calibration::selection_option_bounds) {
    std::string flag = std::string("--") + key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    option(out, flag, optional_number(t, key, bounds));
  }
  return out;
}

// [interface]: one definition of the flow-solid interface for both the analysis and the calibration.
void interface_options(const TomlTable& t, SweepSpec& spec) {
  const std::string frame = t.choice("shear_frame", "invariant", {"invariant", "lab"});
  for (auto* options : {&spec.analyze_options, &spec.calibrate_options})
    options->insert(options->end(), {"--shear-frame", frame});
  const auto factor = optional_number(t, "critical_factor", Bounds::positive());
  option(spec.analyze_options, "--critical-factor", factor);
  option(spec.calibrate_options, "--interface-factor", factor);
  option(spec.analyze_options, "--skin-d", optional_number(t, "skin_d", Bounds::non_negative()));
}

}  // namespace

std::string gamma_name(double surface_tension) { return "gamma" + number_text(surface_tension); }
std::string rpm_name(double rpm) { return "rpm" + number_text(rpm); }

std::string SweepCase::name() const { return gamma_name(surface_tension) + "_" + rpm_name(omega_rpm); }

void check_distinct_names(const TomlTable& t, std::string_view key, const std::vector<double>& values,
                          const std::function<std::string(double)>& name) {
  for (std::size_t k = 1; k < values.size(); ++k)
    for (std::size_t j = 0; j < k; ++j) {
      if (name(values[j]) != name(values[k])) continue;
      if (values[j] == values[k])
        t.fail(key, "distinct values; " + exact_text(values[k]) + " is given twice");
      t.fail(key, "values of distinct names; " + exact_text(values[j]) + " and " + exact_text(values[k]) +
                      " are both named " + name(values[k]));
    }
}

// Grid values equal to round-off (a value written as 0.073 and as 7.3e-2).
bool contains(std::span<const double> v, double x) {
  return std::any_of(v.begin(), v.end(),
                     [x](double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x)); });
}

std::vector<SweepCase> grid_cases(const std::vector<double>& gamma, const std::vector<double>& rpm,
                                  const std::vector<double>& test_rpm,
                                  const std::vector<double>& test_gamma) {
  std::vector<SweepCase> cases;
  for (double g : gamma)
    for (double w : rpm)
      cases.push_back({g, w, contains(test_rpm, w) || contains(test_gamma, g) ? "test" : "train"});
  return cases;
}

void read_pipeline_tables(const TomlTable& root, SweepSpec& spec) {
  if (const auto run = root.table("run")) {
    spec.threads = static_cast<int>(run->integer("threads", 0, 0, max_threads));
    // run's --steps range: a larger count failed every case's run after the spec was accepted.
    if (run->has("steps"))
      spec.steps = run->integer("steps", 1, 1, static_cast<std::int64_t>(dem::max_steps));
    if (run->has("duration")) spec.duration = run->required_number("duration", Bounds::positive());
    run->finish();
  }
  if (const auto t = root.table("coarse_grain")) {
    spec.coarse_grain_options = coarse_grain_options(*t);
    t->finish();
  }
  if (const auto t = root.table("interface")) {
    interface_options(*t, spec);
    t->finish();
  }
  if (const auto t = root.table("calibrate")) {
    const auto own = calibrate_options(*t);
    spec.calibrate_options.insert(spec.calibrate_options.end(), own.begin(), own.end());
    t->finish();
  }
  if (const auto t = root.table("predict")) {
    if (t->has("cells"))
      spec.predict_options = {
          "--cells", std::to_string(t->integer("cells", 200, continuum::min_cells, continuum::max_cells))};
    t->finish();
  }
}

std::string edited_scene(const fs::path& base_scene, const std::function<void(TomlEditor&)>& edit,
                         const std::string& change) {
  TomlEditor scene = TomlEditor::load(base_scene);
  edit(scene);
  return "# Derived by the grainbridge pipeline from " + base_scene.string() + ": " + change + "\n" +
         scene.text() + "\n";
}

namespace {

void derive_liquid(TomlEditor& scene, double surface_tension, std::optional<double> duration) {
  if (surface_tension == 0.0)
    scene.erase_table("liquid");
  else
    scene.set_number("liquid", "surface_tension", surface_tension);
  if (duration) scene.set_number("time", "duration", *duration);
}

void derive_case(TomlEditor& scene, const fs::path& base_scene, const SweepCase& c,
                 std::optional<double> duration) {
  if (!scene.has_table("drum"))
    throw InputError(base_scene.string() + ": table [drum]: expected, a sweep varies its speed_rpm");
  scene.set_number("drum", "speed_rpm", c.omega_rpm);
  derive_liquid(scene, c.surface_tension, duration);
}

// Why `run` would refuse the base scene after `edit`, if it would.
std::optional<std::string> scene_error(const fs::path& base_scene, const std::string& case_name,
                                       const std::function<void(TomlEditor&)>& edit) {
  // The line numbers are those of the derived text, so the name says it is not the base file.
  const std::string name = base_scene.string() + " as case " + case_name + " derives it";
  try {
    (void)dem::parse_scene_text(edited_scene(base_scene, edit, case_name), name);
  } catch (const InputError& e) {
    return e.what();
  }
  return std::nullopt;
}

std::optional<std::string> refused_scene(const fs::path& base_scene, const SweepCase& c,
                                         const std::function<void(TomlEditor&)>& edit,
                                         std::optional<double> duration) {
  return scene_error(base_scene, c.name(), [&](TomlEditor& scene) {
    if (edit) edit(scene);
    derive_case(scene, base_scene, c, duration);
  });
}

// A file the spec names that does not hold what the steps read failed every case, after the DEM:
// `file`, under `key`, must be a regular file that `read` reads; `what` names it, `read_as` says how.
void check_named_file(const TomlTable& root, const std::string& key, const fs::path& file,
                      const std::string& what, const std::string& read_as,
                      const std::function<void(const fs::path&)>& read) {
  if (!fs::is_regular_file(file))
    root.fail(key,
              what + " (" + file.string() + (fs::exists(file) ? " is not a regular file)" : " not found)"));
  try {
    read(file);
  } catch (const InputError& e) {
    root.fail(key, what + " " + read_as + "; " + e.what());
  }
}

void check_base_scene(const TomlTable& root, const fs::path& scene) {
  check_named_file(root, "base_scene", scene, "a scene file", "in TOML",
                   [](const fs::path& f) { (void)TomlEditor::load(f); });
}

void check_rheology_file(const TomlTable& root, const fs::path& rheology) {
  check_named_file(root, "rheology", rheology, "a rheology file", "as predict reads it (docs/continuum.md)",
                   [](const fs::path& f) { (void)continuum::read_rheology_file(f); });
}

// A case whose scene `run` refuses would fail only after the cases before it had run. The grid key
// named is the value the scene refuses: the speed when the case's surface tension alone (at the
// base scene's own speed) is accepted, else the surface tension.
void check_cases_scenes(const TomlTable& grid, const SweepSpec& spec) {
  for (const auto& c : spec.cases) {
    const auto refused = refused_scene(spec.base_scene, c, {}, spec.duration);
    if (!refused) continue;
    const bool by_speed = !scene_error(spec.base_scene, c.name(), [&](TomlEditor& scene) {
      derive_liquid(scene, c.surface_tension, spec.duration);
    });
    grid.fail(by_speed ? "rpm" : "surface_tension", "cases the base scene accepts; " + *refused);
  }
}

// [coarse_grain] from and to within the runs: a window that ends before it starts, or starts after
// the runs end, failed every case at coarse-grain after its DEM run.
void check_window(const TomlTable& t, const SweepSpec& spec) {
  const auto from = optional_number(t, "from"), to = optional_number(t, "to");
  if (!from && !to) return;
  const auto steady = steady_window(spec.base_scene, spec.steps, spec.duration);
  if (from && !(*from < steady.to))
    t.fail("from", "a time before the runs end at t = " + number_text(steady.to) + " s (" +
                       spec.base_scene.string() + ": [time] settle + duration" +
                       (spec.steps ? ", or [run] steps" : "") + "), got " + number_text(*from));
  if (to && !(*to > from.value_or(steady.from)))
    t.fail("to", "a time after " +
                     (from ? "from = " + number_text(*from)
                           : "the default from, settle + duration / 2 = " + number_text(steady.from)) +
                     " s, got " + number_text(*to));
}

}  // namespace

SweepSpec read_sweep_spec(const fs::path& path) {
  const auto doc = TomlDocument::load(path);
  const auto root = doc.root();
  const fs::path dir = path.parent_path();
  SweepSpec spec;
  spec.name = root.string("name", path.stem().string());
  spec.description = root.string("description", "");
  if (!root.has("base_scene")) root.fail("base_scene", "the scene file the cases derive from");
  spec.base_scene = dir / root.string("base_scene", "");
  check_base_scene(root, spec.base_scene);
  if (root.has("rheology")) {
    spec.rheology = dir / root.string("rheology", "");
    check_rheology_file(root, *spec.rheology);
  }
  const auto grid = root.table("grid");
  if (!grid) root.fail("grid", "a [grid] table with surface_tension and rpm arrays");
  // calibrate and predict take a speed > 0 rpm and a surface tension >= 0.
  const Bounds gamma_bounds = Bounds::non_negative(), rpm_bounds = Bounds::positive();
  const auto gamma = grid->numbers("surface_tension", gamma_bounds);
  const auto rpm = grid->numbers("rpm", rpm_bounds);
  const auto test_rpm = grid->numbers("test_rpm", rpm_bounds);
  const auto test_gamma = grid->numbers("test_surface_tension", gamma_bounds);
  grid->finish();  // a misspelt key first: it is why a required one is missing
  if (gamma.empty())
    grid->fail("surface_tension", "an array of at least one, each " + gamma_bounds.describe());
  if (rpm.empty()) grid->fail("rpm", "an array of at least one, each " + rpm_bounds.describe());
  check_distinct_names(*grid, "surface_tension", gamma, gamma_name);
  check_distinct_names(*grid, "rpm", rpm, rpm_name);
  check_distinct_names(*grid, "test_rpm", test_rpm, rpm_name);
  check_distinct_names(*grid, "test_surface_tension", test_gamma, gamma_name);
  // A held-out value the grid does not have would hold out nothing, silently.
  // Both values are written out in full: a case's name rounds them to 6 digits.
  for (const auto& [key, held_out, grid_key, values] :
       {std::tuple{"test_rpm", &test_rpm, "rpm", &rpm},
        std::tuple{"test_surface_tension", &test_gamma, "surface_tension", &gamma}}) {
    std::string list;
    for (double g : *values) list += (list.empty() ? "" : ", ") + exact_text(g);
    for (double v : *held_out)
      if (!contains(*values, v))
        grid->fail(key, "values of the grid's own list; " + exact_text(v) + " is not in it (" + grid_key +
                            " = [" + list + "])");
  }
  spec.cases = grid_cases(gamma, rpm, test_rpm, test_gamma);
  read_pipeline_tables(root, spec);
  root.finish();
  check_cases_scenes(*grid, spec);
  if (const auto t = root.table("coarse_grain")) check_window(*t, spec);
  return spec;
}

std::string derived_scene(const fs::path& base_scene, const SweepCase& c, std::optional<double> duration) {
  return edited_scene(
      base_scene, [&](TomlEditor& scene) { derive_case(scene, base_scene, c, duration); },
      "[liquid].surface_tension = " + number_text(c.surface_tension) +
          " N/m, [drum].speed_rpm = " + number_text(c.omega_rpm) +
          (duration ? ", [time].duration = " + number_text(*duration) + " s" : ""));
}

std::optional<std::string> refused_case(const fs::path& base_scene, const std::vector<SweepCase>& cases,
                                        const std::function<void(TomlEditor&)>& edit,
                                        std::optional<double> duration) {
  for (const auto& c : cases)
    if (auto refused = refused_scene(base_scene, c, edit, duration)) return refused;
  return std::nullopt;
}

// The base scene as `run` reads it (dem::parse_scene: its defaults, its checks), so the pipeline
// never sees a drum different from the one simulated.
grainbridge::DrumState drum_state(const fs::path& base_scene, const SweepCase& c) {
  grainbridge::DrumState s = dem::drum_state(dem::parse_scene(base_scene));
  s.omega_rpm = c.omega_rpm;
  s.surface_tension = c.surface_tension;
  return s;
}

calibration::DrumDescription drum_description(const fs::path& base_scene) {
  const auto scene = dem::parse_scene(base_scene);
  calibration::DrumDescription d;
  if (!scene.drum) return d;
  const auto& walls = scene.drum->walls;
  d.radius = walls.radius;
  d.depth = walls.depth;
  d.lifter_diameter = walls.lifters > 0 ? walls.lifter_diameter : 0.0;
  constexpr double bulk_solid_fraction = 0.6;
  if (walls.depth > 0.0)
    d.fill_fraction =
        scene.solid_volume() / bulk_solid_fraction / (std::numbers::pi * d.radius * d.radius * d.depth);
  return d;
}

}  // namespace grainbridge::pipeline
