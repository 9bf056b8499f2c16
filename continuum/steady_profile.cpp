#include "continuum/steady_profile.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "continuum/root_bracket.hpp"

namespace grainbridge::continuum {
namespace {

// Cutting the grid to the first station with a local equilibrium needs one at the centre, where the
// bed feeds most; without it there is no layer to start from.
void check_centre_equilibrium(const LayerPhysics& physics, const LayerProblem& problem) {
  if (const auto centre = physics.equilibrium(0.0); centre.failure)
    throw RunError(equilibrium_failure_message(*centre.failure, problem, 0.0) +
                   (*centre.failure == EquilibriumFailure::too_steep
                        ? "; no layer thickness balances gravity anywhere on the surface"
                        : ""));
}

// First station (upstream end towards the centre) where a local equilibrium exists.
double first_equilibrium_station(const LayerPhysics& physics, double s_fail, const LayerProblem& problem) {
  double lo = s_fail, hi = 0.0;
  check_centre_equilibrium(physics, problem);
  for (int k = 0; k < 24; ++k) {  // to 2^-24 L, far below the grid spacing
    const double mid = 0.5 * (lo + hi);
    (physics.equilibrium_failure(mid) ? lo : hi) = mid;
  }
  return hi;
}

std::vector<double> flat_guess(const Grid& grid) {
  std::vector<double> h(grid.nodes());
  for (int i = 0; i < grid.nodes(); ++i) h[i] = std::max(grid.h_lower[i], 0.5 * grid.h_upper[i]);
  return h;
}

// Steps `value` from `from` to `to` in `steps` increments, halving an increment that fails.
bool ramp(double from, double to, int steps, const std::function<bool(double)>& advance) {
  const double full = (to - from) / steps;
  double done = from, step = full;
  while (done < to) {
    const double next = std::min(done + step, to);
    if (advance(next)) {
      done = next;
      step = std::min(2.0 * step, full);
    } else if ((step *= 0.5) < full / 64.0) {
      return false;
    }
  }
  return true;
}

struct Continuation {
  const LayerProblem& problem;
  const Grid& grid;
  const StageFunction& stage;
  LayerSolution& out;
  std::vector<double> h;
  StageResult last;
  double failed_chi = 0.0, failed_fraction = 0.0;

  bool run(double chi, double fraction, bool marched_guess = false) {
    const LayerPhysics physics(problem, fraction, chi);
    const auto inlet = inlet_thickness(physics, grid);
    StageResult result;
    if (inlet) {
      if (marched_guess) h = march(physics, grid, problem.scheme, *inlet);
      result = stage(physics, h, *inlet);
    }
    out.snes_iterations += result.iterations;
    if (!inlet || !result.converged) {
      failed_chi = chi;
      failed_fraction = fraction;
      last.reason = !inlet ? "no upstream local equilibrium" : result.reason;
      return false;
    }
    last = result;
    h = result.h;
    out.steps.push_back({chi, fraction, profile_peak(grid, h).h_max, result.iterations});
    return true;
  }

