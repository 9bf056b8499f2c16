/* Transient thin-layer model of the drum's flowing layer (docs/continuum.md, "What is solved"), relaxed to
   its steady state with PETSc TS.

   Unknowns h (thickness) and m = h u_mean (volume flux) on the nodes of a 1D DMDA with dof 2:
       dh/dt + dm/ds = E,                 E = dq/ds along h(s), q = q(s, h) of the rigid bed,
       dm/dt + d(chi m^2 / h)/ds = g h cos(theta) [tan(theta) - T_b(m, h) - mu_w h / W].
   Upwind differences in +s (information travels downslope), the exchange term in the discrete
   form E_{i-1/2} = [q(s_i, h_i) - q(s_{i-1}, h_{i-1})] / ds, so that the steady state is m_i = q_i
   and the momentum rows are exactly the steady SNES rows, with the same scaling (g d).
   Node 0 is algebraic: h_0 = h_eq(s_0), m_0 = q(s_0, h_0).

   Why the relaxation used to stall. From the local-equilibrium profile the inertia term moves
   flux downslope faster than the bed feeds the lower half: the true trajectory (checked with
   fixed steps of 1e-4 and 1e-5 s) drains the toe, which reaches h_min near t = 0.16 s (zero
   near 0.17 s without bounds), before the layer refills towards the steady profile. Without
   bounds the stages then step to h <= 0 and every step is rejected. Three changes:
   * Positivity: the stages are solved with the VI solver and the bounds of the steady solve
     (TSVISetVariableBounds; h_min <= h <= h_upper), and m >= 0. The slot of h_i carries the mass
     row i, so a node held at h_min keeps its momentum balance and the bound acts as a mass
     source, with the sign the VI admits (the node would otherwise thin). The closure T_b(m <= 0)
     is the stop ratio, a friction that does not reverse, so without m >= 0 a stopped cohesive
     node (q = 0 at its closing thickness) runs away to m -> -inf; with it the bound is static
     friction, and the node stays at rest while its momentum row says friction wins.
     Off the bounds the SNES steady solution with m = q is an exact fixed point of these
     semi-discrete equations (relaxing from it returns it after one step). At a node the SNES
     holds at a bound it is not: there the SNES keeps m = q and drops the momentum row instead (a
     momentum reaction); in the transient that pairing makes a node at h_min carry the whole bed
     flux at metres per second, and the steps collapse. At the last node (the toe, where the SNES
     bound is usually active) the two agree in h.
   * Integrator: backward Euler with adaptive steps (-ts_adapt_type basic). ARKIMEX type 3 was
     tried on these rows: it left the converged fixed-step trajectory within milliseconds and its
     steps stayed near 1e-5 s. Backward Euler is L-stable, keeps every step inside the bounds, and
     at large steps becomes Newton on the steady rows.
   * Step control on h only: where a node meets a bound its rates jump (the interface stops
     inelastically), which no step size resolves; with m in the error norm the D-6 case takes
     1012 steps instead of 42 (and with the other pairing above the steps fell to round-off).
   Jacobian analytic, lower block bidiagonal (dS/dh and dS/dm by central differences of S at each
   node); -snes_fd_color replaces it. It stops when max |dh/dt| dt / h < tolerance, over a
   step at least as long as the time run before it, so that a short step cannot fake it.
*/
#include <petscdmda.h>
#include <petscts.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/layer_physics.hpp"
#include "continuum/petsc_session.hpp"
#include "continuum/petsc_support.hpp"
#include "continuum/steady_profile.hpp"

