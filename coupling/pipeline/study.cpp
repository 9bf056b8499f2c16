#include "coupling/pipeline/study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "coupling/calibration/levenberg_marquardt.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

std::optional<double> StudyRow::difference() const {
  if (!estimate || !reference) return std::nullopt;
  return *estimate - *reference;
}

std::optional<double> StudyRow::scaled_difference() const {
  const auto d = difference();
  if (!d) return std::nullopt;
  if (!relative_observable(observable)) return std::abs(*d);
  if (!(std::abs(*reference) > 0.0)) return std::nullopt;
  return std::abs(*d) / std::abs(*reference);
}

namespace {

// A level as run: its setting (without overrides equal to the base), the sweep it ran, the
// window it averaged and its per-block estimates (case -> observable -> one value per block).
struct Level {
  StudySetting setting;
  fs::path dir;
  SweepOutcome outcome;
  SteadyWindow window;
  double dem_fraction = 1.0;  // simulated time the level needs over the time the DEM ran
  std::map<std::string, std::map<std::string, std::vector<double>>> blocks;
};

bool relatively_equal(double a, double b, double tolerance) {
  return std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b));
}

// Overrides equal to the base scene's own values are dropped, so a knob's base-valued level
// shares the base DEM run instead of repeating it.
StudySetting normalized(const StudySpec& spec, StudySetting s) {
  for (auto it = s.begin(); it != s.end();) {
    const auto base = spec.base_values.find(it->first);
    const bool same = base != spec.base_values.end() && relatively_equal(base->second, it->second, 1e-12);
    it = same ? s.erase(it) : std::next(it);
  }
  return s;
}

void set_option(std::vector<std::string>& options, const std::string& flag, const std::string& value) {
  auto it = std::find(options.begin(), options.end(), flag);
  if (it != options.end() && it + 1 != options.end())
    *(it + 1) = value;
  else
    options.insert(options.end(), {flag, value});
}

// The sweep a level runs: its scene, and the coarse-graining window, width and spacing and the
// continuum grid it sets.
SweepSpec level_sweep(const StudySpec& spec, const StudySetting& s, const fs::path& scene,
                      const SteadyWindow& window) {
  SweepSpec out = spec.pipeline;
  out.base_scene = scene;
  set_option(out.coarse_grain_options, "--from", argument_text(window.from));
  set_option(out.coarse_grain_options, "--to", argument_text(window.to));
  if (auto it = s.find("cg_width_d"); it != s.end())
    set_option(out.coarse_grain_options, "--width-d", argument_text(it->second));
  if (auto it = s.find("cg_spacing_d"); it != s.end())
    set_option(out.coarse_grain_options, "--spacing-d", argument_text(it->second));
  if (auto it = s.find("continuum_cells"); it != s.end())
    set_option(out.predict_options, "--cells", std::to_string(static_cast<long>(it->second)));
  return out;
}

// Whether every case of a level left in `dir` has its finished DEM run (one another level can
// share).
bool dem_runs_finished(const fs::path& dir, const std::vector<SweepCase>& cases) {
  return std::all_of(cases.begin(), cases.end(), [&](const SweepCase& c) {
    const fs::path run = dir / "cases" / c.name();
    return fs::exists(run / "logs" / "run.done") && fs::exists(run / "run" / "summary.json");
  });
}

// Points every case's run/ of `dir` at the finished run of `owner` (the level whose DEM it
// shares); false when one of those runs did not finish.
bool share_dem_runs(const fs::path& owner, const fs::path& dir, const std::vector<SweepCase>& cases) {
  if (!dem_runs_finished(owner, cases)) return false;
  for (const auto& c : cases) {
    const fs::path from = owner / "cases" / c.name(), to = dir / "cases" / c.name();
    fs::create_directories(to / "logs");
    if (!fs::exists(to / "run")) fs::create_directory_symlink(fs::canonical(from / "run"), to / "run");
    fs::copy_file(from / "logs" / "run.done", to / "logs" / "run.done", fs::copy_options::overwrite_existing);
  }
  return true;
}

