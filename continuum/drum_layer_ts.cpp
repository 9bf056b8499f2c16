/* Transient thin-layer model of the drum's flowing layer (upscaling.md 5.8, 6.5), relaxed to its
   steady state with PETSc TS.

   Unknowns h (thickness) and m = h u_mean (volume flux) on the nodes of a 1D DMDA with dof 2:
       dh/dt + dm/ds = E,                 E = dq/ds along h(s), q = q(s, h) of the rigid bed (5.2),
       dm/dt + d(chi m^2 / h)/ds = g h cos(theta) [tan(theta) - T_b(m, h) - mu_w h / W].
   Upwind differences in +s (information travels downslope), the exchange term in the discrete
   form E_{i-1/2} = [q(s_i, h_i) - q(s_{i-1}, h_{i-1})] / ds, so that the steady state is m_i = q_i
   and the momentum rows are exactly the steady SNES rows (6.2): the relaxed profile must equal the
   SNES one (test D-6). Node 0 is algebraic: h_0 = h_eq(s_0), m_0 = q(s_0, h_0).
   Time stepping: fully implicit ARKIMEX with adaptive steps (-ts_adapt_type basic), Jacobian by
   coloured finite differences; it stops when max |dh/dt| dt / h < tolerance.
   Start: the local-equilibrium profile with m = q.
*/
#include <petscdmda.h>
#include <petscts.h>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/layer_physics.hpp"
#include "continuum/petsc_session.hpp"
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
  Vec previous = nullptr;
  double previous_time = 0.0;
};

PetscErrorCode FormIFunctionLocal(DMDALocalInfo* info, PetscReal, Field* u, Field* udot, Field* f, void* ptr) {
  PetscFunctionBeginUser;
  const auto* ctx = static_cast<TsCtx*>(ptr);
  const LayerPhysics& physics = *ctx->physics;
  const double ds = ctx->grid->ds;
  const auto node = [&](PetscInt i) {
    const double s = ctx->grid->s(static_cast<int>(i)), h = u[i].h, m = u[i].m;
    struct {
      double q, F, S;
    } terms{physics.flux(s, h), physics.chi() * m * m / h, physics.source_for_flux(m, h)};
    return terms;
  };
  for (PetscInt i = std::max<PetscInt>(info->xs - 1, 0); i < info->xs + info->xm; ++i) {
    if (!(u[i].h > 0.0)) {  // a step that empties a node is rejected and retried smaller
      SNES snes = nullptr;
      PetscCall(DMGetApplicationContext(info->da, &snes));
      PetscCall(SNESSetFunctionDomainError(snes));
      PetscFunctionReturn(0);
    }
  }
  for (PetscInt i = info->xs; i < info->xs + info->xm; ++i) {
    const auto here = node(i);
    if (i == 0) {
      f[0].h = u[0].h - ctx->h_inlet;
      f[0].m = u[0].m - here.q;
      continue;
    }
    const auto up = node(i - 1);
    f[i].h = udot[i].h + ((u[i].m - u[i - 1].m) - (here.q - up.q)) / ds;
    f[i].m = udot[i].m - momentum_row(here.F, up.F, here.S, up.S, ds, ctx->scheme);
  }
  PetscFunctionReturn(0);
}

// Steady when max |dh/dt| dt / h over the grid falls below the tolerance (6.5).
PetscErrorCode StopWhenSteady(TS ts) {
  PetscFunctionBeginUser;
  TsCtx* ctx = nullptr;
  PetscCall(TSGetApplicationContext(ts, &ctx));
  PetscReal time = 0.0;
  PetscCall(TSGetTime(ts, &time));
  if (!(time > ctx->previous_time)) PetscFunctionReturn(0);  // no accepted progress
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
  if (change < ctx->tolerance) PetscCall(TSSetConvergedReason(ts, TS_CONVERGED_USER));
  PetscFunctionReturn(0);
}

