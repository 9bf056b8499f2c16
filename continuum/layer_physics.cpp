#include "continuum/layer_physics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "continuum/root_bracket.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;
constexpr double max_diameter_per_radius = 0.2;

}  // namespace

void check_layer_setup(const LayerProblem& p) {
  if (!(p.phi_layer > 0.0 && p.phi_layer <= 1.0 && p.phi_bed > 0.0 && p.phi_bed <= 1.0))
    throw InputError("layer: expected 0 < phi_layer, phi_bed <= 1");
  if (!(p.chi >= 0.0)) throw InputError("layer.chi: expected a number >= 0");
  if (!(p.mu_w >= 0.0)) throw InputError("layer.mu_w: expected a number >= 0");
  if (p.mu_w > 0.0 && !(p.drum_depth > 0.0)) throw InputError("drum.depth: expected a number > 0");
  if (!(p.upstream_offset > 0.0 && p.upstream_offset < 0.5))
    throw InputError("upstream offset: expected (0, 0.5)");
  if (p.cells < 4) throw InputError("cells: expected at least 4");
  (void)DrumGeometry::from_fill(p.drum_radius, p.fill_fraction);  // InputError for f outside (0, 1/2]
  // A depth-averaged continuum needs many grains across the drum (the paper's drum is 48 d in
  // radius, the quick drum 10 d); a grain of a fifth of the radius leaves none to average over.
  if (!(p.grains.diameter > 0.0 && p.grains.diameter <= max_diameter_per_radius * p.drum_radius)) {
    std::ostringstream msg;
    msg << "drum.particle_diameter: expected a grain of at most " << max_diameter_per_radius
        << " x the drum radius (" << max_diameter_per_radius * p.drum_radius << " m), got "
        << p.grains.diameter << " m";
    throw InputError(msg.str());
  }
}

void check_layer_point(const LayerProblem& p) {
  if (!(p.theta > 0.0 && p.theta < 0.5 * std::numbers::pi))
    throw InputError("theta: expected an angle in (0, 90) deg");
  if (!(p.omega > 0.0)) throw InputError("rotation rate: expected omega > 0");
  if (!(p.surface_tension >= 0.0)) throw InputError("surface tension: expected a number >= 0");
  const double deficit = p.total_slope_deficit();
  if (!(std::isfinite(deficit) && deficit < std::tan(p.theta)))
    throw InputError("layer slope deficit = " + std::to_string(deficit) + ": expected below tan(theta) = " +
                     std::to_string(std::tan(p.theta)) + " (the layer must keep some driving)");
}

namespace {

void check_problem(const LayerProblem& p) {
  check_layer_setup(p);
  check_layer_point(p);
}

}  // namespace

double LayerProblem::bond_number() const {
  const double r = 0.5 * grains.diameter;
  return surface_tension * std::cos(contact_angle) / (grains.density * gravity * r * r);
}

LayerPhysics::LayerPhysics(const LayerProblem& problem, double cohesion_fraction, double chi)
    : problem_(problem), chi_(chi) {
  check_problem(problem);
  deficit_ = problem.total_slope_deficit();
  sigma_star_ = cohesion_fraction * capillary_stress_scale(problem.surface_tension, problem.grains.diameter,
                                                           problem.contact_angle);
  rheology_ = make_rheology(problem.rheology, problem.grains, sigma_star_);
  bed_ = {DrumGeometry::from_fill(problem.drum_radius, problem.fill_fraction), problem.omega,
          problem.phi_layer, problem.phi_bed};
  layer_ = std::make_unique<InclinedLayer>(*rheology_, problem.phi_layer, problem.grains.density,
                                           problem.gravity * std::cos(problem.theta));
}

double LayerPhysics::basal_friction_for_flux(double q, double h) const {
  if (problem_.closure == FrictionClosure::T1) return layer_->friction_for_flux(q, h);
  // T2: the base carries the Bagnold shear rate (5/2) u_mean / h of a uniform layer.
  return rheology_->stress_ratio_for_shear_rate(layer_->pressure(h), 2.5 * q / (h * h));
}

double LayerPhysics::momentum_flux(double s, double h) const {
  const double q = flux(s, h);
  return chi_ * q * q / h;
}

double LayerPhysics::source_for_flux(double q, double h) const {
  const double g_n = problem_.gravity * std::cos(problem_.theta);
  const double sidewall = problem_.mu_w > 0.0 ? problem_.mu_w * h / problem_.drum_depth : 0.0;
  return g_n * h * (std::tan(problem_.theta) - deficit_ - basal_friction_for_flux(q, h) - sidewall);
}

double LayerPhysics::source(double s, double h) const { return source_for_flux(flux(s, h), h); }

double LayerPhysics::excess_slope(double s, double h) const {
  return source(s, h) / (problem_.gravity * std::cos(problem_.theta) * h);
}

// Not raised to h_min where the closing thickness is thinner: a bound above it would admit
// layers with q < 0 (make_grid refuses an h_min that leaves no room).
double LayerPhysics::upper_bound(double s) const { return bed_.closing_thickness(s) * (1.0 - 1e-6); }

