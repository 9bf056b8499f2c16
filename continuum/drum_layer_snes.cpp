/* Steady thin-layer model of the flowing layer in a rotating drum (docs/continuum.md, "What is solved").

   Equation, s from the upper end towards the toe, h(s) the layer thickness:
       d/ds ( chi q^2 / h ) = g h cos(theta) [ tan(theta) - T_b(q, h) - mu_w h / W ],
       q = q(s, h) = phi_b omega (L^2 - s^2 - 2 a h - h^2) / (2 phi_l)     (rigid bed).
   Boundary condition: one upstream condition, h(s_0) = h_eq(s_0), the local-equilibrium thickness
   (deviations decay downslope), or, where the slope is too steep for any thin layer there, the
   closing thickness: the layer is born from rest and accelerates (steady_profile.hpp, Inlet);
   nothing is imposed at the toe.
   Discretisation on the nodes s_i = s_0 + i ds, i = 0..N, of a 1D DMDA (dof 1, stencil width 1):
       R_0 = (h_0 - h_eq(s_0)) / d,
       R_i = ( S_{i-1/2} - [F(s_i, h_i) - F(s_{i-1}, h_{i-1})] / ds ) / (g d),   F = chi q^2 / h,
       S_{i-1/2} = (S_i + S_{i-1}) / 2 (trapezoid) or S_i (implicit Euler).
   With chi = 0 every row is the local-equilibrium equation S_i = 0 (a diagonal system).
   Positivity: variational-inequality bounds h_min <= h_i < closing thickness (q > 0) with
   SNESVINEWTONRSLS. Jacobian, lower bidiagonal: dF/dh = chi (2 q dq/dh / h - q^2 / h^2) exact,
   dS/dh by a central difference of S at each node; -snes_fd_color replaces it by coloured finite
   differences of the whole residual. Continuation: local
   equilibrium first, then chi 0 -> target, then cohesion 0 -> target; a failed step is halved.
   Every PETSc default can be overridden from the options database (-snes_type, -snes_monitor ...).
*/
#include <petscdmda.h>
#include <petscsnes.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/layer_physics.hpp"
#include "continuum/petsc_session.hpp"
#include "continuum/petsc_support.hpp"
#include "continuum/steady_profile.hpp"

