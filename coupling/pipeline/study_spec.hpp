#pragma once
// An accuracy-versus-cost study (docs/study.md): one base scene, the cases run at every level
// (dry and wet, since softening acts on a bridged packing differently), and knobs varied one at a
// time from the base, each against its own most accurate level.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "coupling/pipeline/sweep.hpp"

namespace grainbridge::pipeline {

// What a knob acts on: a new DEM run, new fields from the same run, or a new continuum solve.
enum class KnobStage { dem, coarse_grain, continuum };

// The default reference level: the most accurate end, or for a model choice the base scene's own.
enum class DefaultReference { largest, smallest, base };

struct KnobInfo {
  std::string name;
  std::string unit;
  KnobStage stage;
  Bounds bounds;
  DefaultReference reference;
  std::string meaning;
  bool switch_knob = false;  // levels 0 and 1 only (off/on, or the two choices named in `meaning`)
};

// Every knob a study may vary.
const std::vector<KnobInfo>& study_knobs();
const KnobInfo& knob_info(const std::string& name);  // std::out_of_range for an unknown name

struct StudyKnob {
  std::string name;
  std::vector<double> levels;
  double reference = 0.0;  // the level the others are compared with
};

// Overrides of the base setting, by knob name; empty: the base scene and pipeline as given.
using StudySetting = std::map<std::string, double>;

struct StudySpec {
  std::string name;
  std::string description;
  std::filesystem::path file;
  SweepSpec pipeline;  // the base scene, the cases (every one "train") and the shared pipeline tables
  std::vector<std::string> observables;
  std::map<std::string, double> tolerance;  // by observable, in its unit ("relative" ones as a fraction)
  int blocks = 4;                           // block averages over the window for the statistical error
  std::vector<StudyKnob> knobs;
  SteadyWindow steady;  // the base scene's steady part, to the end of its run
  SteadyWindow window;  // the base averaging window: [coarse_grain] from/to within it, else all of it
  // The base scene's own value of each knob it fixes (the window: the base window's length), and
  // the CG width and spacing and the continuum's cells that the spec's own tables set.
  std::map<std::string, double> base_values;
  // The base drum that drum_radius_d scales: radius (m), the beads' mean diameter (m) and count.
  struct Drum {
    double radius = 0.0, mean_diameter = 0.0;
    std::int64_t count = 0;
  };
  std::optional<Drum> drum;  // a drum scene with a generated packing
};

// Every observable a study can report: theta, repose_angle, h_max, alpha, mu_s, mu_2, I_0,
// kappa_c, h_max_continuum.
const std::vector<std::string>& study_observables();
// Whether an observable's tolerance and difference are relative (h_max, mu(I), kappa_c) or absolute.
bool relative_observable(const std::string& observable);

// InputError naming the file, line and key for an unknown knob or observable, empty levels, a
// reference that is not a level, and a level the scene itself refuses.
StudySpec read_study_spec(const std::filesystem::path& path);

// The levels to run, the base first: each knob's levels as overrides of the base setting.
std::vector<StudySetting> study_settings(const StudySpec& spec);

// "base" or "youngs_modulus=1e+08": a readable name, also used for directories.
std::string setting_name(const StudySetting& setting);
// The part of a setting that needs its own DEM run.
StudySetting dem_part(const StudySetting& setting);

// The edit that makes a setting's scene of the base scene (holds `spec` by reference).
std::function<void(TomlEditor&)> level_edit(const StudySpec& spec, const StudySetting& setting);

// The scene a setting runs (moduli, time step fraction), without VTK output, as TOML text.
std::string study_scene(const StudySpec& spec, const StudySetting& setting);

}  // namespace grainbridge::pipeline
