#pragma once
// Local granular rheologies behind one interface (docs/continuum.md, "Rheology file").
// Every form maps a pressure P and a shear stress tau (compression-positive, Pa) to a shear rate;
// stress ratios t = tau / P are what the inclined-layer and drum models work with.
#include <memory>
#include <string>
#include <vector>

#include "common/scales.hpp"

namespace grainbridge::continuum {

// mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1) (GDR MiDi 2004; Jop et al. 2005).
struct MuICoefficients {
  double mu_s = 0.382;
  double mu_2 = 0.643;
  double I_0 = 0.279;
  double friction(double inertial_number) const;
  double operator()(double inertial_number) const { return friction(inertial_number); }
  // Inverse I(mu) = I_0 (mu - mu_s) / (mu_2 - mu): 0 at or below mu_s, +inf at or above mu_2.
  double inertial_number(double mu) const;
  double inertial_number_dmu(double mu) const;
};

enum class RheologyForm {
  cohesive_stress,     // form A: tau = mu(I) P + c, c = kappa_c F0 / d^2 (kappa_c = 0: dry mu(I))
  effective_pressure,  // form B: tau = mu(I_eff) (P + sigma_c), sigma_c = kappa_p F0 / d^2
  tabulated,           // form C: mu_s, mu_2, I_0 tabulated against eta = F0 / (d^2 P)
};

// One row of the form-C table.
struct CohesionRow {
  double eta = 0.0;
  MuICoefficients coefficients;
};

struct RheologySpec {
  RheologyForm form = RheologyForm::cohesive_stress;
  MuICoefficients dry;
  double kappa_c = 0.0;            // form A
  double kappa_p = 0.0;            // form B
  std::vector<CohesionRow> table;  // form C, sorted by eta
};

struct Grains {
  double diameter = 2.02e-3;  // m
  double density = 2460.0;    // kg/m^3, particle material density
};

class Rheology {
 public:
  virtual ~Rheology() = default;
  // Stress ratio tau/P at which shear starts at pressure P (the plug limit).
  virtual double yield_ratio(double pressure) const = 0;
  // Stress ratio tau/P at which the inertial number diverges (mu -> mu_2) at pressure P.
  virtual double limit_ratio(double pressure) const = 0;
  // Shear rate (1/s): 0 at or below yield, +inf at or above the limit.
  virtual double shear_rate(double pressure, double shear_stress) const = 0;
  virtual double shear_rate_dtau(double pressure, double shear_stress) const = 0;
  // Both of the above at one point (the same values; forms may share the common factors).
  struct RateAndSlope {
    double rate, rate_dtau;
  };
  virtual RateAndSlope shear_rate_and_dtau(double pressure, double shear_stress) const {
    return {shear_rate(pressure, shear_stress), shear_rate_dtau(pressure, shear_stress)};
  }
  // Pressure at which yield_ratio(P) = t; yield_ratio decreases with P in every form.
  // 0 when the whole column shears, +inf when it never does.
  virtual double yield_pressure(double stress_ratio) const;
  // Stress ratio at which the shear rate at pressure P equals target_shear_rate (default: Newton).
  virtual double stress_ratio_for_shear_rate(double pressure, double target_shear_rate) const;
  virtual std::string describe() const = 0;
};

// c or sigma_c follow from the capillary stress scale sigma* = F0/d^2 (Pa) of common/scales.hpp.
std::unique_ptr<Rheology> make_rheology(const RheologySpec& spec, const Grains& grains,
                                        double capillary_stress);

}  // namespace grainbridge::continuum