PetscErrorCode Relax(const LayerPhysics& physics, const Grid& grid, double h_inlet, SourceScheme scheme,
                     double tolerance, std::vector<double>& h, int& steps, TSConvergedReason& reason) {
  PetscFunctionBeginUser;
  TsCtx ctx{&physics, &grid, h_inlet, scheme, tolerance, nullptr, 0.0};
  DM da = nullptr;
  TS ts = nullptr;
  Vec x = nullptr;
  Mat J = nullptr;
  PetscCall(DMDACreate1d(PETSC_COMM_SELF, DM_BOUNDARY_NONE, grid.nodes(), 2, 1, nullptr, &da));
  PetscCall(DMSetFromOptions(da));
  PetscCall(DMSetUp(da));
  PetscCall(TSCreate(PETSC_COMM_SELF, &ts));
  PetscCall(TSSetDM(ts, da));
  PetscCall(TSSetApplicationContext(ts, &ctx));
  PetscCall(DMDATSSetIFunctionLocal(da, INSERT_VALUES, reinterpret_cast<DMDATSIFunctionLocal>(FormIFunctionLocal),
                                    &ctx));
  PetscCall(DMCreateMatrix(da, &J));
  SNES snes = nullptr;
  PetscCall(TSGetSNES(ts, &snes));
  PetscCall(DMSetApplicationContext(da, snes));
  PetscCall(TSSetMaxSNESFailures(ts, -1));
  // No step-length test: a stage that barely moves must still satisfy its residual.
  PetscCall(SNESSetTolerances(snes, 1e-12, 1e-10, 0.0, 50, 10000));
  PetscCall(SNESSetJacobian(snes, J, J, SNESComputeJacobianDefaultColor, nullptr));
  PetscCall(TSSetType(ts, TSARKIMEX));
  PetscCall(TSARKIMEXSetFullyImplicit(ts, PETSC_TRUE));
  PetscCall(TSSetTimeStep(ts, 1e-4));
  PetscCall(TSSetMaxTime(ts, 1e6));
  PetscCall(TSSetMaxSteps(ts, 100000));
  PetscCall(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_STEPOVER));
  PetscCall(TSSetTolerances(ts, 1e-7, nullptr, 1e-5, nullptr));
  PetscCall(TSSetPostStep(ts, StopWhenSteady));
  PetscCall(TSSetFromOptions(ts));
  PetscCall(DMCreateGlobalVector(da, &x));
  Field* u = nullptr;
  PetscCall(DMDAVecGetArray(da, x, &u));
  for (int i = 0; i < grid.nodes(); ++i) u[i] = {h[i], physics.flux(grid.s(i), h[i])};
  PetscCall(DMDAVecRestoreArray(da, x, &u));
  PetscCall(VecDuplicate(x, &ctx.previous));
  PetscCall(VecCopy(x, ctx.previous));
  PetscCall(TSSolve(ts, x));
  PetscCall(TSGetConvergedReason(ts, &reason));
  PetscInt n = 0;
  PetscCall(TSGetStepNumber(ts, &n));
  steps = static_cast<int>(n);
  PetscCall(DMDAVecGetArray(da, x, &u));
  for (int i = 0; i < grid.nodes(); ++i) h[i] = u[i].h;
  PetscCall(DMDAVecRestoreArray(da, x, &u));
  PetscCall(VecDestroy(&ctx.previous));
  PetscCall(VecDestroy(&x));
  PetscCall(MatDestroy(&J));
  PetscCall(TSDestroy(&ts));
  PetscCall(DMDestroy(&da));
  PetscFunctionReturn(0);
}

}  // namespace

LayerSolution DrumLayerModel::relax(const LayerProblem& problem, double tolerance) const {
  ensure_petsc(options_);
  const Grid grid = make_grid(problem);
  const LayerPhysics physics(problem, 1.0, problem.inertia ? problem.chi : 0.0);
  const auto inlet = physics.equilibrium(grid.s0);
  if (inlet.failure) throw RunError(equilibrium_failure_message(*inlet.failure, problem, grid.s0));
  std::vector<double> h = local_equilibrium_profile(physics, grid);
  int steps = 0;
  TSConvergedReason reason = TS_CONVERGED_ITERATING;
  if (const PetscErrorCode code = Relax(physics, grid, inlet.h, problem.scheme, tolerance, h, steps, reason)) {
    const char* text = nullptr;
    PetscErrorMessage(code, &text, nullptr);
    throw RunError(std::string("PETSc failed in TSSolve: ") + (text ? text : "unknown error"));
  }
  if (reason != TS_CONVERGED_USER)
    throw RunError(std::string("TS did not reach a steady state: ") + TSConvergedReasons[reason]);
  LayerSolution out = describe_profile(problem, grid, h);
  out.converged = true;
  out.converged_reason = "steady (TS, " + std::to_string(steps) + " steps)";
  return out;
}

}  // namespace grainbridge::continuum
