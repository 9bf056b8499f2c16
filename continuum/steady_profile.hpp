#pragma once
// Solver-independent parts of the steady drum layer solve: the grid (where the layer can start),
// the continuation path (local equilibrium -> inertia -> cohesion) and the reported profile.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "continuum/drum_layer_model.hpp"
#include "continuum/layer_physics.hpp"

namespace grainbridge::continuum {

// The upstream condition h(s_0): the local-equilibrium thickness where one exists, or, on a slope
// too steep for any thin layer there (tan theta > mu_2 where the sidewalls hold little), a layer
// born from rest at the closing thickness (q = 0) that the inertial term accelerates downslope.
enum class Inlet { local_equilibrium, from_rest };

struct Grid {
  double s0 = 0.0;
  double ds = 0.0;
  int cells = 0;
  std::vector<double> h_lower, h_upper;  // bounds per node
  Inlet inlet = Inlet::local_equilibrium;
  int nodes() const { return cells + 1; }
  double s(int i) const { return s0 + i * ds; }
};

// Nodes from s_0 = -(1 - epsilon) L to +(1 - epsilon) L. Near the upper end, where the bed feeds
// little, a cohesive layer may have no local equilibrium (its plug is thicker than the flux allows):
// the grid then starts epsilon L below the first station where an equilibrium exists (RunError if
// there is none at the centre). On a slope steeper than atan(mu_2) the inertial model keeps s_0 and
// starts from rest (Inlet::from_rest); without inertia it shifts the start as for cohesion.
Grid make_grid(const LayerProblem& problem);

// h(s_0) for the physics of one continuation stage, or nullopt when that stage has no upstream
// condition (local equilibrium missing, or a from-rest inlet without inertia).
std::optional<double> inlet_thickness(const LayerPhysics& physics, const Grid& grid);

// Row i >= 1 of the discrete momentum balance (docs/continuum.md, "What is solved") from the node terms F and
// S, signed so that it increases with its own h_i (dF/dh < 0, dS/dh > 0), as the variational inequality
// solver expects: at a bound the row then says which way the layer wants to go.
inline double momentum_row(double F, double F_up, double S, double S_up, double ds, SourceScheme scheme) {
  const double source = scheme == SourceScheme::trapezoid ? 0.5 * (S + S_up) : S;
  return source - (F - F_up) / ds;
}

// The discrete equations are lower bidiagonal and each row increases monotonically in its own h_i,
// so marching from the upstream node solves them exactly, one bracketed scalar root per node; a
// row without a root in the bounds (a layer that stops near the toe) takes the nearer bound.
std::vector<double> march(const LayerPhysics& physics, const Grid& grid, SourceScheme scheme, double h_inlet);

struct StageResult {
  bool converged = false;
  std::string reason;
  int iterations = 0;
  double residual_norm_initial = 0.0;
  double residual_norm_final = 0.0;
  std::vector<double> h;
};

// Solves one continuation stage from `guess` with upstream value h_inlet.
using StageFunction =
    std::function<StageResult(const LayerPhysics& physics, const std::vector<double>& guess, double h_inlet)>;

LayerSolution solve_with_continuation(const LayerProblem& problem, const Grid& grid,
                                      const StageFunction& stage);

// The largest thickness of a profile h on the grid, by parabolic interpolation about the largest node.
struct ProfilePeak {
  double h_max = 0.0;
  double s_at_h_max = 0.0;
};
ProfilePeak profile_peak(const Grid& grid, const std::vector<double>& h);

// The reported fields for a profile h on the grid (velocities, plug, h_max by parabolic
// interpolation about the largest node).
LayerSolution describe_profile(const LayerProblem& problem, const Grid& grid, const std::vector<double>& h);

// Pointwise local-equilibrium thickness on every node; a bound where none exists (see 5.6).
std::vector<double> local_equilibrium_profile(const LayerPhysics& physics, const Grid& grid);

}  // namespace grainbridge::continuum