namespace grainbridge::continuum {
namespace {

struct AppCtx {
  const LayerPhysics* physics = nullptr;
  double s0 = 0.0;
  double ds = 0.0;
  double h_inlet = 0.0;
  SourceScheme scheme = SourceScheme::trapezoid;
  double length_scale = 1.0;                   // d: rows are made dimensionless
  double residual_scale = 1.0;                 // g d
  std::vector<double> flux_term, source_term;  // per node, reused
};

PetscErrorCode FormFunctionLocal(DMDALocalInfo* info, PetscScalar* h, PetscScalar* r, void* ptr) {
  PetscFunctionBeginUser;
  auto* ctx = static_cast<AppCtx*>(ptr);
  const PetscInt first = std::max<PetscInt>(info->xs - 1, 0), last = info->xs + info->xm;
  ctx->flux_term.resize(info->mx);
  ctx->source_term.resize(info->mx);
  bool finite = true;
  for (PetscInt i = first; i < last; ++i) {
    const double s = ctx->s0 + static_cast<double>(i) * ctx->ds;
    if (!(h[i] > 0.0)) finite = false;
    ctx->flux_term[i] = ctx->physics->momentum_flux(s, h[i]);
    ctx->source_term[i] = ctx->physics->source(s, h[i]);
    finite = finite && std::isfinite(ctx->flux_term[i]) && std::isfinite(ctx->source_term[i]);
  }
  for (PetscInt i = info->xs; i < last; ++i) {
    if (i == 0) {
      r[0] = (h[0] - ctx->h_inlet) / ctx->length_scale;
      continue;
    }
    r[i] = momentum_row(ctx->flux_term[i], ctx->flux_term[i - 1], ctx->source_term[i],
                        ctx->source_term[i - 1], ctx->ds, ctx->scheme) /
           ctx->residual_scale;
  }
  if (!finite) PetscCall(FlagDomainError(info->da));
  PetscFunctionReturn(0);
}

// d/dh of the momentum flux F = chi q^2 / h and of the source S at one node.
struct NodeSlopes {
  double flux_term = 0.0;
  double source_term = 0.0;
};

NodeSlopes node_slopes(const LayerPhysics& physics, double s, double h) {
  const double q = physics.flux(s, h), dq = physics.bed().layer_flux_dh(s, h);
  const double step = 1e-7 * h;
  return {physics.chi() * (2.0 * q * dq / h - q * q / (h * h)),
          (physics.source(s, h + step) - physics.source(s, h - step)) / (2.0 * step)};
}

PetscErrorCode FormJacobianLocal(DMDALocalInfo* info, PetscScalar* h, Mat J, Mat P, void* ptr) {
  PetscFunctionBeginUser;
  auto* ctx = static_cast<AppCtx*>(ptr);
  const double weight = ctx->scheme == SourceScheme::trapezoid ? 0.5 : 1.0;
  NodeSlopes upstream;
  if (info->xs > 0)
    upstream = node_slopes(*ctx->physics, ctx->s0 + (info->xs - 1) * ctx->ds, h[info->xs - 1]);
  for (PetscInt i = info->xs; i < info->xs + info->xm; ++i) {
    const NodeSlopes here = node_slopes(*ctx->physics, ctx->s0 + static_cast<double>(i) * ctx->ds, h[i]);
    MatStencil row{};
    row.i = i;
    if (i == 0) {
      const PetscScalar value = 1.0 / ctx->length_scale;
      PetscCall(MatSetValuesStencil(P, 1, &row, 1, &row, &value, INSERT_VALUES));
    } else {
      MatStencil cols[2]{};
      cols[0].i = i - 1;
      cols[1].i = i;
      const PetscScalar values[2] = {
          (upstream.flux_term / ctx->ds + (1.0 - weight) * upstream.source_term) / ctx->residual_scale,
          (weight * here.source_term - here.flux_term / ctx->ds) / ctx->residual_scale};
      PetscCall(MatSetValuesStencil(P, 1, &row, 2, cols, values, INSERT_VALUES));
    }
    upstream = here;
  }
  PetscCall(assemble_jacobian(J, P));
  PetscFunctionReturn(0);
}

// One DMDA + SNES for a fixed grid; stages of the continuation reuse it.
class SteadySolver {
 public:
  SteadySolver(const LayerProblem& problem, const Grid& grid, const std::vector<std::string>& options)
      : grid_(grid) {
    const PetscErrorCode code = Create(problem);
    if (code != 0 && reading_options_) check_petsc_options(code, options);
    check_petsc(code, "setting up the steady solver");
  }
  ~SteadySolver() {
    (void)VecDestroy(&upper_);
    (void)VecDestroy(&lower_);
    (void)VecDestroy(&x_);
    (void)SNESDestroy(&snes_);
    (void)DMDestroy(&da_);
  }
  SteadySolver(const SteadySolver&) = delete;
  SteadySolver& operator=(const SteadySolver&) = delete;

  void set_state(const std::vector<double>& h) { check_petsc(SetState(h), "setting the initial guess"); }
  std::vector<double> state() const {
    std::vector<double> h(grid_.nodes());
    const PetscScalar* x = nullptr;
    check_petsc(VecGetArrayRead(x_, &x), "reading the solution");
    std::copy(x, x + grid_.nodes(), h.begin());
    check_petsc(VecRestoreArrayRead(x_, &x), "reading the solution");
    return h;
  }

  // Solves with the physics of one continuation stage; returns the PETSc converged reason.
  StageResult solve(const LayerPhysics& physics, double h_inlet) {
    ctx_.physics = &physics;
    ctx_.h_inlet = h_inlet;
    StageResult result;
    check_petsc(Solve(result), "SNESSolve");
    return result;
  }

