// -snes_fd_color with the variational-inequality solver (SNESVINEWTONRSLS) on our DMDA: it was
// reported to crash inside PETSc 3.18. It does not: the DMDA (stencil width 1) gives the
// colouring, and the coloured finite-difference Jacobian reaches the same solution as the analytic
// one, also with a bound active at the toe, in the steady solve and in the transient's stages.
// PETSc options live in one process-wide database, so the option is set in a child process (a
// death test that must exit normally; a crash fails it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "continuum/drum_layer_model.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double d = 2.02e-3;

LayerProblem toe_on_its_bound() {
  LayerProblem p;
  p.rheology.dry = {0.38, 0.64, 0.279};
  p.grains = {d, 2460.0};
  p.theta = 32.0 * std::numbers::pi / 180.0;
  p.omega = 15.0 * 2.0 * std::numbers::pi / 60.0;
  p.cells = 50;
  p.initial_guess = InitialGuess::local_equilibrium;  // Newton iterations, so Jacobians are built
  return p;
}

// 0: same profile as the analytic Jacobian; 1: differs; 2: the premise (toe on h_min) fails.
int solve_with_options(const std::vector<std::string>& options, double h_max_reference) {
  const LayerProblem p = toe_on_its_bound();
  const auto solution = DrumLayerModel(options).solve(p);
  if (!(solution.h.back() <= p.h_min_d * d * (1.0 + 1e-9))) return 2;
  if (solution.snes_iterations == 0) return 2;
  if (!(std::abs(solution.h_max / h_max_reference - 1.0) < 1e-8)) return 1;
  // The transient's stages use the same VI solver, with dof 2 (h, m) and bounds on both.
  const auto relaxed = DrumLayerModel(options).relax(p, 1e-12);
  return std::abs(relaxed.h_max / h_max_reference - 1.0) < 1e-8 ? 0 : 1;
}

TEST(SnesFdColor, VariationalInequalitySolverWithColouredJacobianMatchesTheAnalyticOne) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const double reference = DrumLayerModel().solve(toe_on_its_bound()).h_max;
  EXPECT_EXIT(std::exit(solve_with_options({"-snes_fd_color"}, reference)), testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace grainbridge::continuum