  // Local equilibrium at `fraction`, then inertia, then the rest of the cohesion.
  bool path(double fraction, double chi_target) {
    out.steps.clear();
    h = problem.initial_guess == InitialGuess::flat
            ? flat_guess(grid)
            : local_equilibrium_profile(LayerPhysics(problem, fraction, 0.0), grid);
    if (!run(0.0, fraction)) return false;
    if (chi_target > 0.0 && !ramp(0.0, chi_target, 4, [&](double chi) { return run(chi, fraction); }))
      return false;
    return fraction >= 1.0 || ramp(fraction, 1.0, 4, [&](double f) { return run(chi_target, f); });
  }
};

// Root of an increasing function on [lo, hi] (fa = f(lo), fb = f(hi)) by bisection with secant
// steps (Illinois); the nearer bound when f keeps one sign.
template <class F>
double increasing_root(F f, double lo, double fa, double hi, double fb) {
  if (fa >= 0.0) return lo;
  if (fb <= 0.0) return hi;
  return illinois_root(f, lo, fa, hi, fb, 1e-15);
}

// The root nearest `guess` (the upstream node: neighbours differ little). With sidewall friction
// a row can have a second, thick root where the walls stop the layer; stepping out from the guess
// to the first sign change keeps the flowing branch. The nearer bound when there is none.
template <class F>
double root_near(F f, double lo, double hi, double guess) {
  double a = std::clamp(guess, lo, hi), fa = f(a);
  if (fa == 0.0) return a;
  const double factor = fa < 0.0 ? 1.02 : 1.0 / 1.02;
  double b = a, fb = fa;
  while ((fb < 0.0) == (fa < 0.0)) {
    a = b;
    fa = fb;
    if (a == (factor > 1.0 ? hi : lo)) return a;
    b = std::clamp(a * factor, lo, hi);
    fb = f(b);
  }
  return factor > 1.0 ? increasing_root(f, a, fa, b, fb) : increasing_root(f, b, fb, a, fa);
}

// A profile pinned at the closing thickness (q = 0) is a layer that does not flow: sidewall
// friction or cohesion holds it. Up to the toe that is the layer's end; over a quarter of the
// surface it is no flowing-layer solution, and saying so beats reporting it.
void check_layer_flows(const LayerProblem& problem, const Grid& grid, const std::vector<double>& h) {
  int stopped = 0;
  for (int i = 0; i < grid.nodes(); ++i) stopped += h[i] >= grid.h_upper[i] * (1.0 - 1e-9) ? 1 : 0;
  if (4 * stopped <= grid.nodes()) return;
  std::ostringstream msg;
  msg << "theta = " << problem.theta * 180.0 / std::numbers::pi << " deg: the layer stops (zero flux) on "
      << 100 * stopped / grid.nodes() << " % of the surface; "
      << "sidewall friction or cohesion holds it, so there is no steadily flowing layer to report";
  throw RunError(msg.str());
}

// h_min must lie below the closing thickness (q = 0) on every node, or no flowing layer fits
// between the bounds there. The closing thickness is least at the ends of the grid, |s| = (1 -
// epsilon) L, whether or not a cohesive layer's grid starts further down.
void check_lower_bound_fits(const LayerPhysics& physics, double s_end) {
  const LayerProblem& p = physics.problem();
  const double h_min = physics.h_min(), room = physics.upper_bound(s_end), d = p.grains.diameter;
  if (h_min < room) return;
  std::ostringstream msg;
  msg << "layer.h_min_d = " << p.h_min_d << " puts the lower bound on h (h_min = " << h_min
      << " m) at or above the bed's closing thickness " << room << " m (" << room / d
      << " d) at the ends of the grid, s = +/-" << s_end
      << " m, where the layer flux vanishes: no flowing layer fits between the bounds; this drum needs "
         "h_min_d below "
      << room / d << " (or a larger layer.upstream_offset)";
  throw RunError(msg.str());
}

// A profile held at the lower bound h_min over much of the surface is set by the bound, not by the
// flow (a thin layer near the toe may touch it: that is the model's weak end, docs/continuum.md).
void check_lower_bound_inactive(const LayerProblem& problem, const Grid& grid, const std::vector<double>& h) {
  int pinned = 0;
  for (int i = 0; i < grid.nodes(); ++i) pinned += h[i] <= grid.h_lower[i] * (1.0 + 1e-9) ? 1 : 0;
  if (4 * pinned <= grid.nodes()) return;
  std::ostringstream msg;
  msg << "theta = " << problem.theta * 180.0 / std::numbers::pi << " deg: the layer sits on its lower bound "
      << "h_min = layer.h_min_d d = " << grid.h_lower.front() << " m on " << 100 * pinned / grid.nodes()
      << " % of the surface, so the bound, not the flow, sets the profile; lower layer.h_min_d (now "
      << problem.h_min_d << ")";
  throw RunError(msg.str());
}

// Where T_b stopped at the (resolved) limit ratio without carrying the flux, its root lies closer to
// the limit than 1e-13: the reported u_surface and plug depth come from a uniform-layer profile that
// carries less than u_mean h, and u_surface can fall below u_mean. The profile there is not to be
// read, and where the layer carries a small part of q the closure is past its use (docs/continuum.md).
void capped_closure_warning(const LayerPhysics& physics, const Grid& grid, const std::vector<double>& h,
                            std::vector<std::string>& warnings) {
  int capped = 0;
  double s_from = 0.0, s_to = 0.0, least = 1.0;
  for (int i = 0; i < grid.nodes(); ++i) {
    const auto carried = physics.capped_flux_fraction(grid.s(i), h[i]);
    if (!carried) continue;
    if (capped++ == 0) s_from = grid.s(i);
    s_to = grid.s(i);
    least = std::min(least, *carried);
  }
  if (capped == 0) return;
  std::ostringstream msg;
  msg << "at " << capped << " of " << grid.nodes() << " nodes (s = " << s_from << " .. " << s_to
      << " m) the basal friction is held at its limit ratio, where the uniform-layer profile carries as "
         "little as "
      << std::setprecision(2) << 100.0 * least
      << " % of the bed's flux: u_surface and plug_depth there come from that "
      << "profile (u_surface can fall below u_mean); h is little affected where the share is near 100 %";
  warnings.push_back(msg.str());
}

}  // namespace

std::vector<double> march(const LayerPhysics& physics, const Grid& grid, SourceScheme scheme,
                          double h_inlet) {
  std::vector<double> h(grid.nodes());
  h[0] = h_inlet;
  double F_up = physics.momentum_flux(grid.s0, h_inlet), S_up = physics.source(grid.s0, h_inlet);
  for (int i = 1; i < grid.nodes(); ++i) {
    const double s = grid.s(i);
    const auto row = [&](double hi) {
      return momentum_row(physics.momentum_flux(s, hi), F_up, physics.source(s, hi), S_up, grid.ds, scheme);
    };
    h[i] = root_near(row, grid.h_lower[i], grid.h_upper[i], h[i - 1]);
    F_up = physics.momentum_flux(s, h[i]);
    S_up = physics.source(s, h[i]);
  }
  return h;
}

Grid make_grid(const LayerProblem& problem) {
  const LayerPhysics target(problem, 1.0, 0.0);
  const double L = target.bed().geometry.half_length, eps = problem.upstream_offset;
  double s_first = -(1.0 - eps) * L;
  const double s_last = (1.0 - eps) * L;
  check_lower_bound_fits(target, s_last);
  Inlet inlet = Inlet::local_equilibrium;
  if (const auto failure = target.equilibrium_failure(s_first)) {
    if (*failure == EquilibriumFailure::too_steep && problem.inertia && problem.chi > 0.0) {
      inlet = Inlet::from_rest;
    } else {
      s_first = first_equilibrium_station(target, s_first, problem) + eps * L;
    }
  }
  Grid grid{s_first, (s_last - s_first) / problem.cells, problem.cells, {}, {}, inlet};
  for (int i = 0; i < grid.nodes(); ++i) {
    grid.h_lower.push_back(target.h_min());
    grid.h_upper.push_back(target.upper_bound(grid.s(i)));
  }
  return grid;
}

std::optional<double> inlet_thickness(const LayerPhysics& physics, const Grid& grid) {
  if (grid.inlet == Inlet::from_rest) {
    if (physics.chi() > 0.0) return grid.h_upper[0];
    return std::nullopt;
  }
  const auto eq = physics.equilibrium(grid.s0);
  if (eq.failure) return std::nullopt;
  return eq.h;
}

std::vector<double> local_equilibrium_profile(const LayerPhysics& physics, const Grid& grid) {
  std::vector<double> h(grid.nodes());
  for (int i = 0; i < grid.nodes(); ++i) {
    const auto eq = physics.equilibrium(grid.s(i));
    h[i] = eq.h;
    // Near the toe a cohesive layer can have no equilibrium: it stops (upper bound).
    if (eq.failure) h[i] = *eq.failure == EquilibriumFailure::too_shallow ? grid.h_upper[i] : grid.h_lower[i];
  }
  return h;
}

ProfilePeak profile_peak(const Grid& grid, const std::vector<double>& h) {
  const auto k = static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
  ProfilePeak peak{h[k], grid.s(k)};
  if (k > 0 && k < grid.cells) {
    const double curvature = h[k - 1] - 2.0 * h[k] + h[k + 1];
    if (curvature < 0.0) {
      const double offset = 0.5 * (h[k - 1] - h[k + 1]) / curvature;
      peak.h_max = h[k] - 0.25 * (h[k - 1] - h[k + 1]) * offset;
      peak.s_at_h_max = grid.s(k) + offset * grid.ds;
    }
  }
  return peak;
}

LayerSolution describe_profile(const LayerProblem& problem, const Grid& grid, const std::vector<double>& h) {
  const LayerPhysics physics(problem, 1.0, problem.inertia ? problem.chi : 0.0);
  LayerSolution out;
  out.s_start = grid.s0;
  for (int i = 0; i < grid.nodes(); ++i) {
    const double s = grid.s(i);
    out.s.push_back(s);
    out.h.push_back(h[i]);
    out.u_mean.push_back(physics.flux(s, h[i]) / h[i]);
    const auto node = physics.surface_and_plug(s, h[i]);
    out.u_surface.push_back(node.surface_velocity);
    out.plug_depth.push_back(node.plug_depth);
  }
  const auto peak = profile_peak(grid, h);
  out.h_max = peak.h_max;
  out.s_at_h_max = peak.s_at_h_max;
  capped_closure_warning(physics, grid, h, out.warnings);
  return out;
}

LayerSolution solve_with_continuation(const LayerProblem& problem, const Grid& grid,
                                      const StageFunction& stage) {
  LayerSolution out;
  Continuation c{problem, grid, stage, out, {}, {}};
  const double chi_target = problem.inertia ? problem.chi : 0.0;
  bool solved = problem.initial_guess == InitialGuess::marching && c.run(chi_target, 1.0, true);
  const StageResult direct = c.last;
  if (!solved && has_cohesion(problem)) {
    try {  // dry first where the dry layer exists at this theta, then switch cohesion on
      solved = c.path(0.0, chi_target);
    } catch (const RunError&) {
      solved = false;
    }
  }
  if (!solved) solved = c.path(1.0, chi_target);
  if (!solved) {
    std::ostringstream msg;
    msg << "SNES did not converge at chi = " << c.failed_chi << ", cohesion fraction " << c.failed_fraction
        << " of the target: " << c.last.reason;
    if (problem.initial_guess == InitialGuess::marching)
      msg << " (from the marched guess: " << direct.reason << ")";
    throw RunError(msg.str());
  }
  check_layer_flows(problem, grid, c.h);
  check_lower_bound_inactive(problem, grid, c.h);
  LayerSolution result = describe_profile(problem, grid, c.h);
  result.inlet_from_rest = grid.inlet == Inlet::from_rest;
  if (result.inlet_from_rest && LayerPhysics(problem, 1.0, 0.0).equilibrium_failure(0.0))
    result.warnings.push_back(
        "no thin layer is in local equilibrium even at the centre: the layer accelerates along its whole "
        "length and only its momentum sets h_max (a slope this steep is near cascading; compare with the "
        "DEM)");
  result.converged = true;
  result.snes_iterations = out.snes_iterations;
  result.residual_norm_initial = c.last.residual_norm_initial;
  result.residual_norm_final = c.last.residual_norm_final;
  result.converged_reason = c.last.reason;
  result.steps = out.steps;
  return result;
}

}  // namespace grainbridge::continuum