void print_progress(std::size_t index, std::size_t count, const Level& level) {
  std::cout << "[" << index + 1 << "/" << count << "] " << setting_name(level.setting) << ":";
  for (const auto& c : level.outcome.cases) {
    std::cout << "  " << c.spec.name() << " ";
    if (!c.ok() && !c.analysed()) {
      std::cout << c.status;
      continue;
    }
    std::cout << std::fixed << std::setprecision(1) << "theta " << c.theta_deg_dem.value_or(NAN)
              << " deg, h_max " << 1e3 * c.h_max_dem.value_or(NAN) << " mm";
    if (const auto it = c.step_costs.find("run"); it != c.step_costs.end())
      std::cout << " (DEM " << std::setprecision(0) << it->second.wall_time << " s)";
  }
  std::cout << std::defaultfloat << std::endl;
}

// The part of a setting that changes the fields (all but the continuum's grid).
StudySetting fields_part(const StudySetting& setting) {
  StudySetting out;
  for (const auto& [name, value] : setting)
    if (knob_info(name).stage != KnobStage::continuum) out[name] = value;
  return out;
}

void run_blocks(const StudySpec& spec, const StudyRun& run, const SweepSpec& sweep, Level& level) {
  if (spec.blocks < 2) return;
  const double width = level.window.length() / spec.blocks;
  for (int b = 0; b < spec.blocks; ++b) {
    const fs::path dir = level.dir / "blocks" / ("block" + std::to_string(b));
    if (!share_dem_runs(level.dir, dir, sweep.cases)) return;
    SweepSpec block = sweep;
    set_option(block.coarse_grain_options, "--from", argument_text(level.window.from + b * width));
    set_option(block.coarse_grain_options, "--to", argument_text(level.window.from + (b + 1) * width));
    const auto outcome = run_sweep(block, {run.executable, dir, run.resume, true, true, "", false, run.jobs});
    for (const auto& c : outcome.cases) {
      auto& per = level.blocks[c.spec.name()];
      if (c.theta_deg_dem) per["theta"].push_back(*c.theta_deg_dem);
      if (c.repose_angle_deg_dem) per["repose_angle"].push_back(*c.repose_angle_deg_dem);
      if (c.h_max_dem) per["h_max"].push_back(*c.h_max_dem);
    }
  }
}

Level run_level(const StudySpec& spec, const StudyRun& run, const StudySetting& setting,
                std::map<StudySetting, fs::path>& dem_owner, const std::map<StudySetting, Level>& done,
                StudyOutcome& outcome) {
  Level level;
  level.setting = setting;
  level.dir = run.out / "levels" / setting_name(setting);
  fs::create_directories(level.dir);
  const fs::path scene = level.dir / "scene.toml";
  write_text_atomically(scene, study_scene(spec, setting));
  level.window = spec.window;
  if (auto it = setting.find("window"); it != setting.end()) level.window.to = spec.window.from + it->second;
  level.dem_fraction = level.window.to / spec.steady.to;
  const auto sweep = level_sweep(spec, setting, scene, level.window);
  const auto dem = dem_part(setting);
  const auto owner = dem_owner.find(dem);
  const bool shares = owner != dem_owner.end();
  if (!shares) dem_owner[dem] = level.dir;
  if (shares && !share_dem_runs(owner->second, level.dir, sweep.cases)) {
    for (const auto& c : sweep.cases) {
      CaseOutcome failed;
      failed.spec = c;
      failed.dir = level.dir / "cases" / c.name();
      failed.status = "not run: the DEM run it shares (" + owner->second.string() + ") did not finish";
      level.outcome.cases.push_back(failed);
    }
    return level;
  }
  level.outcome =
      run_sweep(sweep, {run.executable, level.dir, run.resume, shares, false, "", false, run.jobs});
  outcome.commands.insert(outcome.commands.end(), level.outcome.commands.begin(),
                          level.outcome.commands.end());
  // A level that differs only in the continuum's grid has the same fields, so the same blocks.
  const auto same_fields = done.find(fields_part(setting));
  if (same_fields != done.end())
    level.blocks = same_fields->second.blocks;
  else
    run_blocks(spec, run, sweep, level);
  return level;
}

bool calibrated_observable(const std::string& o) {
  return o == "mu_s" || o == "mu_2" || o == "I_0" || o == "kappa_c";
}

struct Measured {
  std::optional<double> estimate, error, error_interval;
};

