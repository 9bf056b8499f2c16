#pragma once
// A scene file (docs/scenes.md) parsed, checked and with every default filled in.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/frame.hpp"
#include "common/scales.hpp"
#include "common/toml_input.hpp"
#include "dem/contact/capillary_bridge.hpp"
#include "dem/contact/material.hpp"
#include "dem/walls/walls.hpp"

namespace grainbridge::dem {

struct ExplicitParticle {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  double radius = 0.0;
  bool fixed = false;
};

struct GeneratedPacking {
  std::int64_t count = 0;
  double diameter = 2.0e-3;   // m, mean
  double size_spread = 0.05;  // diameters uniform on [d(1-s), d(1+s)]
  std::uint64_t seed = 1;
};

enum class FrictionNormalForce { contact, total };

struct LiquidSettings {
  LiquidProperties properties;  // contact angle in rad
  double contact_angle_deg = 0.0;
  FrictionNormalForce friction_normal_force = FrictionNormalForce::contact;
  std::string preset = "none";                // or "liggghts_easo": the defaults below follow liquid_preset()
  std::vector<std::string> preset_overrides;  // keys the scene gives beside the preset, which win
};

// The defaults a [liquid] preset sets; keys given in the scene override them.
struct LiquidPreset {
  BridgeVolume bridge_volume = BridgeVolume::share;  // with bridge_share 0.05: the paper's rule
  double film_thickness_ratio = 0.007;               // bridges born within the film
  FrictionNormalForce friction_normal_force = FrictionNormalForce::contact;
  bool wall_bridges = true;  // the default of [drum].wall_bridges and [[walls]].bridges
  std::string summary;       // what it sets, for check and --explain
};
// "none" (this project's defaults) or "liggghts_easo" (LIGGGHTS 3.8 cohesion
// easo/capillary/viscous: docs/wet-physics.md); std::out_of_range for any other name.
LiquidPreset liquid_preset(const std::string& name);
// What the preset sets and which of those keys the scene overrides, for check and --explain.
std::string preset_description(const LiquidSettings& liquid);

// [contact]: the normal and cohesion sub-models (dem/contact/contact_models.hpp); rolling is
// [material] rolling_model, lubrication follows [liquid] viscosity.
struct ContactSettings {
  NormalModel normal = NormalModel::hertz;
  double stiffness = 0.0;                          // Hooke k_n (N/m); 0: from characteristic_velocity
  double characteristic_velocity = 0.0;            // m/s, LIGGGHTS' way of choosing the Hooke k_n
  CohesionModel cohesion = CohesionModel::soulie;  // the bridge law, when [liquid] has surface tension
};

struct DrumSettings {
  DrumWalls walls;
  double speed_rpm = 15.0;
};

struct TimeSettings {
  std::optional<double> step;  // nullopt: auto
  double rayleigh_fraction = 0.1;
  double settle = 1.0;     // s
  double duration = 10.0;  // s
};

struct OutputSettings {
  std::string directory = "out";
  double snapshot_interval = 0.02;  // s
  bool vtk = true;
  std::optional<double> vtk_interval;      // s; nullopt: every snapshot
  std::optional<double> contact_interval;  // s; nullopt: contacts in every snapshot
  double checkpoint_interval = 1.0;        // s
};

// What sets the automatic step, rayleigh_fraction x value: the shortest of the Rayleigh time and
// the stability limits of Scene (the Rayleigh time on a tie).
struct StepLimit {
  enum class Kind { rayleigh, lubrication, hooke, rolling };
  Kind kind = Kind::rayleigh;
  double value = 0.0;  // s
};

struct Scene {
  std::string name;
  std::string source;  // the file it came from
  Material material;
  std::optional<Material> walls_material;
  ContactSettings contact;
  std::optional<GeneratedPacking> packing;
  std::vector<ExplicitParticle> particles;
  std::optional<LiquidSettings> liquid;
  Vec3 gravity = Vec3::Zero();
  std::optional<DrumSettings> drum;
  std::vector<PlaneWall> planes;
  TimeSettings time;
  double max_overlap_ratio = 0.05;  // [guard]; parse_scene derives it when not given (overlap_guard.hpp)
  bool max_overlap_ratio_given = false;
  bool allow_implausible = false;     // [checks]: implausible values warn instead of failing
  std::vector<std::string> warnings;  // from parse_scene: values near an edge of validity
  std::optional<double> skin;         // [neighbour], m; nullopt: 0.1 mean diameter
  std::optional<double> bin_size;     // [neighbour], m
  bool spatial_sort = false;          // [neighbour] sort: renumber in slab order at rebuilds
  OutputSettings output;

