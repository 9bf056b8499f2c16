// `grainbridge analyze INPUT --out analysis.json`: the paper's drum measurements on coarse-grained
// fields (free surface, angle of repose, interface, flow depth) and, given particle frames with
// contacts, its clusters and their power law.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/drum_analysis.hpp"
#include "analysis/flow_mode.hpp"
#include "analysis/plane_fields.hpp"
#include "app/commands.hpp"
#include "app/shear_frame_option.hpp"
#include "coarse_grain/fields/derived_fields.hpp"
#include "coarse_grain/readers/read_frames.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/input_path.hpp"
#include "common/output_path.hpp"
#include "common/scales.hpp"
#include "coupling/command_line/option_checks.hpp"
#include "coupling/report/analysis_json.hpp"
#include "dem/io/recorded_scene.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::cli {

namespace fs = std::filesystem;
namespace report = coupling::report;

namespace {

struct AnalyzeOptions {
  fs::path input, out;
  std::vector<fs::path> frames;
  bool clusters_optional =
      false;  // frames taken from the input itself, or --clusters-optional: a reason, not an error
  bool no_clusters = false;  // the frames give the per-frame angles only
  std::string format = "auto";
  std::optional<double> time_from, time_to, time_step;
  std::optional<double> omega_rpm, surface_tension, density, drum_radius, mean_diameter;
  double width_d = 0.58;         // Gaussian width of the paper's 2 d bins (docs/analysis.md)
  double velocity_cell_d = 2.0;  // the paper's 2 d mesh for the local mean velocity
  double contact_angle_deg = 0.0;
  analysis::DrumAnalysisOptions analysis;
  analysis::ClusterOptions clusters;
  analysis::PowerLawOptions power_law;
  analysis::FlowModeOptions flow_mode;
};

// What a run's scene tells about the drum, for the options not given. `liquid` false leaves the
// surface tension and contact angle to the options (frames of two liquids: a bed wetted by a restart).
void fill_from_scene(AnalyzeOptions& o, const dem::Scene& scene, bool liquid = true) {
  const auto set = [](std::optional<double>& target, double value) {
    if (!target) target = value;
  };
  if (scene.drum) set(o.omega_rpm, scene.drum->speed_rpm), set(o.drum_radius, scene.drum->walls.radius);
  set(o.density, scene.material.density);
  set(o.mean_diameter, scene.mean_diameter());
  if (!liquid) return;
  set(o.surface_tension, scene.liquid ? scene.liquid->properties.surface_tension : 0.0);  // no [liquid]: dry
  if (scene.liquid) o.contact_angle_deg = scene.liquid->contact_angle_deg;
}

// A snapshots.h5 given itself: the scene it records, as a run directory's resolved.toml; one this
// version cannot read leaves everything to the options.
void fill_from_recorded_scene(AnalyzeOptions& o) {
  try {
    if (const auto run = dem::recorded_run(o.input)) fill_from_scene(o, run->scene, run->liquid.has_value());
  } catch (const InputError&) {
  }
}

// A run directory: its fields file, its snapshots for clusters and its scene for the drum state.
void resolve_run_directory(AnalyzeOptions& o) {
  const fs::path dir = o.input;
  for (const char* name : {"fields.h5", "FIELDS.h5"})
    if (fs::exists(dir / name)) o.input = dir / name;
  if (o.input == dir && fs::exists(dir / "snapshots.h5")) o.input = dir / "snapshots.h5";
  if (o.input == dir)
    throw InputError(dir.string() + ": expected fields.h5 or snapshots.h5 in the run directory");
  if (o.frames.empty() && fs::exists(dir / "snapshots.h5"))
    o.frames.push_back(dir / "snapshots.h5"), o.clusters_optional = true;
  if (fs::exists(dir / "resolved.toml")) fill_from_scene(o, dem::parse_scene(dir / "resolved.toml"));
}

double drum_radius(const AnalyzeOptions& o, double mean_diameter) {
  return o.drum_radius.value_or(48.0 * mean_diameter);  // the paper's drum (96 r_p) when not given
}

std::optional<grainbridge::DrumState> drum_state(const AnalyzeOptions& o, double mean_diameter) {
  if (!o.omega_rpm || !o.surface_tension) return std::nullopt;
  grainbridge::DrumState s;
  s.omega_rpm = *o.omega_rpm;
  s.surface_tension = *o.surface_tension;
  s.particle_radius = 0.5 * mean_diameter;
  s.drum_radius = drum_radius(o, mean_diameter);
  s.density = o.density.value_or(s.density);
  s.contact_angle_deg = o.contact_angle_deg;
  return s;
}

coarse_grain::ReadOptions read_options(const AnalyzeOptions& o) {
  coarse_grain::ReadOptions r;
  r.format = coarse_grain::parse_dump_format(o.format);
  r.density = o.density;
  if (o.time_from) r.time_from = *o.time_from;
  if (o.time_to) r.time_to = *o.time_to;
  r.time_step = o.time_step;
  return r;
}

nlohmann::json power_law_json(const analysis::PowerLawFit& p, double confidence) {
  return {{"alpha_error", p.alpha_error},
          {"confidence", confidence},
          {"n_min", p.n_min},
          {"n_max", p.n_max},
          {"tail_count", p.tail_count},
          {"sample_count", p.sample_count},
          {"ks_distance", p.ks_distance},
          {"method", "discrete MLE, N_min by KS distance (Clauset, Shalizi, Newman 2009)"}};
}

struct FrameAngles {
  std::vector<double> time, repose_angle, surface_slope, straight_slope;
  int skipped = 0;  // frames whose surface was too short or broken for a slope
};

// What the frames give before the clusters, each frame on its own: its angles, and its share of the
// clusters' cell mean velocity when they are to be found.
struct FrameResults {
  FrameAngles angles;
  std::optional<analysis::CellMeanVelocity> mean_velocity;
};

using FrameVisit = std::function<void(const Frame&)>;

// The angles of each frame's own free surface, each frame coarse-grained alone.
FrameVisit frame_angles(const AnalyzeOptions& o, const coarse_grain::FrameSummary& summary,
                        FrameAngles& angles) {
  const auto visit = [&](double time, const coarse_grain::Grid& grid,
                         std::span<const double> solid_fraction) {
    try {
      const auto surface = analysis::extract_free_surface(grid, solid_fraction, o.analysis.surface);
      const auto r = analysis::measure_repose_angle(surface.points, *o.mean_diameter, o.analysis.repose);
      angles.time.push_back(time);
      angles.repose_angle.push_back(r.repose_angle_deg);
      angles.surface_slope.push_back(r.surface_slope_deg);
      angles.straight_slope.push_back(r.straight_slope_deg);
    } catch (const InputError&) {
      ++angles.skipped;
    }
  };
  return analysis::frame_solid_fraction(summary, read_options(o), o.width_d, visit);
}

// The visits that fill `results` from the frames; the mean velocity's cells cover `grid`.
std::vector<FrameVisit> frame_visits(const AnalyzeOptions& o, const coarse_grain::FrameSummary& summary,
                                     const coarse_grain::Grid& grid, FrameResults& results) {
  std::vector<FrameVisit> visits{frame_angles(o, summary, results.angles)};
  if (o.no_clusters || !o.surface_tension) return visits;
  results.mean_velocity.emplace(analysis::mean_velocity_grid(grid, o.velocity_cell_d * *o.mean_diameter));
  visits.push_back([&mean = *results.mean_velocity](const Frame& f) { mean.accumulate(f); });
  return visits;
}

// Clusters from the frames. Frames the user named must give them; frames taken implicitly (the
// particle input itself) may not (no contacts, too few frames), and then the reason is recorded.
void add_clusters(nlohmann::json& out, nlohmann::json& parameters, AnalyzeOptions& o,
                  const FrameResults& frames, const analysis::DrumFieldAnalysis& fields) {
  if (!o.surface_tension) {
    if (o.clusters_optional)
      return void(out["clusters_skipped"] = "no surface tension (--surface-tension) known");
    throw InputError("--surface-tension: expected gamma (N/m) for the cluster force threshold");
  }
  o.clusters.surface_tension = *o.surface_tension;
  o.clusters.particle_radius = 0.5 * *o.mean_diameter;
  const auto reading = read_options(o);
  // A pass of its own: each frame's clusters need the mean velocity over all the frames.
  const auto replay = [&](const std::function<void(const Frame&)>& visit) {
    coarse_grain::for_each_frame(o.frames, reading, visit);
  };
  std::optional<analysis::ClusterStatistics> stats;
  try {
    stats = analysis::analyse_clusters(replay, *frames.mean_velocity, fields, o.clusters, o.power_law);
  } catch (const InputError& e) {
    if (!o.clusters_optional) throw;
    return void(out["clusters_skipped"] = e.what());
  }
  out["clusters"] = report::clusters_json(*stats, *o.mean_diameter);
  out["alpha"] = nullptr;
  if (const auto& p = stats->power_law) {
    out["alpha"] = p->alpha;
    out["alpha_interval"] = {p->alpha_lo, p->alpha_hi};
    out["power_law"] = power_law_json(*p, o.power_law.confidence);
  }
  parameters.update({{"force_factor", o.clusters.force_factor},
                     {"max_angle_deg", o.clusters.max_angle_deg},
                     {"min_points", o.clusters.min_points},
                     {"min_frames", o.clusters.min_frames},
                     {"velocity_cell_d", o.velocity_cell_d},
                     {"min_tail", o.power_law.min_tail}});
}

// One pass over the frames of `inputs` for all the visits.
void visit_frames(const std::vector<fs::path>& inputs, const coarse_grain::ReadOptions& read,
                  const std::vector<FrameVisit>& visits) {
  coarse_grain::for_each_frame(inputs, read, [&](const Frame& f) {
    for (const auto& visit : visits) visit(f);
  });
}

// The particle input's mean fields on the grid the summary fixed, in one pass over its frames that
// also does the frames' own work when they are the input.
analysis::PlaneFields coarse_grain_input(const AnalyzeOptions& o, const coarse_grain::FrameSummary& summary,
                                         bool with_frame_work, FrameResults& frame_results) {
  const auto reading = read_options(o);
  analysis::PlaneFieldsGrainer grainer(summary, reading, o.surface_tension, o.width_d, o.analysis.shear_frame,
                                       o.input);
  auto visits =
      with_frame_work ? frame_visits(o, summary, grainer.grid(), frame_results) : std::vector<FrameVisit>{};
  visits.push_back([&](const Frame& f) { grainer.add(f); });
  visit_frames({o.input}, reading, visits);
  return grainer.finish();
}

nlohmann::json series_json(const analysis::AngleSeriesStatistics& s) {
  return {{"mean", s.mean_deg},
          {"standard_deviation", s.standard_deviation_deg},
          {"p05", s.p05_deg},
          {"p95", s.p95_deg},
          {"spread", s.spread_deg()},
          {"period", report::optional_json(s.period)},
          {"rising_share", s.rising_share},
          {"rise_rate", s.rise_rate},
          {"fall_rate", s.fall_rate}};
}

// The per-frame angles, their statistics, and the series the flow mode reads (nullopt: too few).
std::optional<analysis::AngleSeriesStatistics> add_frame_angles(nlohmann::json& out,
                                                                const FrameAngles& angles) {
  out["frame_angles"] = {{"time", angles.time},
                         {"repose_angle_deg", angles.repose_angle},
                         {"surface_slope_deg", angles.surface_slope},
                         {"straight_slope_deg", angles.straight_slope},
                         {"frames_skipped", angles.skipped}};
  if (angles.time.size() < 2) return std::nullopt;
  auto& stats = out["frame_angles"]["statistics"];
  stats["repose_angle_deg"] = series_json(analysis::summarise_angle_series(angles.time, angles.repose_angle));
  stats["straight_slope_deg"] =
      series_json(analysis::summarise_angle_series(angles.time, angles.straight_slope));
  const auto slope = analysis::summarise_angle_series(angles.time, angles.surface_slope);
  stats["surface_slope_deg"] = series_json(slope);
  return slope;
}

nlohmann::json flow_mode_json(const AnalyzeOptions& o, const analysis::PlaneFields& fields,
                              const analysis::DrumFieldAnalysis& a,
                              std::optional<analysis::AngleSeriesStatistics> slope_series) {
  const double omega = o.analysis.interface.omega, d = *o.mean_diameter;
  analysis::FlowModeInputs in;
  in.rotational_froude = omega * omega * drum_radius(o, d) / grainbridge::standard_gravity;
  in.slope_series = slope_series;
  try {
    in.shape = analysis::surface_shape(a.surface.points, a.repose);
  } catch (const InputError&) {
    in.shape.reset();  // a surface too short for the bands: the mode is decided without its shape
  }
  const double below_layer = std::max(a.depth.h_max, 2.0 * d) + 2.0 * d;
  in.solid_body_ratio =
      analysis::solid_body_ratio(fields.grid, fields.solid_fraction, fields.velocity, a.surface.points,
                                 a.surface.bed_solid_fraction, below_layer, omega);
  const auto mode = analysis::classify_flow_mode(in, o.flow_mode);
  std::optional<double> spread, rising, period, toe, head;
  if (const auto& series = in.slope_series)
    spread = series->spread_deg(), rising = series->rising_share, period = series->period;
  if (in.shape) toe = in.shape->toe_slope_deg, head = in.shape->head_slope_deg;
  using report::optional_json;
  return {{"mode", mode.mode},
          {"reason", mode.reason},
          {"rotational_froude", in.rotational_froude},
          {"solid_body_ratio", optional_json(in.solid_body_ratio)},
          {"slope_spread_deg", optional_json(spread)},
          {"rising_share", optional_json(rising)},
          {"avalanche_period", optional_json(period)},
          {"toe_slope_deg", optional_json(toe)},
          {"head_slope_deg", optional_json(head)}};
}

// h_max with the interface threshold halved and doubled (docs/analysis.md).
nlohmann::json interface_sensitivity(const analysis::PlaneFields& fields,
                                     const analysis::DrumFieldAnalysis& a,
                                     const analysis::DrumAnalysisOptions& options) {
  const auto row = [&](double factor, const analysis::FlowRegions& regions,
                       const analysis::FlowDepth& depth) {
    return nlohmann::json{{"critical_factor", factor},
                          {"h_max", depth.h_max},
                          {"h_max_d", depth.h_max / a.mean_diameter},
                          {"interface_points", regions.interface.size()}};
  };
  const double factor = options.interface.critical_factor;
  nlohmann::json rows = nlohmann::json::array();
  for (const double scale : {0.5, 1.0, 2.0}) {
    if (scale == 1.0) {
      rows.push_back(row(factor, a.regions, a.depth));  // the analysis' own layer
      continue;
    }
    const auto layer = analysis::find_flow_layer(fields.grid, fields.shear_strain_rate, fields.velocity, a,
                                                 options, scale * factor);
    rows.push_back(row(scale * factor, layer.regions, layer.depth));
  }
  return rows;
}

nlohmann::json analyze(AnalyzeOptions o) {
  if (std::error_code ec; fs::is_directory(o.input, ec))
    resolve_run_directory(o);
  else
    fill_from_recorded_scene(o);
  check_input_file(o.input, "a fields file, snapshots.h5, a dump or a run directory");
  if (!o.out.empty()) {
    std::vector<NamedPath> read_paths{{o.input, "the input"}};
    for (const auto& f : o.frames) read_paths.push_back({f, "the --frames input"});
    check_writes_apart(o.out, "--out", read_paths);
  }
  const auto reading = read_options(o);
  analysis::PlaneFields fields;
  std::optional<coarse_grain::FrameSummary> summary;
  if (analysis::is_fields_file(o.input)) {
    fields = analysis::read_plane_fields(o.input, o.analysis.shear_frame);
  } else {  // particle frames: coarse-grain them here, and find their clusters
    summary = analysis::summarise_frames({o.input}, reading);
    if (o.frames.empty()) o.frames.push_back(o.input), o.clusters_optional = true;
  }
  if (!o.mean_diameter) o.mean_diameter = summary ? summary->mean_diameter() : fields.mean_diameter;
  if (o.surface_tension)  // Bo, We and C_E would be another liquid's
    coarse_grain::check_recorded_surface_tension(o.input.string(), fields.surface_tension, *o.surface_tension,
                                                 "--surface-tension");
  if (!o.surface_tension) o.surface_tension = fields.surface_tension;
  if (!o.mean_diameter)
    throw InputError("--mean-diameter: expected the mean particle diameter (m); the fields file has none");
  if (!o.omega_rpm)
    throw InputError("--rpm: expected the drum rotation rate (rpm), needed for eps_crit = 10 omega");
  o.analysis.interface.omega = grainbridge::rpm_to_rad_per_s(*o.omega_rpm);
  FrameResults frame_results;
  const bool frames_are_input = summary && o.frames == std::vector{o.input};
  if (summary) fields = coarse_grain_input(o, *summary, frames_are_input, frame_results);

  const auto result =
      analysis::analyse_drum_fields(fields.grid, fields.solid_fraction, fields.shear_strain_rate,
                                    fields.velocity, *o.mean_diameter, o.analysis);
  auto out = report::fields_analysis_json(result);
  out["interface_sensitivity"] = interface_sensitivity(fields, result, o.analysis);
  out["input"] = o.input.string();
  out["omega_rpm"] = *o.omega_rpm;
  if (o.surface_tension) out["surface_tension"] = *o.surface_tension;
  auto parameters = report::parameters_json(o.analysis);
  if (const auto state = drum_state(o, *o.mean_diameter)) {
    out.update(report::numbers_json(grainbridge::dimensionless_numbers(*state), grainbridge::paper_lambda));
    out["drum"] = report::drum_state_json(*state);
  }
  std::optional<analysis::AngleSeriesStatistics> slope_series;
  if (!o.frames.empty()) {
    if (!frames_are_input)
      visit_frames(
          o.frames, reading,
          frame_visits(o, analysis::summarise_frames(o.frames, reading), fields.grid, frame_results));
    slope_series = add_frame_angles(out, frame_results.angles);
    if (!o.no_clusters) add_clusters(out, parameters, o, frame_results, result);
  }
  out["flow_mode"] = flow_mode_json(o, fields, result, slope_series);
  parameters.update({{"straight_tolerance_deg", o.analysis.repose.straight_tolerance_deg},
                     {"slumping_spread_deg", o.flow_mode.slumping_spread_deg},
                     {"slumping_rising_share", o.flow_mode.slumping_rising_share},
                     {"cascading_curvature_deg", o.flow_mode.cascading_curvature_deg}});
  out["parameters"] = parameters;
  return out;
}

void add_analysis_options(CLI::App* sub, AnalyzeOptions& o) {
  auto& a = o.analysis;
  sub->add_option("--level-fraction", a.surface.level_fraction,
                  "free surface at this share of the bed solid fraction")
      ->capture_default_str()
      ->check(number_in(Bounds::closed(0.05, 0.95)));
  sub->add_option("--bed-percentile", a.surface.bed_percentile,
                  "bed solid fraction = this percentile of filled cells")
      ->capture_default_str()
      ->check(number_in(Bounds::closed(0.0, 1.0)));
  sub->add_option("--window-d", a.repose.half_window_d, "local slope fit over +- this many d")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--central-fraction", a.repose.central_fraction, "share of the surface for the mean slope")
      ->capture_default_str()
      ->check(number_in(Bounds::closed(0.05, 1.0)));
  sub->add_option("--straight-tolerance-deg", a.repose.straight_tolerance_deg,
                  "straight part: local slopes within this of the central slope")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--slumping-spread-deg", o.flow_mode.slumping_spread_deg,
                  "flow mode: slumping when the per-frame slope's p95 - p05 reaches this")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--cascading-curvature-deg", o.flow_mode.cascading_curvature_deg,
                  "flow mode: cascading when the surface's head is this much steeper than its toe")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--critical-factor", a.interface.critical_factor,
                  "interface at |eps_dot_s| = factor * omega (rad/s)")
      ->capture_default_str()
      ->check(positive());
  add_shear_frame_option(sub, a.shear_frame);
  sub->add_option("--shear-band-fraction", a.interface.shear_band_fraction,
                  "shear band where |eps_dot_s| >= this share of the column maximum")
      ->capture_default_str()
      ->check(number_in(Bounds::closed(0.0, 1.0)));
  sub->add_option("--skin-d", a.max_skin_depth_d,
                  "the flowing layer starts within this many d below the surface")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--segment-d", a.depth.segment_length_d, "interface segment for the normal, in d")
      ->capture_default_str()
      ->check(positive());
  auto& c = o.clusters;
  sub->add_option("--force-factor", c.force_factor, "cluster contacts: |F_n| >= factor * gamma * r_p")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--max-angle-deg", c.max_angle_deg, "cluster contacts: angle between fluctuations <= this")
      ->capture_default_str()
      ->check(number_in(Bounds::closed(0.0, 180.0)));
  sub->add_option("--min-points", c.min_points, "DBSCAN minimum points of a core particle (itself included)")
      ->capture_default_str()
      ->check(whole_number_in(2, 1000));
  sub->add_option("--min-frames", c.min_frames, "frames the local mean velocity must average")
      ->capture_default_str()
      ->check(whole_number_in(1, 1000000000));
  sub->add_option("--velocity-cell-d", o.velocity_cell_d, "cell of the local mean velocity, in d")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--min-tail", o.power_law.min_tail, "power law: fewest cluster sizes in the fitted tail")
      ->capture_default_str()
      ->check(whole_number_in(2, 1000000000));
  sub->add_option("--confidence", o.power_law.confidence, "confidence level of the alpha interval")
      ->capture_default_str()
      ->check(number_in(Bounds::closed(0.5, 0.999)));
}

}  // namespace