// Standard error and 95 % half-width from an interval [lo, hi] read as estimate +- 1.96 sigma.
Measured from_interval(double value, const json& interval) {
  Measured m{value, std::nullopt, std::nullopt};
  if (interval.is_array() && interval.size() == 2 && interval[0].is_number() && interval[1].is_number()) {
    m.error_interval = 0.5 * (interval[1].get<double>() - interval[0].get<double>());
    m.error = *m.error_interval / 1.96;
  }
  return m;
}

Measured from_blocks(std::optional<double> estimate, const std::vector<double>& blocks) {
  Measured m{estimate, std::nullopt, std::nullopt};
  const int n = static_cast<int>(blocks.size());
  if (!estimate || n < 2) return m;
  double mean = 0.0, var = 0.0;
  for (double b : blocks) mean += b / n;
  for (double b : blocks) var += (b - mean) * (b - mean) / (n - 1);
  m.error = std::sqrt(var / n);
  m.error_interval = calibration::student_t_95(n - 1) * *m.error;
  return m;
}

Measured measure_case(const Level& level, const CaseOutcome& c, const std::string& o) {
  const auto blocks_of = [&](const std::string& name) {
    const auto it = level.blocks.find(c.spec.name());
    if (it == level.blocks.end() || !it->second.count(name)) return std::vector<double>{};
    return it->second.at(name);
  };
  if (o == "theta") return from_blocks(c.theta_deg_dem, blocks_of("theta"));
  if (o == "repose_angle") return from_blocks(c.repose_angle_deg_dem, blocks_of("repose_angle"));
  if (o == "h_max") return from_blocks(c.h_max_dem, blocks_of("h_max"));
  if (o == "h_max_continuum") return {c.h_max_continuum_dem_theta, std::nullopt, std::nullopt};
  if (o == "alpha" && c.alpha)
    return from_interval(*c.alpha, c.alpha_interval ? json(*c.alpha_interval) : json());
  return {};
}

Measured measure_calibrated(const Level& level, const std::string& o) {
  const auto& cal = level.outcome.calibration;
  if (!cal.is_object() || !cal.contains(o) || !cal[o].is_object() || !cal[o].contains("value") ||
      !cal[o]["value"].is_number())
    return {};
  return from_interval(cal[o]["value"].get<double>(),
                       cal[o].contains("interval95") ? cal[o]["interval95"] : json());
}

StepCost step_cost(const CaseOutcome& c, const std::string& step) {
  const auto it = c.step_costs.find(step);
  return it == c.step_costs.end() ? StepCost{} : it->second;
}

// What a knob's level costs for a case's observable: the steps from the knob's own stage on
// (a window also shortens the DEM, scaled to the simulated time it needs), and the continuum
// solve for the continuum's h_max.
void add_case_cost(StudyRow& row, const Level& level, const CaseOutcome& c, bool continuum) {
  const auto stage = knob_info(row.knob).stage;
  std::vector<std::string> steps;
  if (stage != KnobStage::continuum) steps = {"coarse-grain", "analyze"};
  if (continuum) steps.push_back("predict-dem-theta");
  const auto dem = step_cost(c, "run");
  if (stage == KnobStage::dem || row.knob == "window") {
    row.dem_wall_time += dem.wall_time * level.dem_fraction;
    row.wall_time += dem.wall_time * level.dem_fraction;
    row.cpu_time += dem.cpu_time * level.dem_fraction;
  }
  for (const auto& step : steps)
    row.wall_time += step_cost(c, step).wall_time, row.cpu_time += step_cost(c, step).cpu_time;
  for (const auto& [step, cost] : c.step_costs)
    row.peak_memory_bytes = std::max(row.peak_memory_bytes, cost.peak_memory_bytes);
  const auto summary = read_json_file(c.dir / "run" / "summary.json");
  if (summary && summary->contains("particle_steps_per_second") &&
      (*summary)["particle_steps_per_second"].is_number()) {
    const double rate = (*summary)["particle_steps_per_second"].get<double>();
    row.particle_steps_per_second =
        row.particle_steps_per_second ? std::min(*row.particle_steps_per_second, rate) : rate;
  }
}

