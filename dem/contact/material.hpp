#pragma once
// Material properties and the effective pair parameters LIGGGHTS precomputes
// (docs/dem.md, "Model choices"; LIGGGHTS [L-hertz]).
#include "dem/contact/contact_models.hpp"

namespace grainbridge::dem {

struct Material {
  double youngs_modulus = 6.0e10;  // Pa
  double poisson_ratio = 0.25;
  double density = 2460.0;  // kg/m^3
  double restitution = 0.9;
  double sliding_friction = 0.5;
  double rolling_friction = 0.001;
  RollingModel rolling_model = RollingModel::epsd2;
  double rolling_damping = 0.0;  // EPSD eta_r (section 5)
};

inline constexpr double sqrt_5_6 = 0.91287092917527685576;  // sqrt(5/6)

// Constants of one material pair, fixed for the run.
struct ContactParameters {
  double y_eff = 0.0;  // Y* (Pa)
  double g_eff = 0.0;  // G* (Pa)
  double beta = 0.0;   // ln e / sqrt(ln^2 e + pi^2), <= 0
  // Hertz's damping coefficients over sqrt(a m*), a = sqrt(R* delta): gamma_n = -2 sqrt(5/6) beta
  // sqrt(2 Y* a m*), gamma_t = -2 sqrt(5/6) beta sqrt(8 G* a m*), so a contact takes one sqrt for both.
  double hertz_damping_n = 0.0;
  double hertz_damping_t = 0.0;
  double sliding_friction = 0.0;
  double rolling_friction = 0.0;
  double rolling_damping = 0.0;
  NormalModel normal = NormalModel::hertz;
  double hooke_stiffness = 0.0;          // k_n (N/m); 0: from the characteristic velocity
  double characteristic_velocity = 0.0;  // m/s: the Hooke k_n that matches Hertz at this impact speed
};

double effective_youngs_modulus(const Material& a, const Material& b);
double effective_shear_modulus(const Material& a, const Material& b);
double damping_beta(double restitution);
// Mixing rule for two materials: the friction and restitution of the pair are the smaller ones.
ContactParameters contact_parameters(const Material& a, const Material& b);

// Rayleigh time of a particle of radius r (section 10, [L-ts]).
double rayleigh_time(double radius, const Material& m);

// Binary elastic Hertz impact at relative approach speed v (section 10).
struct HertzImpact {
  double max_overlap = 0.0;  // m
  double max_force = 0.0;    // N
  double duration = 0.0;     // s
};
HertzImpact hertz_impact(double r_eff, double m_eff, double y_eff, double approach_speed);

}  // namespace grainbridge::dem