 private:
  PetscErrorCode Create(const LayerProblem& problem) {
    PetscFunctionBeginUser;
    ctx_.s0 = grid_.s0;
    ctx_.ds = grid_.ds;
    ctx_.scheme = problem.scheme;
    ctx_.length_scale = problem.grains.diameter;
    ctx_.residual_scale = problem.gravity * problem.grains.diameter;
    PetscCall(DMDACreate1d(PETSC_COMM_SELF, DM_BOUNDARY_NONE, grid_.nodes(), 1, 1, nullptr, &da_));
    reading_options_ = true;  // an error until it is cleared comes from an option's value
    PetscCall(DMSetFromOptions(da_));
    reading_options_ = false;
    PetscCall(DMSetUp(da_));
    PetscCall(SNESCreate(PETSC_COMM_SELF, &snes_));
    PetscCall(DMSetApplicationContext(da_, snes_));
    PetscCall(SNESSetDM(snes_, da_));
    PetscCall(DMDASNESSetFunctionLocal(da_, INSERT_VALUES,
                                       reinterpret_cast<DMDASNESFunction>(FormFunctionLocal), &ctx_));
    PetscCall(DMDASNESSetJacobianLocal(da_, reinterpret_cast<DMDASNESJacobian>(FormJacobianLocal), &ctx_));
    PetscCall(SNESSetType(snes_, SNESVINEWTONRSLS));
    // Rows are O(1) (source scale g d); round-off in F differences grows like sqrt(N).
    PetscCall(SNESSetTolerances(snes_, 1e-10 * std::sqrt(static_cast<double>(grid_.nodes())), 1e-10, 1e-14,
                                50, 10000));
    PetscCall(use_backtracking_newton_with_lu(snes_));
    reading_options_ = true;
    PetscCall(SNESSetFromOptions(snes_));
    reading_options_ = false;
    PetscCall(DMCreateGlobalVector(da_, &x_));
    PetscCall(VecDuplicate(x_, &lower_));
    PetscCall(VecDuplicate(x_, &upper_));
    PetscScalar *lo = nullptr, *hi = nullptr;
    PetscCall(VecGetArray(lower_, &lo));
    PetscCall(VecGetArray(upper_, &hi));
    for (PetscInt i = 0; i < grid_.nodes(); ++i) {
      lo[i] = grid_.h_lower[i];
      hi[i] = grid_.h_upper[i];
    }
    PetscCall(VecRestoreArray(upper_, &hi));
    PetscCall(VecRestoreArray(lower_, &lo));
    PetscBool variational = PETSC_FALSE;
    PetscCall(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(snes_), &variational, SNESVINEWTONRSLS,
                                        SNESVINEWTONSSLS, ""));
    if (variational)
      PetscCall(SNESVISetVariableBounds(snes_, lower_, upper_));  // else FormFunction guards h > 0
    PetscFunctionReturn(0);
  }

  PetscErrorCode SetState(const std::vector<double>& h) {
    PetscFunctionBeginUser;
    PetscScalar* x = nullptr;
    PetscCall(VecGetArray(x_, &x));
    std::copy(h.begin(), h.end(), x);
    PetscCall(VecRestoreArray(x_, &x));
    PetscFunctionReturn(0);
  }

  PetscErrorCode Solve(StageResult& result) {
    PetscFunctionBeginUser;
    Vec f = nullptr;
    PetscReal norm = 0.0;
    PetscCall(VecDuplicate(x_, &f));
    PetscCall(SNESComputeFunction(snes_, x_, f));
    PetscCall(VecNorm(f, NORM_2, &norm));
    PetscCall(VecDestroy(&f));
    result.residual_norm_initial = norm;
    PetscCall(SNESSolve(snes_, nullptr, x_));
    SNESConvergedReason reason = SNES_CONVERGED_ITERATING;
    PetscInt iterations = 0;
    PetscCall(SNESGetConvergedReason(snes_, &reason));
    PetscCall(SNESGetIterationNumber(snes_, &iterations));
    PetscCall(SNESGetFunctionNorm(snes_, &norm));
    result.converged = reason > 0;
    result.reason = SNESConvergedReasons[reason];
    result.iterations = static_cast<int>(iterations);
    result.residual_norm_final = norm;
    PetscFunctionReturn(0);
  }

  Grid grid_;
  AppCtx ctx_;
  bool reading_options_ = false;
  DM da_ = nullptr;
  SNES snes_ = nullptr;
  Vec x_ = nullptr, lower_ = nullptr, upper_ = nullptr;
};

}  // namespace

DrumLayerModel::DrumLayerModel(std::vector<std::string> petsc_options) : options_(std::move(petsc_options)) {}

LayerSolution DrumLayerModel::solve(const LayerProblem& problem) const {
  ensure_petsc(options_);
  const Grid grid = make_grid(problem);
  SteadySolver solver(problem, grid, options_);
  const StageFunction stage = [&](const LayerPhysics& physics, const std::vector<double>& guess,
                                  double h_inlet) {
    solver.set_state(guess);
    StageResult result = solver.solve(physics, h_inlet);
    result.h = solver.state();
    return result;
  };
  return solve_with_continuation(problem, grid, stage);
}

}  // namespace grainbridge::continuum
