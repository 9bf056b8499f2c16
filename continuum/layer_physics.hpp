#pragma once
// Pointwise terms of the drum layer equations (docs/continuum.md, "What is solved"), shared by the SNES and
// TS solvers. With F = chi q^2 / h and S = g h cos(theta) [tan(theta) - T_b(q, h) - mu_w h / W] the steady
// momentum balance reads dF/ds = S, q = q(s, h) from the rigid bed.
#include <memory>
#include <optional>

#include "continuum/drum_geometry.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/inclined_layer.hpp"

namespace grainbridge::continuum {

enum class EquilibriumFailure { too_steep, too_shallow };

struct EquilibriumResult {
  double h = 0.0;
  std::optional<EquilibriumFailure> failure;
};

class LayerPhysics {
 public:
  // cohesion_fraction scales kappa (continuation 0 -> 1); chi as given (continuation 0 -> chi).
  LayerPhysics(const LayerProblem& problem, double cohesion_fraction, double chi);
  // It keeps a reference to the problem: a temporary would leave it dangling.
  LayerPhysics(LayerProblem&& problem, double cohesion_fraction, double chi) = delete;

  double flux(double s, double h) const { return bed_.layer_flux(s, h); }
  double basal_friction_for_flux(double q, double h) const;
  double momentum_flux(double s, double h) const;
  double source(double s, double h) const;
  double source_for_flux(double q, double h) const;
  // tan theta - T_b - mu_w h / W: zero in local equilibrium.
  double excess_slope(double s, double h) const;
  EquilibriumResult equilibrium(double s) const;
  // Whether equilibrium(s) fails, and how, without refining the root.
  std::optional<EquilibriumFailure> equilibrium_failure(double s) const;

  // Surface velocity and plug depth from one basal friction.
  struct SurfaceAndPlug {
    double surface_velocity, plug_depth;
  };
  SurfaceAndPlug surface_and_plug(double s, double h) const;
  // T1: where T_b(q, h) stops at the limit ratio because the uniform layer, as its quadrature
  // resolves it, carries less than q at every friction the rheology admits (a cohesive layer's
  // flux diverges only logarithmically there), the fraction of q it carries; nullopt elsewhere.
  std::optional<double> capped_flux_fraction(double s, double h) const;

  const BedKinematics& bed() const { return bed_; }
  const LayerProblem& problem() const { return problem_; }
  double h_min() const { return problem_.h_min_d * problem_.grains.diameter; }
  double upper_bound(double s) const;  // just below the closing thickness (q > 0)
  double chi() const { return chi_; }
  double capillary_stress() const { return sigma_star_; }

 private:
  struct EquilibriumBracket {
    double h_prev, f_prev, h_next, f_next;
    bool found;
    // Without a sign change the slope stayed in excess (too steep) or short of it.
    EquilibriumFailure failure() const {
      return f_prev > 0.0 ? EquilibriumFailure::too_steep : EquilibriumFailure::too_shallow;
    }
  };
  EquilibriumBracket equilibrium_bracket(double s) const;  // the scan for the first sign change

  const LayerProblem& problem_;
  double chi_;
  double deficit_;  // delta of the problem
  double sigma_star_;
  std::unique_ptr<Rheology> rheology_;
  BedKinematics bed_;
  std::unique_ptr<InclinedLayer> layer_;
};

// Whether the rheology adds cohesion at this surface tension.
bool has_cohesion(const LayerProblem& problem);

// Why no layer can flow (a too_shallow failure): the stop angle (tan(theta) - slope deficit <= mu_s);
// the side walls, whose friction mu_w h / W stops every layer thick enough for the flux (in a dry
// drum, or already in the thinnest layer); else the cohesion, or in a dry drum without walls the
// closing thickness.
enum class ShallowCause { stop_angle, side_walls, cohesion, closing_thickness };
ShallowCause shallow_cause(const LayerProblem& problem);

std::string equilibrium_failure_message(EquilibriumFailure failure, const LayerProblem& problem, double s);

}  // namespace grainbridge::continuum