// The (observable, case) rows a level of `knob` has: per case, or "all" for the calibrated
// observables; alpha and kappa_c only where a case is wet; the continuum's grid changes nothing
// upstream of the solve.
std::vector<std::pair<std::string, const SweepCase*>> row_keys(const StudySpec& spec,
                                                               const std::string& knob) {
  const auto& cases = spec.pipeline.cases;
  const bool wet =
      std::any_of(cases.begin(), cases.end(), [](const SweepCase& c) { return c.surface_tension > 0.0; });
  std::vector<std::pair<std::string, const SweepCase*>> keys;
  for (const auto& o : spec.observables) {
    if (knob_info(knob).stage == KnobStage::continuum && o != "h_max_continuum") continue;
    if (calibrated_observable(o)) {
      if (o != "kappa_c" || wet) keys.emplace_back(o, nullptr);
      continue;
    }
    for (const auto& c : cases)
      if (o != "alpha" || c.surface_tension > 0.0) keys.emplace_back(o, &c);
  }
  return keys;
}

std::string key_case(const SweepCase* c) { return c ? c->name() : "all"; }

std::vector<StudyRow> level_rows(const StudySpec& spec, const StudyKnob& knob, double value,
                                 const Level& level) {
  std::vector<StudyRow> rows;
  for (const auto& [o, sweep_case] : row_keys(spec, knob.name)) {
    StudyRow r;
    r.knob = knob.name;
    r.value = value;
    r.reference_level = value == knob.reference;
    r.observable = o;
    r.case_name = key_case(sweep_case);
    if (!sweep_case) {
      const auto m = measure_calibrated(level, o);
      r.estimate = m.estimate, r.error = m.error, r.error_interval = m.error_interval;
      for (const auto& c : level.outcome.cases) add_case_cost(r, level, c, false);
      r.wall_time += level.outcome.calibration_cost.wall_time;
      r.cpu_time += level.outcome.calibration_cost.cpu_time;
      r.status = r.estimate ? "ok" : "not measured: calibration " + level.outcome.calibration_status;
      rows.push_back(r);
      continue;
    }
    const auto c = std::find_if(level.outcome.cases.begin(), level.outcome.cases.end(),
                                [&](const CaseOutcome& x) { return x.spec.name() == r.case_name; });
    if (c == level.outcome.cases.end()) continue;
    const auto m = measure_case(level, *c, o);
    r.estimate = m.estimate, r.error = m.error, r.error_interval = m.error_interval;
    add_case_cost(r, level, *c, o == "h_max_continuum");
    r.status = r.estimate ? "ok" : c->status == "ok" ? "not measured" : c->status;
    rows.push_back(r);
  }
  return rows;
}

// Each row's reference is the same observable and case at its knob's reference level.
void attach_references(std::vector<StudyRow>& rows) {
  for (auto& r : rows) {
    const auto ref = std::find_if(rows.begin(), rows.end(), [&](const StudyRow& x) {
      return x.reference_level && x.knob == r.knob && x.observable == r.observable &&
             x.case_name == r.case_name;
    });
    if (ref == rows.end() || !ref->estimate) continue;
    r.reference = ref->estimate;
    if (r.reference_level)
      r.difference_error = 0.0;
    else if (r.error && ref->error)
      r.difference_error = std::hypot(*r.error, *ref->error);
  }
}

// A level read back from a study.csv, which prints 10 significant digits.
bool same_level(double a, double b) { return relatively_equal(a, b, 1e-9); }

// The rows of `csv` that belong to a knob, level, observable and case of the spec, with the
// level's value and reference flag as the spec gives them; a knob the spec does not have means
// the file is another study's.
std::vector<StudyRow> reusable_rows(const StudySpec& spec, const fs::path& csv) {
  std::vector<StudyRow> rows;
  try {
    rows = read_study_csv(csv);
  } catch (const InputError& e) {
    throw InputError(std::string("option --reuse: ") + e.what());
  }
  std::vector<StudyRow> out;
  std::size_t left_out = 0;
  for (auto& row : rows) {
    const auto knob = std::find_if(spec.knobs.begin(), spec.knobs.end(),
                                   [&](const StudyKnob& k) { return k.name == row.knob; });
    if (knob == spec.knobs.end())
      throw InputError("option --reuse: " + csv.string() + ": knob '" + row.knob + "' is not a knob of " +
                       spec.file.string());
    const auto level = std::find_if(knob->levels.begin(), knob->levels.end(),
                                    [&](double v) { return same_level(v, row.value); });
    const auto keys = row_keys(spec, knob->name);
    const bool wanted = std::any_of(keys.begin(), keys.end(), [&](const auto& k) {
      return k.first == row.observable && key_case(k.second) == row.case_name;
    });
    if (level == knob->levels.end() || !wanted) {
      ++left_out;
      continue;
    }
    row.value = *level;
    row.reference_level = row.value == knob->reference;
    out.push_back(row);
  }
  if (left_out > 0)
    std::cout << "--reuse: " << left_out << " row(s) of " << csv.string()
              << " belong to no level, observable or case of the spec and are left out" << std::endl;
  return out;
}