// The thinnest root of excess_slope on (h_min, closing thickness): a log-spaced scan for the first
// sign change, then bisection with secant steps (Illinois). Without sidewall friction the excess
// rises from below zero (thin and fast: friction near mu_2) through the root; with it a steep
// slope can start above zero and be balanced by the walls in a thicker layer.
LayerPhysics::EquilibriumBracket LayerPhysics::equilibrium_bracket(double s) const {
  const double lo_bound = h_min(), hi_bound = upper_bound(s);
  constexpr int samples = 24;
  EquilibriumBracket out{lo_bound, excess_slope(s, lo_bound), hi_bound, 0.0, false};
  if (!(hi_bound > lo_bound)) return out;  // no room between the bounds (make_grid refuses it)
  for (int k = 1; k <= samples; ++k) {
    out.h_next = lo_bound * std::pow(hi_bound / lo_bound, static_cast<double>(k) / samples);
    out.f_next = excess_slope(s, out.h_next);
    if ((out.f_next >= 0.0) != (out.f_prev >= 0.0)) {
      out.found = true;
      break;
    }
    out.h_prev = out.h_next;
    out.f_prev = out.f_next;
  }
  return out;
}

std::optional<EquilibriumFailure> LayerPhysics::equilibrium_failure(double s) const {
  const auto b = equilibrium_bracket(s);
  if (b.found) return std::nullopt;
  return b.failure();
}

EquilibriumResult LayerPhysics::equilibrium(double s) const {
  const auto b = equilibrium_bracket(s);
  if (!b.found) return {0.0, b.failure()};
  const auto excess = [&](double h) { return excess_slope(s, h); };
  return {illinois_root(excess, b.h_prev, b.f_prev, b.h_next, b.f_next, 1e-14), std::nullopt};
}

LayerPhysics::SurfaceAndPlug LayerPhysics::surface_and_plug(double s, double h) const {
  const double q = flux(s, h), t = basal_friction_for_flux(q, h);
  const double u_s =
      problem_.closure == FrictionClosure::T2 ? 5.0 / 3.0 * q / h : layer_->surface_velocity(h, t);
  return {u_s, std::min(h, layer_->plug_depth(t))};
}

std::optional<double> LayerPhysics::capped_flux_fraction(double s, double h) const {
  const double q = flux(s, h);
  if (problem_.closure != FrictionClosure::T1 || !(q > 0.0)) return std::nullopt;
  const double t = layer_->friction_for_flux(q, h);
  if (t < layer_->resolved_limit_ratio(h)) return std::nullopt;
  return layer_->flux(h, t) / q;
}

bool has_cohesion(const LayerProblem& p) {
  if (p.surface_tension <= 0.0) return false;
  switch (p.rheology.form) {
    case RheologyForm::cohesive_stress:
      return p.rheology.kappa_c > 0.0;
    case RheologyForm::effective_pressure:
      return p.rheology.kappa_p > 0.0;
    case RheologyForm::tabulated:
      return true;
  }
  return false;
}

namespace {

double driving_slope(const LayerProblem& p) { return std::tan(p.theta) - p.total_slope_deficit(); }

// The thickest layer the side walls let flow: mu_s + mu_w h / W = tan(theta) - slope deficit.
double wall_limited_thickness(const LayerProblem& p) {
  return (driving_slope(p) - p.rheology.dry.mu_s) * p.drum_depth / p.mu_w;
}

}  // namespace

ShallowCause shallow_cause(const LayerProblem& p) {
  if (p.rheology.dry.mu_s >= driving_slope(p)) return ShallowCause::stop_angle;
  if (p.mu_w > 0.0 && (!has_cohesion(p) || wall_limited_thickness(p) <= p.h_min_d * p.grains.diameter))
    return ShallowCause::side_walls;
  return has_cohesion(p) ? ShallowCause::cohesion : ShallowCause::closing_thickness;
}

std::string equilibrium_failure_message(EquilibriumFailure failure, const LayerProblem& p, double s) {
  std::ostringstream out;
  out << "theta = " << p.theta * rad_to_deg << " deg ";
  if (failure == EquilibriumFailure::too_steep) {
    out << "is too steep for the rheology: even the thinnest layer at s = " << s
        << " m slides faster than the bed feeds it (the basal friction would need mu >= mu_2 = "
        << p.rheology.dry.mu_2 << ")";
    return out.str();
  }
  out << "leaves no layer at s = " << s << " m that can carry the flux from the bed: ";
  switch (shallow_cause(p)) {
    case ShallowCause::stop_angle:
      out << "it is below the stop angle, the driving tan(theta) - slope deficit = " << driving_slope(p)
          << " not exceeding mu_s = " << p.rheology.dry.mu_s;
      break;
    case ShallowCause::side_walls: {
      const double h = wall_limited_thickness(p);
      out << "the side walls hold it: with their friction mu_w h / W (layer.mu_w = " << p.mu_w
          << ", drum.depth W = " << p.drum_depth << " m) a layer flows only up to h = " << h << " m ("
          << h / p.grains.diameter << " d), too thin for the flux";
      break;
    }
    case ShallowCause::cohesion:
      out << "it is too shallow for the cohesion (every such layer is thinner than its cohesive plug)";
      break;
    case ShallowCause::closing_thickness:
      out << "no layer up to the bed's closing thickness carries it";
      break;
  }
  return out.str();
}

double local_equilibrium_thickness(const LayerProblem& problem, double s) {
  const LayerPhysics physics(problem, 1.0, 0.0);
  const auto result = physics.equilibrium(s);
  if (result.failure) throw RunError(equilibrium_failure_message(*result.failure, problem, s));
  return result.h;
}

}  // namespace grainbridge::continuum
