#include "coupling/pipeline/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string_view>
#include <thread>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "coupling/pipeline/child_process.hpp"
#include "coupling/report/analysis_json.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

std::string argument_text(double v) {
  std::ostringstream s;
  s << std::setprecision(8) << v;
  return s.str();
}

std::optional<json> read_json_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

namespace {

// A number, or the "value" of an {value, interval} object.
std::optional<double> number_at(const std::optional<json>& j, const char* key) {
  if (!j || !j->contains(key)) return std::nullopt;
  const auto& v = (*j)[key];
  if (v.is_number()) return v.get<double>();
  if (v.is_object() && v.contains("value") && v["value"].is_number()) return v["value"].get<double>();
  return std::nullopt;
}

std::string step_cost_line(const StepCost& cost) {
  return "wall_time " + argument_text(cost.wall_time) + " s, cpu_time " + argument_text(cost.cpu_time) +
         " s, peak_memory " + std::to_string(cost.peak_memory_bytes) + " bytes";
}

// The cost line of a done file ("wall_time T s, cpu_time C s, peak_memory M bytes"); zero for older files.
StepCost read_step_cost(const fs::path& done) {
  std::ifstream in(done);
  std::string command, line;
  std::getline(in, command);
  std::getline(in, line);
  StepCost cost;
  std::sscanf(line.c_str(), "wall_time %lf s, cpu_time %lf s, peak_memory %ld bytes", &cost.wall_time,
              &cost.cpu_time, &cost.peak_memory_bytes);
  return cost;
}

std::string file_text_or_empty(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What a step ran on, for a resume to tell a step it may keep from one it must run again: its
// arguments (not the program's path, which a build elsewhere changes, nor a --restart, nor
// --threads, which results do not depend on) and the contents of the small files it reads (a
// case's scene, the rheology), hashed (FNV-1a, 64 bit).
std::string inputs_fingerprint(const std::vector<std::string>& arguments,
                               const std::vector<fs::path>& inputs) {
  std::vector<std::string> kept;
  for (std::size_t k = 0; k < arguments.size(); ++k)
    if (arguments[k] == "--threads")
      ++k;
    else
      kept.push_back(arguments[k]);
  std::string text = command_line(kept);
  for (const auto& f : inputs) text += '\0' + file_text_or_empty(f);
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  return hex.str();
}

constexpr std::string_view inputs_prefix = "inputs ";

// The fingerprint a done file recorded; nothing for files written before they recorded one.
std::optional<std::string> recorded_fingerprint(const fs::path& done) {
  std::ifstream in(done);
  for (std::string line; std::getline(in, line);)
    if (line.starts_with(inputs_prefix)) return line.substr(inputs_prefix.size());
  return std::nullopt;
}

// A DEM run's summary.json: total steps over the steps of its last segment (1 unless restarted).
double restart_cost_factor(const std::optional<json>& summary) {
  const auto steps = number_at(summary, "steps"), segment = number_at(summary, "steps_this_run");
  return steps && segment && *segment > 0.0 && *steps > *segment ? *steps / *segment : 1.0;
}

class CaseRunner {
 public:
  // With run_missing false a step that has not succeeded before fails the case instead of running.
  CaseRunner(const SweepRun& run, CaseOutcome& outcome, std::vector<std::string>& commands,
             bool run_missing = true)
      : run_(run), outcome_(outcome), commands_(commands), run_missing_(run_missing) {
    fs::create_directories(outcome_.dir / "logs");
  }

  // Runs one step unless the case already failed (or, with resume, the step succeeded before: its
  // product exists and logs/NAME.done records the success; a failed step may leave a product).
  // A resumed step is kept only if it ran on the same arguments and `inputs` (their contents) and
  // no step of the case before it ran again: a predict made with an earlier calibration, or
  // fields of a DEM run since replaced, are not kept.
  // A failed step fails the case unless it is optional (a diagnosis).
  // A DEM step names its `checkpoint`: on resume, a run that did not finish (killed, out of time)
  // continues from its last checkpoint instead of starting over, and its cost is scaled from the
  // last segment to the whole run (the killed segments' times are lost with their process).
  bool step(const std::string& name, std::vector<std::string> args, const fs::path& product,
            bool optional = false, const fs::path& checkpoint = {},
            const std::vector<fs::path>& inputs = {}) {
    if (!outcome_.ok()) return false;
    const std::string fingerprint = inputs_fingerprint(args, inputs);
    args.insert(args.begin(), run_.executable.string());
    const fs::path done = outcome_.dir / "logs" / (name + ".done");
    const bool shared_dem = name == "run" && run_.reuse_dem;
    const bool succeeded_before = fs::exists(product) && fs::exists(done);
    // Gathering keeps a step only if its task ran it on what this spec gives: a spec or scene
    // changed since the tasks ran would otherwise be reported with results it never produced.
    const bool gathered = !run_missing_ && succeeded_before && same_inputs(done, fingerprint);
    if (gathered || (succeeded_before && (shared_dem || (run_.resume && still_valid(done, fingerprint))))) {
      commands_.push_back(command_line(args));
      outcome_.step_costs[name] = read_step_cost(done);
      return true;
    }
    ran_ = true;
    const bool restart = run_.resume && run_missing_ && !checkpoint.empty() && fs::exists(checkpoint);
    if (restart) args.insert(args.end(), {"--restart", checkpoint.string()});
    commands_.push_back(command_line(args));
    if (!run_missing_) {
      outcome_.status = "not finished at " + name + ": " +
                        (succeeded_before ? done.string() +
                                                " records other inputs than this spec gives (the spec or "
                                                "scene changed since its task ran)"
                                          : "no " + done.string() + " (its task failed or has not run)");
      return false;
    }
    fs::remove(done);
    const auto result =
        run_step(args, outcome_.dir / "logs" / (name + ".log"), restart ? LogMode::append : LogMode::fresh);
    if (result.exit_code == 0 && fs::exists(product)) {
      const double factor = restart ? restart_cost_factor(read_json_file(product)) : 1.0;
      outcome_.step_costs[name] = {factor * result.wall_time, factor * result.cpu_time,
                                   result.peak_memory_bytes};
      write_text_atomically(
          done, command_line(args) + "\n" + step_cost_line(outcome_.step_costs[name]) + "\n" +
                    (factor != 1.0
                         ? "restarted: cost scaled by " + argument_text(factor) + " from the last segment\n"
                         : "") +
                    std::string(inputs_prefix) + fingerprint + "\n");
      return true;
    }
    if (optional) return false;
    outcome_.status = "failed at " + name + " (exit " + std::to_string(result.exit_code) +
                      "): " + (result.exit_code == 0 ? product.string() + " not written" : result.last_error);
    return false;
  }

 private:
  // Done files from before fingerprints were recorded are kept as they were.
  static bool same_inputs(const fs::path& done, const std::string& fingerprint) {
    const auto recorded = recorded_fingerprint(done);
    return !recorded || *recorded == fingerprint;
  }
  bool still_valid(const fs::path& done, const std::string& fingerprint) const {
    return !ran_ && same_inputs(done, fingerprint);
  }

  const SweepRun& run_;
  CaseOutcome& outcome_;
  std::vector<std::string>& commands_;
  bool run_missing_;
  bool ran_ = false;  // a step of this case ran in this sweep: the later ones run too
};

void run_dem_and_analysis(const SweepSpec& spec, const SweepRun& run, CaseOutcome& c,
                          std::vector<std::string>& commands) {
  fs::create_directories(c.dir);
  const std::string scene_text = derived_scene(spec.base_scene, c.spec, spec.duration);
  const bool same_scene = file_text_or_empty(c.dir / "scene.toml") == scene_text;
  // Gathering runs nothing, so the scene beside a case's run stays the one it ran.
  if (run.gather && !same_scene && fs::exists(c.dir / "scene.toml")) {
    c.status = "not finished at run: " + (c.dir / "scene.toml").string() +
               " is not the scene this spec derives (the spec or base scene changed since its task ran)";
    return;
  }
  write_text_atomically(c.dir / "scene.toml", scene_text);
  CaseRunner runner(run, c, commands, !run.gather);
  std::vector<std::string> run_args{"run", (c.dir / "scene.toml").string(), "--out",
                                    (c.dir / "run").string()};
  if (spec.threads > 0) run_args.insert(run_args.end(), {"--threads", std::to_string(spec.threads)});
  if (spec.steps) run_args.insert(run_args.end(), {"--steps", std::to_string(*spec.steps)});
  // Only a run that was killed (no summary.json: one that stopped on an error wrote one) of the same
  // scene continues from its checkpoint; a fixed-step run (--steps counts from a restart) starts over.
  const bool killed = same_scene && !spec.steps && !fs::exists(c.dir / "run" / "summary.json");
  runner.step("run", run_args, c.dir / "run" / "summary.json", false,
              killed ? c.dir / "run" / "checkpoint.h5" : fs::path(), {c.dir / "scene.toml"});
  // All the fields the data supports: calibration and analysis read different ones.
  std::vector<std::string> cg{"coarse-grain",  (c.dir / "run" / "snapshots.h5").string(),
                              "--out",         (c.dir / "fields.h5").string(),
                              "--coordinates", "xy"};
  if (c.spec.surface_tension > 0.0) {
    cg.insert(cg.end(), {"--surface-tension", argument_text(c.spec.surface_tension)});
    // The fields record theta_C with F0; calibrate takes it from them, so both use one scale.
    const double contact_angle_deg = drum_state(spec.base_scene, c.spec).contact_angle_deg;
    if (contact_angle_deg > 0.0)
      cg.insert(cg.end(), {"--contact-angle-deg", argument_text(contact_angle_deg)});
  }
  cg.insert(cg.end(), spec.coarse_grain_options.begin(), spec.coarse_grain_options.end());
  const auto from = std::find(cg.begin(), cg.end(), "--from");
  const std::string steady_from =
      from != cg.end() && from + 1 != cg.end()
          ? *(from + 1)
          : argument_text(steady_window(spec.base_scene, spec.steps, spec.duration).from);
  if (from == cg.end()) cg.insert(cg.end(), {"--from", steady_from});
  // The run's done file differs for every DEM run, so fields of a run since replaced are not kept
  // even where the run is another's (a study's levels and blocks share one) and so was not run here.
  runner.step("coarse-grain", cg, c.dir / "fields.h5", false, {}, {c.dir / "logs" / "run.done"});
  std::vector<std::string> analyze{"analyze",
                                   (c.dir / "fields.h5").string(),
                                   "--out",
                                   (c.dir / "analysis.json").string(),
                                   "--rpm",
                                   argument_text(c.spec.omega_rpm),
                                   "--surface-tension",
                                   argument_text(c.spec.surface_tension),
                                   "--drum-radius",
                                   argument_text(drum_description(spec.base_scene).radius)};
  // The per-frame angles and the flow mode from the same steady frames; clusters for wet cases only
  // (dry ones have no bridge-force threshold).
  analyze.insert(analyze.end(), {"--frames", (c.dir / "run" / "snapshots.h5").string(), "--from", steady_from,
                                 c.spec.surface_tension > 0.0 ? "--clusters-optional" : "--no-clusters"});
  // ... and over the fields' window: [coarse_grain] to had ended the fields only.
  if (const auto to = std::find(cg.begin(), cg.end(), "--to"); to != cg.end() && to + 1 != cg.end())
    analyze.insert(analyze.end(), {"--to", *(to + 1)});
  analyze.insert(analyze.end(), spec.analyze_options.begin(), spec.analyze_options.end());
  runner.step("analyze", analyze, c.dir / "analysis.json");
  const auto summary = read_json_file(c.dir / "run" / "summary.json");
  if (const auto wall = number_at(summary, "wall_time"))
    c.dem_wall_time = *wall * restart_cost_factor(summary);
  if (!c.ok()) return;
  try {
    const auto analysis = coupling::report::read_run_record(c.dir / "analysis.json");
    // The flat-surface layer model takes the slope of the surface's central third; the paper's
    // dynamic angle (the steepest local slope) is reported beside it.
    c.theta_deg_dem = analysis.surface_slope_deg;
    c.repose_angle_deg_dem = analysis.theta_deg;
    c.h_max_dem = analysis.h_max;
    c.alpha = analysis.alpha;
    c.alpha_interval = analysis.alpha_interval;
    c.flow_mode = analysis.flow_mode;
  } catch (const InputError& e) {
    c.status = std::string("failed at analyze: ") + e.what();
  }
  if (c.ok() && !c.analysed()) c.status = "failed at analyze: analysis.json lacks surface_slope_deg";
}

// The base scene's drum as calibrate and predict take it: the rheology file's [drum] is written
// from these, and predict replaces a given file's (another drum's) with them.
std::vector<std::string> drum_arguments(const SweepSpec& spec) {
  const auto drum = drum_description(spec.base_scene);
  return {"--drum-radius",           argument_text(drum.radius), "--drum-depth",
          argument_text(drum.depth), "--fill-fraction",          argument_text(drum.fill_fraction)};
}

// A case's own drum for predict, which otherwise takes the rheology file's [drum]: a given file
// describes another drum (jop_glass_beads.toml the paper's, R = 0.097 m) and other grains. A
// calibrated file keeps its grains: the fields measured them, and kappa_c, the slope deficit and
// the theta line were fitted with them.
std::vector<std::string> predict_drum_arguments(const SweepSpec& spec, const SweepOutcome& out,
                                                const SweepCase& c) {
  auto args = drum_arguments(spec);
  if (out.rheology_source == "calibrated") return args;
  const auto state = drum_state(spec.base_scene, c);
  args.insert(args.end(),
              {"--particle-diameter", argument_text(2.0 * state.particle_radius), "--density",
               argument_text(state.density), "--contact-angle-deg", argument_text(state.contact_angle_deg)});
  return args;
}

bool has_dry_train_case(const std::vector<const CaseOutcome*>& train) {
  return std::any_of(train.begin(), train.end(),
                     [](const CaseOutcome* c) { return c->spec.surface_tension == 0.0; });
}

void calibrate_on_train_cases(const SweepSpec& spec, const SweepRun& run, SweepOutcome& out) {
  std::vector<const CaseOutcome*> train;
  for (const auto& c : out.cases)
    if (c.spec.role == "train" && c.ok()) train.push_back(&c);
  // calibrate takes an h_max > 0 of every case: one without a flowing layer in its window
  // failed the whole calibration with "--h-max: expected a number > 0, got 0", naming no case.
  std::string without_layer;
  for (const auto* c : train)
    if (!(*c->h_max_dem > 0.0))
      without_layer += (without_layer.empty() ? "" : ", ") + c->spec.name() + " (" +
                       (c->dir / "analysis.json").string() + ")";
  const bool calibratable =
      !train.empty() && (has_dry_train_case(train) || spec.rheology) && without_layer.empty();
  if (calibratable) {
    std::vector<std::string> args{run.executable.string(), "calibrate"};
    std::vector<std::string> gamma{"--surface-tension"}, rpm{"--rpm"}, theta{"--theta-deg"}, h_max{"--h-max"};
    for (const auto* c : train) {
      args.push_back((c->dir / "fields.h5").string());
      gamma.push_back(argument_text(c->spec.surface_tension));
      rpm.push_back(argument_text(c->spec.omega_rpm));
      theta.push_back(argument_text(*c->theta_deg_dem));
      h_max.push_back(argument_text(*c->h_max_dem));
    }
    for (const auto* list : {&gamma, &rpm, &theta, &h_max})
      args.insert(args.end(), list->begin(), list->end());
    const auto drum = drum_arguments(spec);
    args.insert(args.end(), drum.begin(), drum.end());
    args.insert(
        args.end(),
        {"--lifter-diameter", argument_text(drum_description(spec.base_scene).lifter_diameter), "--out",
         (run.out / "rheology.toml").string(), "--json", (run.out / "calibration.json").string()});
    if (spec.rheology) args.insert(args.end(), {"--mu-from", spec.rheology->string()});
    args.insert(args.end(), spec.calibrate_options.begin(), spec.calibrate_options.end());
    out.commands.push_back(command_line(args));
    fs::create_directories(run.out / "logs");
    const auto result = run_step(args, run.out / "logs" / "calibrate.log");
    out.calibration_cost = {result.wall_time, result.cpu_time, result.peak_memory_bytes};
    if (result.exit_code == 0 && fs::exists(run.out / "rheology.toml")) {
      out.rheology = run.out / "rheology.toml";
      out.rheology_source = "calibrated";
      out.calibration = read_json_file(run.out / "calibration.json").value_or(json::object());
      return;
    }
    out.calibration_status = "failed (exit " + std::to_string(result.exit_code) + "): " + result.last_error;
  } else if (!without_layer.empty()) {
    out.calibration_status = "not run: the train case(s) " + without_layer +
                             " have h_max = 0, no flowing layer in the analysed window (calibrate needs "
                             "h_max > 0 of each; a longer run, or test_rpm / test_surface_tension for them)";
  } else {
    out.calibration_status =
        train.empty() ? "no successful train case" : "no dry train case and no rheology file to hold mu(I)";
  }
  out.rheology = spec.rheology.value_or(fs::path());
  out.rheology_source = spec.rheology ? "given" : "none";
}

struct PredictionRead {
  std::optional<double> h_max, wall_time, theta_deg;
  std::optional<bool> converged;
  std::string error;
};

PredictionRead read_prediction(const fs::path& file) {
  const auto j = read_json_file(file);
  PredictionRead out{number_at(j, "h_max"), number_at(j, "wall_time"), number_at(j, "theta_deg"),
                     std::nullopt, ""};
  if (j && j->contains("converged") && (*j)["converged"].is_boolean())
    out.converged = (*j)["converged"].get<bool>();
  if (j && j->contains("error") && (*j)["error"].is_string()) out.error = (*j)["error"].get<std::string>();
  return out;
}

// predict with the DEM's theta (a diagnosis of the rheology and layer model alone, optional), then
// with theta from the rheology file's line: the prediction; a case the model cannot solve fails at
// predict with the model's one-line reason.
void predict_case(const SweepRun& run, const SweepOutcome& out, CaseOutcome& c, const SweepSpec& spec,
                  std::vector<std::string>& commands) {
  if (!c.ok()) return;
  if (out.rheology.empty()) {
    c.status = "not predicted: no rheology (" + out.calibration_status + ")";
    return;
  }
  CaseRunner runner(run, c, commands);
  const auto drum = predict_drum_arguments(spec, out, c.spec);
  const auto predict = [&](const std::string& name, const fs::path& dir, std::optional<double> theta,
                           bool optional) {
    std::vector<std::string> args{"predict",
                                  "--rheology",
                                  out.rheology.string(),
                                  "--rpm",
                                  argument_text(c.spec.omega_rpm),
                                  "--surface-tension",
                                  argument_text(c.spec.surface_tension),
                                  "--out",
                                  dir.string()};
    if (theta) args.insert(args.end(), {"--theta-deg", argument_text(*theta)});
    args.insert(args.end(), drum.begin(), drum.end());
    args.insert(args.end(), spec.predict_options.begin(), spec.predict_options.end());
    runner.step(name, args, dir / "prediction.json", optional, {}, {out.rheology});
    return read_prediction(dir / "prediction.json");
  };
  c.h_max_continuum_dem_theta =
      predict("predict-dem-theta", c.dir / "predict_dem_theta", c.theta_deg_dem, true).h_max;
  const auto line = predict("predict", c.dir / "predict", std::nullopt, false);
  c.theta_deg_predicted = line.theta_deg;
  c.h_max_continuum = line.h_max;
  c.continuum_wall_time = line.wall_time;
  c.converged = line.converged;
  c.prediction_error = line.error;
}

}  // namespace

SteadyWindow steady_window(const fs::path& base_scene, std::optional<long> steps,
                           std::optional<double> duration) {
  const auto scene = dem::parse_scene(base_scene);
  const double settle = scene.time.settle;
  double end = settle + duration.value_or(scene.time.duration);
  if (steps) {
    end = std::min(end, static_cast<double>(*steps) * scene.time_step());
    if (!(end > settle))
      throw InputError(
          "--steps " + std::to_string(*steps) + ": the runs would end at t = " + argument_text(end) +
          " s, before " + base_scene.string() +
          "'s drum starts turning at [time] settle = " + argument_text(settle) + " s: nothing to analyse");
  }
  return {settle + 0.5 * (end - settle), end};
}

namespace {
std::optional<double> relative_error(const std::optional<double>& model, const std::optional<double>& dem) {
  if (!dem || !model || !(*dem > 0.0)) return std::nullopt;
  return (*model - *dem) / *dem;
}
}  // namespace

std::optional<double> CaseOutcome::h_max_rel_error() const {
  return relative_error(h_max_continuum, h_max_dem);
}

std::optional<double> CaseOutcome::h_max_rel_error_dem_theta() const {
  return relative_error(h_max_continuum_dem_theta, h_max_dem);
}

namespace {

// Every case's DEM and analysis, `run.jobs` cases at a time (each step is a child process, so a
// job only waits); the commands are listed in case order whatever finishes first.
void run_cases(const SweepSpec& spec, const SweepRun& run, SweepOutcome& out) {
  std::vector<std::vector<std::string>> commands(out.cases.size());
  std::vector<std::exception_ptr> errors(out.cases.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k = next++; k < out.cases.size(); k = next++) {
      try {
        run_dem_and_analysis(spec, run, out.cases[k], commands[k]);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const auto workers = static_cast<std::size_t>(std::clamp(run.jobs, 1, static_cast<int>(out.cases.size())));
  {
    std::vector<std::jthread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
  }
  for (std::size_t k = 0; k < out.cases.size(); ++k) {
    if (errors[k]) std::rethrow_exception(errors[k]);
    out.commands.insert(out.commands.end(), commands[k].begin(), commands[k].end());
  }
}

}  // namespace

SweepOutcome run_sweep(const SweepSpec& spec, const SweepRun& run) {
  if (spec.cases.empty()) throw InputError("sweep '" + spec.name + "': no cases");
  // Before any case runs: --steps that end while the bed settles.
  steady_window(spec.base_scene, spec.steps, spec.duration);
  SweepOutcome out;
  for (const auto& s : spec.cases) {
    CaseOutcome c;
    c.spec = s;
    c.dir = run.out / "cases" / s.name();
    const auto state = drum_state(spec.base_scene, s);
    c.numbers = grainbridge::dimensionless_numbers(state);
    out.cases.push_back(c);
  }
  if (!run.only_case.empty()) {
    std::erase_if(out.cases, [&](const CaseOutcome& c) { return c.spec.name() != run.only_case; });
    if (out.cases.empty()) {
      std::string names;
      for (const auto& s : spec.cases) names += (names.empty() ? "" : ", ") + s.name();
      throw InputError("option --only-case: '" + run.only_case + "' is not a case of sweep '" + spec.name +
                       "'; its cases: " + names);
    }
  }
  run_cases(spec, run, out);
  if (run.analysis_only || !run.only_case.empty()) return out;
  calibrate_on_train_cases(spec, run, out);
  for (auto& c : out.cases) predict_case(run, out, c, spec, out.commands);
  return out;
}

}  // namespace grainbridge::pipeline