// A step that did not run to its end: its level runs again rather than pass the failure on.
bool failed_row(const StudyRow& r) {
  for (const char* failed : {"failed", "not run", "not finished"})
    if (r.status.rfind(failed, 0) == 0) return true;
  return false;
}

// The reused rows of a knob's level when they are all there and none of them failed; else none,
// and the level runs.
std::vector<StudyRow> reused_level(const StudySpec& spec, const std::vector<StudyRow>& reused,
                                   const std::string& knob, double value) {
  std::vector<StudyRow> out;
  for (const auto& [o, c] : row_keys(spec, knob)) {
    const auto r = std::find_if(reused.begin(), reused.end(), [&](const StudyRow& x) {
      return x.knob == knob && same_level(x.value, value) && x.observable == o && x.case_name == key_case(c);
    });
    if (r == reused.end() || failed_row(*r)) return {};
    out.push_back(*r);
  }
  return out;
}

}  // namespace

StudyOutcome run_study(const StudySpec& spec, const StudyRun& run) {
  StudyOutcome outcome;
  const auto reused = run.reuse.empty() ? std::vector<StudyRow>{} : reusable_rows(spec, run.reuse);
  // A setting runs unless every knob level that is this setting has all its rows in --reuse; the
  // base runs only when a knob level is the base, as no row is the base's alone.
  std::set<StudySetting> of_levels, needed;
  for (const auto& knob : spec.knobs)
    for (double value : knob.levels) {
      const auto setting = normalized(spec, {{knob.name, value}});
      of_levels.insert(setting);
      if (reused_level(spec, reused, knob.name, value).empty()) needed.insert(setting);
    }
  std::vector<StudySetting> settings;
  for (const auto& s : study_settings(spec)) {
    const auto n = normalized(spec, s);
    if (of_levels.count(n) && std::find(settings.begin(), settings.end(), n) == settings.end())
      settings.push_back(n);
  }
  std::map<StudySetting, fs::path> dem_owner;
  std::map<StudySetting, std::string> reused_dem;  // the DEM of a reused level, not in --out
  std::map<StudySetting, Level> levels;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const auto dem = dem_part(settings[i]);
    if (!needed.count(settings[i])) {
      std::cout << "[" << i + 1 << "/" << settings.size() << "] " << setting_name(settings[i])
                << ": rows reused from " << run.reuse.string() << std::endl;
      const fs::path dir = run.out / "levels" / setting_name(settings[i]);
      if (!dem_owner.count(dem) && dem_runs_finished(dir, spec.pipeline.cases))
        dem_owner[dem] = dir;
      else if (!dem_owner.count(dem))
        reused_dem.emplace(dem, setting_name(settings[i]));
      continue;
    }
    if (!dem_owner.count(dem) && reused_dem.count(dem))
      std::cout << "--reuse: " << setting_name(settings[i]) << " runs its own DEM, since that of "
                << reused_dem.at(dem) << " is not in " << run.out.string()
                << ": its differences from that level compare two DEM runs" << std::endl;
    levels[settings[i]] = run_level(spec, run, settings[i], dem_owner, levels, outcome);
    print_progress(i, settings.size(), levels[settings[i]]);
  }
  for (const auto& knob : spec.knobs)
    for (double value : knob.levels) {
      // A setting that ran gives all its knob levels' rows, so that they share one run.
      const auto setting = normalized(spec, {{knob.name, value}});
      const auto rows = levels.count(setting) ? level_rows(spec, knob, value, levels.at(setting))
                                              : reused_level(spec, reused, knob.name, value);
      outcome.rows.insert(outcome.rows.end(), rows.begin(), rows.end());
    }
  attach_references(outcome.rows);
  return outcome;
}

}  // namespace grainbridge::pipeline
