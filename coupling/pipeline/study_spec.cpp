#include "coupling/pipeline/study_spec.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "common/toml_input.hpp"
#include "coupling/pipeline/sweep.hpp"
#include "dem/scene/scene.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;

const std::vector<KnobInfo>& study_knobs() {
  static const std::vector<KnobInfo> knobs = {
      {"youngs_modulus", "Pa", KnobStage::dem, Bounds::positive(), true,
       "Young's modulus of the grains and the walls (the time step follows through the Rayleigh time)"},
      {"rayleigh_fraction", "", KnobStage::dem, Bounds::open_closed(0.0, dem::max_rayleigh_fraction), false,
       "the time step as a fraction of the Rayleigh time"},
      {"window", "s", KnobStage::coarse_grain, Bounds::positive(), true,
       "simulated seconds averaged, from the start of the steady state (a shorter run)"},
      {"cg_width_d", "d", KnobStage::coarse_grain, Bounds::positive(), false, "coarse-graining width in diameters"},
      {"cg_spacing_d", "d", KnobStage::coarse_grain, Bounds::positive(), false, "coarse-graining grid spacing in diameters"},
      {"continuum_cells", "", KnobStage::continuum, Bounds::closed(8.0, 100000.0), true,
       "cells of the continuum layer model along the surface"},
  };
  return knobs;
}

const KnobInfo& knob_info(const std::string& name) {
  for (const auto& k : study_knobs())
    if (k.name == name) return k;
  throw std::out_of_range("unknown knob " + name);
}

const std::vector<std::string>& study_observables() {
  static const std::vector<std::string> names = {"theta", "repose_angle", "h_max", "alpha", "mu_s",
                                                 "mu_2", "I_0", "kappa_c", "h_max_continuum"};
  return names;
}

bool relative_observable(const std::string& o) { return o != "theta" && o != "repose_angle" && o != "alpha"; }

namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string known_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<std::string> knob_names() {
  std::vector<std::string> names;
  for (const auto& k : study_knobs()) names.push_back(k.name);
  return names;
}

double default_tolerance(const std::string& observable) {
  if (observable == "theta" || observable == "repose_angle") return 0.5;  // deg
  if (observable == "alpha") return 0.1;
  return 0.05;  // relative
}

StudyKnob read_knob(const TomlTable& t) {
  StudyKnob knob;
  knob.name = t.string("name", "");
  const auto names = knob_names();
  if (std::find(names.begin(), names.end(), knob.name) == names.end())
    t.fail("name", "one of " + known_list(names) + (knob.name.empty() ? " (the key is required)" : ", got \"" + knob.name + "\""));
  const auto& info = knob_info(knob.name);
  knob.levels = t.numbers("levels", info.bounds);
  if (knob.levels.empty()) t.fail("levels", "an array of at least one level, each " + info.bounds.describe());
  if (knob.name == "continuum_cells")
    for (double v : knob.levels)
      if (v != std::round(v)) t.fail("levels", "whole numbers of cells, got " + number_text(v));
  const auto [lo, hi] = std::minmax_element(knob.levels.begin(), knob.levels.end());
  knob.reference = t.number("reference", info.larger_is_accurate ? *hi : *lo, info.bounds);
  if (std::find(knob.levels.begin(), knob.levels.end(), knob.reference) == knob.levels.end())
    t.fail("reference", "one of the levels, got " + number_text(knob.reference));
  t.finish();
  return knob;
}

// Every DEM level is parsed as the scene it makes, so a level the scene refuses (a time step past
// the stability limit, an implausible modulus) stops the study before anything runs.
void check_levels_against_scene(const StudySpec& spec, const std::vector<TomlTable>& tables) {
  const auto window = steady_window(spec.pipeline.base_scene);
  for (std::size_t k = 0; k < spec.knobs.size(); ++k) {
    const auto& knob = spec.knobs[k];
    for (double level : knob.levels) {
      if (knob.name == "window" && level > window.length() * (1.0 + 1e-9))
        tables[k].fail("levels", "windows of at most the scene's steady part, " + number_text(window.length()) +
                                     " s (from " + number_text(window.from) + " s to its end), got " + number_text(level));
      if (knob_info(knob.name).stage != KnobStage::dem) continue;
      try {
        (void)dem::parse_scene_text(study_scene(spec, {{knob.name, level}}), spec.pipeline.base_scene.string());
      } catch (const InputError& e) {
        tables[k].fail("levels", "levels the scene accepts; at " + knob.name + " = " + number_text(level) + ": " + e.what());
      }
    }
  }
}

}  // namespace