  const Material& wall_material() const { return walls_material ? *walls_material : material; }
  // The constants of a contact between the particles and `other` (the particles' own material or
  // the walls'), with the [contact] normal model and its stiffness applied.
  ContactParameters contact_parameters_with(const Material& other) const;
  double mean_diameter() const;
  // The particles' total volume (m^3); a generated packing's as count x pi/6 E[d^3], with d
  // uniform on [d(1 - s), d(1 + s)]: E[d^3] = d^3 (1 + s^2).
  double solid_volume() const;
  double min_radius() const;
  double max_radius() const;
  double drum_omega() const;  // rad/s
  double neighbour_skin() const;
  double rayleigh_time() const;  // of the smallest particle
  // Stability limit of the explicit lubrication damper (infinite without viscosity); it can be
  // far below the Rayleigh time for viscous liquids on soft grains.
  double lubrication_time_limit() const;
  // 1 / omega = sqrt(m* / k_n) of the stiffest Hooke contact of the smallest particle (infinite for Hertz).
  double hooke_time_limit() const;
  // Stability limit of EPSD's rolling spring and damper on the Rayleigh time's footing (infinite
  // for other rolling models): (sqrt(1 + zeta^2) - zeta) / omega_r of the smallest particle's
  // pair and wall contacts, with Hertz's omega_r taken at the Rayleigh time's omega_n. A large
  // rolling friction with damping puts it far below the Rayleigh time.
  double rolling_time_limit() const;
  // The shortest of the Rayleigh time, the lubrication limit, the Hooke limit and the rolling limit.
  StepLimit step_limit() const;
  // "auto": rayleigh_fraction x step_limit().
  double time_step() const;
  bool wet() const { return liquid.has_value(); }
};

// The drum's state for the dimensionless numbers (Fr, Bo, We, C_E): its speed, liquid, radius,
// mean particle and density, and the part of gravity across the drum's axis (z), which drives the
// flow; 0 without gravity, where the numbers are not defined.
grainbridge::DrumState drum_state(const Scene& scene);

// Parses and validates; every problem is an InputError "file:line: key 'a.b': expected ...".
Scene parse_scene(const std::filesystem::path& path);
Scene parse_scene_text(const std::string& text, const std::string& name);
// For `check`, after the step in Rayleigh times: what set it, "given in [time] step" or
// "0.2 (rayleigh_fraction) x the lubrication limit 9.87e-07 s (...), shorter than the Rayleigh time".
std::string describe_time_step(const Scene& scene);
// The scene with every default written out (resolved.toml), parseable by parse_scene_text.
std::string resolved_toml(const Scene& scene);

// The keys of a resolved scene that a restart from a checkpoint written under `checkpoint_scene`
// may not change, one "[table] key = now (checkpoint: before)" per key. A restart may change only
// [liquid] with [contact] cohesion, [output], [guard], [checks], the name and [time] duration,
// settle (when the drum turns: fill dry, then wet) and step (the step itself must stay, which the
// checkpoint checks); the particles come from the
// checkpoint, so their keys may not change either.
std::vector<std::string> restart_changes(const std::string& checkpoint_scene, const std::string& scene);
// The keys two resolved scenes differ in that change what is simulated, as restart_changes lists
// them: all but the name, [output], [guard], [checks] and [time] duration (two runs that differ
// only in these are one run, stopped at other times or written otherwise).
std::vector<std::string> trajectory_changes(const std::string& before, const std::string& now);
// Whether the two resolved scenes differ in [neighbour] (skin, bin_size, sort), which a restart may
// change: the list is then built afresh.
bool neighbour_settings_changed(const std::string& checkpoint_scene, const std::string& scene);
// What restart_changes lets through, in words for messages.
std::string restart_may_change_text();

// Runs of more steps are refused: at 1e7 particle-steps per second they would take years, and the
// step counter must stay far inside 64 bits.
inline constexpr double max_steps = 1e13;

// Steps above this many Rayleigh times are refused.
inline constexpr double max_rayleigh_fraction = 0.3;

}  // namespace grainbridge::dem
