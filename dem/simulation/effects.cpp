#include "dem/simulation/simulation.hpp"

// The effects a scene switches on and why: run --explain and summary.json.

namespace grainbridge::dem {

std::vector<EffectReport> Simulation::effects() const {
  std::vector<EffectReport> out;
  const bool has_liquid = scene_.liquid.has_value();
  out.push_back(
      {"gravity", gravity_ != Vec3::Zero(),
       gravity_ != Vec3::Zero() ? "[gravity] acceleration is set" : "the scene has no [gravity] table"});
  out.push_back({"drum_rotation", scene_.drum && scene_.drum_omega() != 0.0,
                 !scene_.drum                 ? "the scene has no [drum] table"
                 : scene_.drum_omega() != 0.0 ? "drum.speed_rpm is non-zero (starts after time.settle)"
                                              : "drum.speed_rpm = 0"});
  out.push_back({"lifters", scene_.drum && scene_.drum->walls.lifters > 0,
                 !scene_.drum                     ? "the scene has no [drum] table"
                 : scene_.drum->walls.lifters > 0 ? "drum.lifters > 0"
                                                  : "drum.lifters = 0"});
  out.push_back({"planes", !scene_.planes.empty(),
                 scene_.planes.empty() ? "the scene has no [[walls]]" : "the scene lists [[walls]]"});
  out.push_back({"rolling_resistance", rolling_ != RollingModel::none,
                 rolling_ != RollingModel::none
                     ? "material.rolling_model = \"" + std::string(rolling_model_name(rolling_)) + "\""
                 : scene_.material.rolling_model == RollingModel::none ? "material.rolling_model = \"none\""
                                                                       : "material.rolling_friction = 0"});
  const std::string preset =
      has_liquid && scene_.liquid->preset != "none"
          ? " (preset \"" + scene_.liquid->preset + "\": " + preset_description(*scene_.liquid) + ")"
          : "";
  const bool capillary = cohesion_ != CohesionModel::none;
  out.push_back({"capillary", capillary,
                 !has_liquid ? "the scene has no [liquid] table"
                 : capillary ? "liquid.surface_tension > 0, contact.cohesion = \"" +
                                   std::string(cohesion_model_name(cohesion_)) + "\"" + preset
                             : "liquid.surface_tension = 0"});
  out.push_back({"lubrication", lubrication_,
                 !has_liquid    ? "the scene has no [liquid] table"
                 : lubrication_ ? "liquid.viscosity > 0"
                                : "liquid.viscosity = 0"});
  return out;
}

}  // namespace grainbridge::dem
