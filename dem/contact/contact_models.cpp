#include "dem/contact/contact_models.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace grainbridge::dem {

namespace {

constexpr std::array<SubModel, 10> registry{{
    {"normal", "hertz", "none (the overlap is the state)",
     "material.youngs_modulus, poisson_ratio, restitution",
     "Hertz spring k_n = 4/3 Y* sqrt(R* delta) with viscoelastic damping (LIGGGHTS model hertz)"},
    {"normal", "hooke", "none (the overlap is the state)",
     "contact.stiffness or contact.characteristic_velocity, material.restitution",
     "linear spring k_n with the dashpot that gives restitution e exactly (LIGGGHTS model hooke)"},
    {"tangential", "mindlin", "the spring displacement xi (3 doubles)", "material.sliding_friction",
     "history spring k_t xi with Coulomb cap mu F_n (LIGGGHTS tangential history); k_t from the normal "
     "model"},
    {"rolling", "none", "nothing", "", "no rolling resistance"},
    {"rolling", "epsd", "the rolling torque M (3 doubles)", "material.rolling_friction, rolling_damping",
     "elastic-plastic spring-dashpot, k_r = 2.25 k_n mu_r^2 R*^2 (LIGGGHTS rolling_friction epsd)"},
    {"rolling", "epsd2", "the rolling torque M (3 doubles)", "material.rolling_friction",
     "elastic-plastic spring, k_r = k_t R*^2, no dashpot (LIGGGHTS rolling_friction epsd2)"},
    {"cohesion", "none", "nothing", "", "no capillary bridges"},
    {"cohesion", "soulie", "bridge flag and its constants (5 doubles)",
     "liquid.surface_tension, contact_angle_deg, volume_fraction, bridge_share, bridge_volume, "
     "film_thickness_ratio",
     "Soulie et al. (2006) bridge force, rupture at (1 + theta/2) V^(1/3)"},
    {"cohesion", "willett", "bridge flag and its constants (5 doubles)", "the same as soulie",
     "Willett et al. (2000) bridge force 2 pi R gamma cos theta / (1 + 1.05 S + 2.5 S^2) (MercuryDPM's law)"},
    {"lubrication", "reynolds", "shares the bridge flag", "liquid.viscosity, min_separation_ratio",
     "normal and tangential lubrication of the bridge liquid, regularised below s_min"},
}};

}  // namespace

std::span<const SubModel> sub_models() { return registry; }

const SubModel& sub_model(std::string_view kind, std::string_view name) {
  for (const SubModel& m : registry)
    if (m.kind == kind && m.name == name) return m;
  throw std::out_of_range("no " + std::string(kind) + " sub-model named " + std::string(name));
}

std::vector<const SubModel*> chosen_sub_models(const ModelChoice& c) {
  std::vector<const SubModel*> out{&sub_model("normal", normal_model_name(c.normal)),
                                   &sub_model("tangential", "mindlin"),
                                   &sub_model("rolling", rolling_model_name(c.rolling)),
                                   &sub_model("cohesion", cohesion_model_name(c.cohesion))};
  if (c.lubrication) out.push_back(&sub_model("lubrication", "reynolds"));
  return out;
}

std::string_view normal_model_name(NormalModel m) { return m == NormalModel::hooke ? "hooke" : "hertz"; }

std::string_view rolling_model_name(RollingModel m) {
  switch (m) {
    case RollingModel::none:
      return "none";
    case RollingModel::epsd:
      return "epsd";
    case RollingModel::epsd2:
      return "epsd2";
  }
  return "none";
}

std::string_view cohesion_model_name(CohesionModel m) {
  switch (m) {
    case CohesionModel::none:
      return "none";
    case CohesionModel::soulie:
      return "soulie";
    case CohesionModel::willett:
      return "willett";
  }
  return "none";
}

}  // namespace grainbridge::dem