StudySpec read_study_spec(const fs::path& path) {
  const auto doc = TomlDocument::load(path);
  const auto root = doc.root();
  StudySpec spec;
  spec.file = path;
  spec.name = root.string("name", path.stem().string());
  spec.description = root.string("description", "");
  if (!root.has("base_scene")) root.fail("base_scene", "the scene file every level derives from");
  spec.pipeline.name = spec.name;
  spec.pipeline.base_scene = path.parent_path() / root.string("base_scene", "");
  if (!fs::exists(spec.pipeline.base_scene))
    root.fail("base_scene", "an existing scene file (" + spec.pipeline.base_scene.string() + " not found)");
  auto gamma = root.numbers("surface_tension", Bounds::non_negative());
  if (gamma.empty()) gamma = {0.0};
  const double rpm = root.number("rpm", 15.0, Bounds::positive());
  spec.pipeline.cases = grid_cases(gamma, {rpm}, {}, {});
  spec.observables = root.strings("observables");
  if (spec.observables.empty()) spec.observables = study_observables();
  for (const auto& o : spec.observables)
    if (std::find(study_observables().begin(), study_observables().end(), o) == study_observables().end())
      root.fail("observables", "names among " + known_list(study_observables()) + ", got \"" + o + "\"");
  spec.blocks = static_cast<int>(root.integer("blocks", spec.blocks, 1, 64));
  for (const auto& o : spec.observables) spec.tolerance[o] = default_tolerance(o);
  if (const auto t = root.table("tolerance")) {
    for (const auto& o : spec.observables) spec.tolerance[o] = t->number(o, spec.tolerance[o], Bounds::positive());
    t->finish();
  }
  const auto knob_tables = root.array_of_tables("knob");
  if (knob_tables.empty()) root.fail("knob", "at least one [[knob]] table with name and levels");
  for (const auto& t : knob_tables) {
    spec.knobs.push_back(read_knob(t));
    for (std::size_t k = 0; k + 1 < spec.knobs.size(); ++k)
      if (spec.knobs[k].name == spec.knobs.back().name) t.fail("name", "each knob once, got \"" + spec.knobs.back().name + "\" twice");
  }
  read_pipeline_tables(root, spec.pipeline);
  root.finish();
  check_levels_against_scene(spec, knob_tables);
  return spec;
}

std::vector<StudySetting> study_settings(const StudySpec& spec) {
  std::vector<StudySetting> settings{{}};
  for (const auto& knob : spec.knobs)
    for (double level : knob.levels) {
      const StudySetting s{{knob.name, level}};
      if (std::find(settings.begin(), settings.end(), s) == settings.end()) settings.push_back(s);
    }
  return settings;
}

std::string setting_name(const StudySetting& setting) {
  if (setting.empty()) return "base";
  std::string out;
  for (const auto& [name, value] : setting) out += (out.empty() ? "" : ",") + name + "=" + number_text(value);
  return out;
}

StudySetting dem_part(const StudySetting& setting) {
  StudySetting out;
  for (const auto& [name, value] : setting)
    if (knob_info(name).stage == KnobStage::dem) out[name] = value;
  return out;
}

std::string study_scene(const StudySpec& spec, const StudySetting& setting) {
  const auto dem = dem_part(setting);
  const auto edit = [&](toml::table& scene) {
    if (auto it = dem.find("youngs_modulus"); it != dem.end())
      for (const char* table : {"material", "walls_material"})
        if (auto* t = scene.get_as<toml::table>(table)) t->insert_or_assign("youngs_modulus", it->second);
    if (auto it = dem.find("rayleigh_fraction"); it != dem.end()) {
      if (!scene.get_as<toml::table>("time")) scene.insert("time", toml::table{});
      auto* time = scene.get_as<toml::table>("time");
      time->insert_or_assign("step", "auto");
      time->insert_or_assign("rayleigh_fraction", it->second);
    }
    if (!scene.get_as<toml::table>("output")) scene.insert("output", toml::table{});
    scene.get_as<toml::table>("output")->insert_or_assign("vtk", false);
  };
  return edited_scene(spec.pipeline.base_scene, edit, "study level " + setting_name(dem) + ", no VTK output");
}

}  // namespace grainbridge::pipeline