namespace grainbridge::continuum {
namespace {

struct Field {
  PetscScalar h, m;
};

struct TsCtx {
  const LayerPhysics* physics = nullptr;
  const Grid* grid = nullptr;
  double h_inlet = 0.0;
  SourceScheme scheme = SourceScheme::trapezoid;
  double tolerance = 1e-10;
  double length_scale = 1.0;    // d (node 0, as in the SNES)
  double momentum_scale = 1.0;  // g d: the momentum rows are the SNES rows
  double mass_scale = 1.0;      // omega d
  double flux_scale = 1.0;      // omega d ds (node 0)
  Vec previous = nullptr;
  double previous_time = 0.0;
};

// Node terms of the momentum row: F = chi m^2 / h and S(m, h), and what the mass row needs, q(s, h).
struct NodeTerms {
  double q, F, S;
};

NodeTerms node_terms(const LayerPhysics& physics, double s, double h, double m) {
  return {physics.flux(s, h), physics.chi() * m * m / h, physics.source_for_flux(m, h)};
}

// Their slopes in h and m at one node.
struct NodeSlopes {
  double q_h, F_h, F_m, S_h, S_m;
};

NodeSlopes node_slopes(const LayerPhysics& physics, double s, double h, double m) {
  const double chi = physics.chi(), dh = 1e-6 * h;
  const double dm = 1e-6 * std::max(std::abs(m), 1e-3 * physics.flux(0.0, 0.0));
  return {physics.bed().layer_flux_dh(s, h), -chi * m * m / (h * h), 2.0 * chi * m / h,
          (physics.source_for_flux(m, h + dh) - physics.source_for_flux(m, h - dh)) / (2.0 * dh),
          (physics.source_for_flux(m + dm, h) - physics.source_for_flux(m - dm, h)) / (2.0 * dm)};
}

PetscErrorCode FormIFunctionLocal(DMDALocalInfo* info, PetscReal, Field* u, Field* udot, Field* f,
                                  void* ptr) {
  PetscFunctionBeginUser;
  const auto* ctx = static_cast<TsCtx*>(ptr);
  const LayerPhysics& physics = *ctx->physics;
  const Grid& grid = *ctx->grid;
  for (PetscInt i = std::max<PetscInt>(info->xs - 1, 0); i < info->xs + info->xm; ++i) {
    if (!(u[i].h > 0.0) || !std::isfinite(u[i].m)) {  // outside the bounds: rejected, retried smaller
      PetscCall(FlagDomainError(info->da));
      PetscFunctionReturn(0);
    }
  }
  NodeTerms up{};
  if (info->xs > 0) up = node_terms(physics, grid.s(info->xs - 1), u[info->xs - 1].h, u[info->xs - 1].m);
  for (PetscInt i = info->xs; i < info->xs + info->xm; ++i) {
    const NodeTerms here = node_terms(physics, grid.s(static_cast<int>(i)), u[i].h, u[i].m);
    if (i == 0) {
      f[0].h = (u[0].h - ctx->h_inlet) / ctx->length_scale;
      f[0].m = (u[0].m - here.q) / ctx->flux_scale;
    } else {
      f[i].h = (udot[i].h + ((u[i].m - u[i - 1].m) - (here.q - up.q)) / grid.ds) / ctx->mass_scale;
      f[i].m =
          (udot[i].m - momentum_row(here.F, up.F, here.S, up.S, grid.ds, ctx->scheme)) / ctx->momentum_scale;
    }
    up = here;
    if (!std::isfinite(f[i].h) || !std::isfinite(f[i].m)) {
      PetscCall(FlagDomainError(info->da));
      PetscFunctionReturn(0);
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode FormIJacobianLocal(DMDALocalInfo* info, PetscReal, Field* u, Field*, PetscReal shift, Mat J,
                                  Mat P, void* ptr) {
  PetscFunctionBeginUser;
  const auto* ctx = static_cast<TsCtx*>(ptr);
  const LayerPhysics& physics = *ctx->physics;
  const Grid& grid = *ctx->grid;
  const double ds = grid.ds, weight = ctx->scheme == SourceScheme::trapezoid ? 0.5 : 1.0;
  const double ms = ctx->momentum_scale, cs = ctx->mass_scale;
  NodeSlopes up{};
  if (info->xs > 0) up = node_slopes(physics, grid.s(info->xs - 1), u[info->xs - 1].h, u[info->xs - 1].m);
  for (PetscInt i = info->xs; i < info->xs + info->xm; ++i) {
    const NodeSlopes here = node_slopes(physics, grid.s(static_cast<int>(i)), u[i].h, u[i].m);
    MatStencil row_h{}, row_m{};
    row_h.i = row_m.i = i;
    row_h.c = 0;
    row_m.c = 1;
    if (i == 0) {
      MatStencil cols[2]{};
      cols[0].i = cols[1].i = 0;
      cols[1].c = 1;
      const PetscScalar h_row[2] = {1.0 / ctx->length_scale, 0.0};
      const PetscScalar m_row[2] = {-here.q_h / ctx->flux_scale, 1.0 / ctx->flux_scale};
      PetscCall(MatSetValuesStencil(P, 1, &row_h, 2, cols, h_row, INSERT_VALUES));
      PetscCall(MatSetValuesStencil(P, 1, &row_m, 2, cols, m_row, INSERT_VALUES));
    } else {
      MatStencil cols[4]{};
      cols[0].i = cols[1].i = i - 1;
      cols[2].i = cols[3].i = i;
      cols[1].c = cols[3].c = 1;
      // Slot h: dh_i/dt + [(m_i - m_{i-1}) - (q_i - q_{i-1})] / ds.
      const PetscScalar h_row[4] = {up.q_h / ds / cs, -1.0 / ds / cs, (shift - here.q_h / ds) / cs,
                                    1.0 / ds / cs};
      // Slot m: dm_i/dt - momentum_row, momentum_row = w S_i + (1 - w) S_{i-1} - (F_i - F_{i-1}) / ds.
      const PetscScalar m_row[4] = {
          -((1.0 - weight) * up.S_h + up.F_h / ds) / ms, -((1.0 - weight) * up.S_m + up.F_m / ds) / ms,
          (here.F_h / ds - weight * here.S_h) / ms, (shift + here.F_m / ds - weight * here.S_m) / ms};
      PetscCall(MatSetValuesStencil(P, 1, &row_h, 4, cols, h_row, INSERT_VALUES));
      PetscCall(MatSetValuesStencil(P, 1, &row_m, 4, cols, m_row, INSERT_VALUES));
    }
    up = here;
  }
  PetscCall(assemble_jacobian(J, P));
  PetscFunctionReturn(0);
}

// Steady when max |dh/dt| dt / h over the grid falls below the tolerance, over a step at
// least as long as the time run before it (short steps say nothing about the steady state).
PetscErrorCode StopWhenSteady(TS ts) {
  PetscFunctionBeginUser;
  TsCtx* ctx = nullptr;
  PetscCall(TSGetApplicationContext(ts, &ctx));
  PetscReal time = 0.0;
  PetscCall(TSGetTime(ts, &time));
  if (!(time > ctx->previous_time)) PetscFunctionReturn(0);  // no accepted progress
  const double step = time - ctx->previous_time;
  ctx->previous_time = time;
  Vec x = nullptr;
  PetscCall(TSGetSolution(ts, &x));
  const PetscScalar *now = nullptr, *before = nullptr;
  PetscInt n = 0;
  PetscCall(VecGetLocalSize(x, &n));
  PetscCall(VecGetArrayRead(x, &now));
  PetscCall(VecGetArrayRead(ctx->previous, &before));
  double change = 0.0;
  for (PetscInt k = 0; k < n; k += 2) change = std::max(change, std::abs(now[k] - before[k]) / now[k]);
  PetscCall(VecRestoreArrayRead(ctx->previous, &before));
  PetscCall(VecRestoreArrayRead(x, &now));
  PetscCall(VecCopy(x, ctx->previous));
  if (change < ctx->tolerance && step >= 0.5 * time) PetscCall(TSSetConvergedReason(ts, TS_CONVERGED_USER));
  PetscFunctionReturn(0);
}

struct RelaxResult {
  int steps = 0;
  TSConvergedReason reason = TS_CONVERGED_ITERATING;
  double time = 0.0;
};

PetscErrorCode Relax(const LayerPhysics& physics, const Grid& grid, double h_inlet, SourceScheme scheme,
                     double tolerance, std::vector<double>& h, RelaxResult& result) {
  PetscFunctionBeginUser;
  const LayerProblem& problem = physics.problem();
  const double d = problem.grains.diameter;
  TsCtx ctx{&physics,
            &grid,
            h_inlet,
            scheme,
            tolerance,
            d,
            problem.gravity * d,
            problem.omega * d,
            problem.omega * d * grid.ds,
            nullptr,
            0.0};
  DM da = nullptr;
  TS ts = nullptr;
  Vec x = nullptr, lower = nullptr, upper = nullptr;
  PetscCall(DMDACreate1d(PETSC_COMM_SELF, DM_BOUNDARY_NONE, grid.nodes(), 2, 1, nullptr, &da));
  PetscCall(DMSetFromOptions(da));
  PetscCall(DMSetUp(da));
  PetscCall(TSCreate(PETSC_COMM_SELF, &ts));
  PetscCall(TSSetDM(ts, da));
  PetscCall(TSSetApplicationContext(ts, &ctx));
  PetscCall(DMDATSSetIFunctionLocal(da, INSERT_VALUES,
                                    reinterpret_cast<DMDATSIFunctionLocal>(FormIFunctionLocal), &ctx));
  PetscCall(DMDATSSetIJacobianLocal(da, reinterpret_cast<DMDATSIJacobianLocal>(FormIJacobianLocal), &ctx));
  SNES snes = nullptr;
  PetscCall(TSGetSNES(ts, &snes));
  PetscCall(DMSetApplicationContext(da, snes));
  PetscCall(SNESSetType(snes, SNESVINEWTONRSLS));
  PetscCall(TSSetMaxSNESFailures(ts, -1));
  // Rows are dimensionless as in the steady solve, with its round-off allowance (sqrt(N)); no
  // step-length test: a stage that barely moves must still satisfy its residual.
  PetscCall(
      SNESSetTolerances(snes, 1e-10 * std::sqrt(static_cast<double>(grid.nodes())), 1e-10, 0.0, 50, 10000));
  PetscCall(use_backtracking_newton_with_lu(snes));
  PetscCall(TSSetType(ts, TSBEULER));
  TSAdapt adapt = nullptr;
  PetscCall(TSGetAdapt(ts, &adapt));
  PetscCall(TSAdaptSetType(adapt, TSADAPTBASIC));
  PetscCall(TSSetTimeStep(ts, 1e-4));
  PetscCall(TSSetMaxTime(ts, 1e6));
  PetscCall(TSSetMaxSteps(ts, 100000));
  PetscCall(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_STEPOVER));
  PetscCall(TSSetPostStep(ts, StopWhenSteady));
  PetscCall(DMCreateGlobalVector(da, &x));
  PetscCall(VecDuplicate(x, &lower));
  PetscCall(VecDuplicate(x, &upper));
  Field *u = nullptr, *lo = nullptr, *hi = nullptr;
  PetscCall(DMDAVecGetArray(da, x, &u));
  PetscCall(DMDAVecGetArray(da, lower, &lo));
  PetscCall(DMDAVecGetArray(da, upper, &hi));
  for (int i = 0; i < grid.nodes(); ++i) {
    u[i] = {h[i], physics.flux(grid.s(i), h[i])};
    lo[i] = {grid.h_lower[i], 0.0};  // no uphill flux: at m = 0 the VI is static (Coulomb) friction
    hi[i] = {grid.h_upper[i], PETSC_INFINITY};
  }
  PetscCall(DMDAVecRestoreArray(da, upper, &hi));
  PetscCall(DMDAVecRestoreArray(da, lower, &lo));
  PetscCall(DMDAVecRestoreArray(da, x, &u));
  PetscCall(TSVISetVariableBounds(ts, lower, upper));
  PetscCall(TSSetFromOptions(ts));
  PetscCall(VecDuplicate(x, &ctx.previous));
  PetscCall(VecCopy(x, ctx.previous));
  PetscCall(TSSolve(ts, x));
  PetscCall(TSGetConvergedReason(ts, &result.reason));
  PetscInt n = 0;
  PetscCall(TSGetStepNumber(ts, &n));
  result.steps = static_cast<int>(n);
  PetscReal time = 0.0;
  PetscCall(TSGetTime(ts, &time));
  result.time = time;
  PetscCall(DMDAVecGetArray(da, x, &u));
  for (int i = 0; i < grid.nodes(); ++i) h[i] = u[i].h;
  PetscCall(DMDAVecRestoreArray(da, x, &u));
  PetscCall(VecDestroy(&ctx.previous));
  PetscCall(VecDestroy(&upper));
  PetscCall(VecDestroy(&lower));
  PetscCall(VecDestroy(&x));
  PetscCall(TSDestroy(&ts));
  PetscCall(DMDestroy(&da));
  PetscFunctionReturn(0);
}

}  // namespace

LayerSolution DrumLayerModel::relax(const LayerProblem& problem, double tolerance,
                                    const std::vector<double>& start) const {
  ensure_petsc(options_);
  const Grid grid = make_grid(problem);
  const LayerPhysics physics(problem, 1.0, problem.inertia ? problem.chi : 0.0);
  const auto inlet = inlet_thickness(physics, grid);
  if (!inlet)
    throw RunError(equilibrium_failure_message(
        physics.equilibrium_failure(grid.s0).value_or(EquilibriumFailure::too_steep), problem, grid.s0));
  const double h_inlet = *inlet;
  if (!start.empty() && start.size() != static_cast<std::size_t>(grid.nodes()))
    throw InputError("relax: the starting profile has " + std::to_string(start.size()) + " nodes, the grid " +
                     std::to_string(grid.nodes()));
  std::vector<double> h = start.empty() ? local_equilibrium_profile(physics, grid) : start;
  for (int i = 0; i < grid.nodes(); ++i) h[i] = std::clamp(h[i], grid.h_lower[i], grid.h_upper[i]);
  RelaxResult result;
  check_petsc(Relax(physics, grid, h_inlet, problem.scheme, tolerance, h, result), "TSSolve");
  if (result.reason != TS_CONVERGED_USER)
    throw RunError(std::string("TS did not reach a steady state: ") + TSConvergedReasons[result.reason]);
  LayerSolution out = describe_profile(problem, grid, h);
  out.converged = true;
  out.snes_iterations = 0;
  out.converged_reason =
      "steady (TS, " + std::to_string(result.steps) + " steps to t = " + std::to_string(result.time) + " s)";
  return out;
}

}  // namespace grainbridge::continuum