void add_analyze_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* sub =
      app.add_subcommand("analyze", "free surface, angle of repose, flow depth, clusters -> analysis.json");
  sub->add_option("INPUT", o->input, "fields file (FIELDS.h5, xy), snapshots.h5, a dump, or a run directory")
      ->required();
  sub->add_option("--out", o->out, "analysis.json to write")->required();
  sub->add_option("--frames", o->frames,
                  "particle files with contacts for the clusters (snapshots.h5 or dumps)");
  sub->add_flag("--clusters-optional", o->clusters_optional,
                "frames that cannot give clusters (too few, no contacts) are noted under clusters_skipped, "
                "not an error");
  sub->add_flag("--no-clusters", o->no_clusters, "use the frames for the per-frame angles only");
  sub->add_option("--format", o->format, "format of --frames: auto|grainbridge|liggghts|lammps")
      ->capture_default_str();
  sub->add_option("--from", o->time_from, "first frame time (s)")->check(finite());
  sub->add_option("--to", o->time_to, "last frame time (s)")->check(finite());
  sub->add_option("--time-step", o->time_step,
                  "s per dump timestep, for dumps that store steps only (LIGGGHTS 3.8)")
      ->check(positive());
  sub->add_option("--rpm", o->omega_rpm, "drum rotation rate (rpm)")->check(positive());
  sub->add_option("--surface-tension", o->surface_tension, "gamma (N/m); 0: dry")->check(non_negative());
  sub->add_option("--contact-angle-deg", o->contact_angle_deg, "contact angle (degrees)")
      ->check(contact_angle_degrees());
  sub->add_option("--density", o->density, "particle density (kg/m^3), default 2460")->check(positive());
  sub->add_option("--drum-radius", o->drum_radius, "drum radius R (m), default 96 r_p")->check(positive());
  sub->add_option("--mean-diameter", o->mean_diameter,
                  "mean particle diameter d (m), default from the fields file")
      ->check(positive());
  sub->add_option("--width-d", o->width_d, "CG width (mean diameters) when INPUT holds particles")
      ->capture_default_str()
      ->check(positive());
  add_analysis_options(sub, *o);
  sub->callback([o, &exit_code] {
    prepare_file_path(o->out, "--out");
    const auto result = analyze(*o);
    write_text_atomically(o->out, result.dump(1) + "\n");
    exit_code = 0;
  });
}

}  // namespace grainbridge::cli
