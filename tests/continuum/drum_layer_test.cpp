// D-3 .. D-8 (docs/continuum.md, "Verification"): the steady drum layer solved with SNES.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/layer_physics.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr double d = 2.02e-3;

double rpm(double omega_rpm) { return omega_rpm * 2.0 * std::numbers::pi / 60.0; }

// The D-5 prototype set-up: dry, chi = 5/4, no sidewall term.
LayerProblem prototype(double theta_deg, double omega_rpm, bool inertia) {
  LayerProblem p;
  p.rheology.dry = {0.38, 0.64, 0.279};
  p.grains = {d, 2460.0};
  p.drum_radius = 0.09696;
  p.fill_fraction = 0.30;
  p.phi_layer = 0.55;
  p.phi_bed = 0.60;
  p.chi = 1.25;
  p.inertia = inertia;
  p.mu_w = 0.0;
  p.theta = theta_deg * deg;
  p.omega = rpm(omega_rpm);
  p.upstream_offset = 0.01;
  return p;
}

double half_length() { return 0.948 * 0.09696; }  // L for f = 0.3

struct PrototypeValue {
  double theta_deg, omega_rpm, h_max_d_equilibrium, h_max_d_inertia;
};

class PrototypeRegression : public testing::TestWithParam<PrototypeValue> {};

TEST_P(PrototypeRegression, ReproducesThePrototypeWithinThreePercent) {
  const auto v = GetParam();
  const DrumLayerModel model;
  const auto eq = model.solve(prototype(v.theta_deg, v.omega_rpm, false));
  const auto full = model.solve(prototype(v.theta_deg, v.omega_rpm, true));
  std::cout << "D-5 theta " << v.theta_deg << " omega " << v.omega_rpm << " rpm: h_max/d equilibrium "
            << eq.h_max / d << " (table " << v.h_max_d_equilibrium << "), with inertia " << full.h_max / d
            << " (table " << v.h_max_d_inertia << ") at s/L = " << full.s_at_h_max / half_length() << "\n";
  EXPECT_NEAR(eq.h_max / d / v.h_max_d_equilibrium, 1.0, 0.03);
  EXPECT_NEAR(full.h_max / d / v.h_max_d_inertia, 1.0, 0.03);
  // With inertia the maximum moves upstream of the centre.
  EXPECT_LT(full.s_at_h_max, -0.1 * half_length());
  EXPECT_GT(full.s_at_h_max, -0.4 * half_length());
}

INSTANTIATE_TEST_SUITE_P(Table, PrototypeRegression,
                         testing::Values(PrototypeValue{25, 15, 11.9, 15.8},
                                         PrototypeValue{28, 15, 8.3, 13.0},
                                         PrototypeValue{28, 25, 10.0, 17.0},
                                         PrototypeValue{32, 15, 3.3, 10.9}));

// A grain half a metre across in a drum of 0.1 m had given h_max = 0.13 d with exit 0.
TEST(DrumLayerInput, AGrainTooLargeForAContinuumIsAnInputError) {
  LayerProblem p = prototype(28, 15, true);
  p.grains.diameter = 0.25 * p.drum_radius;
  try {
    DrumLayerModel().solve(p);
    FAIL() << "solved a layer of grains a quarter of the drum radius across";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("drum.particle_diameter: expected a grain of at most 0.2 x"));
  }
  p.grains.diameter = 0.1 * p.drum_radius;  // the quick drum's 10 d radius
  EXPECT_NO_THROW(DrumLayerModel().solve(p));
}

// The lower bound h_min = h_min_d d had been raised past the closing thickness (q = 0) where it was
// thinner: with epsilon = 0.001 the closing thickness at the ends of the grid is 0.13 d, and
// h_min_d = 0.5 had solved with exit 0, the toe node held at 2 h_min with the layer flowing uphill.
TEST(LowerBound, AnHMinAtOrAboveTheClosingThicknessIsRefusedNamingHMinD) {
  LayerProblem p = prototype(28, 15, true);
  p.upstream_offset = 0.001;
  p.h_min_d = 0.5;
  try {
    const auto s = DrumLayerModel().solve(p);
    FAIL() << "solved with h_min above the closing thickness: h at the toe " << s.h.back() / d
           << " d, u_mean " << s.u_mean.back() << " m/s";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("layer.h_min_d = 0.5 puts the lower bound on h"));
    EXPECT_THAT(e.what(), testing::HasSubstr("this drum needs h_min_d below 0.13"));
  }
  p.h_min_d = 0.05;
  const auto s = DrumLayerModel().solve(p);
  for (std::size_t i = 0; i < s.u_mean.size(); ++i) EXPECT_GE(s.u_mean[i], 0.0) << "node " << i;
}

// A layer thinner than h_min nearly everywhere (a slow drum) had been reported as h_max = h_min.
TEST(LowerBound, AProfileHeldOnTheLowerBoundIsRefused) {
  LayerProblem p = prototype(30, 0.01, true);
  p.h_min_d = 1.0;  // below the closing thickness at the ends of the grid, 1.26 d
  try {
    const auto s = DrumLayerModel().solve(p);
    FAIL() << "solved a profile on its lower bound: h_max = " << s.h_max / d << " d";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("the layer sits on its lower bound"));
    EXPECT_THAT(e.what(), testing::HasSubstr("lower layer.h_min_d (now 1)"));
  }
  p.h_min_d = 0.05;
  EXPECT_GT(DrumLayerModel().solve(p).h_max, 0.05 * d * 1.5);
}

}  // namespace
}  // namespace grainbridge::continuum

namespace grainbridge::continuum {
namespace {

TEST(LocalEquilibrium, SnesSolutionFromAFlatGuessEqualsPointwiseSolvesAndIsSymmetric) {
  LayerProblem p = prototype(28, 15, false);
  p.initial_guess = InitialGuess::flat;
  p.cells = 100;
  const auto solution = DrumLayerModel().solve(p);
  ASSERT_TRUE(solution.converged);
  const std::size_t n = solution.h.size();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(solution.h[i] / local_equilibrium_thickness(p, solution.s[i]), 1.0, 1e-9) << "node " << i;
    EXPECT_NEAR(solution.h[i] / solution.h[n - 1 - i], 1.0, 1e-9) << "node " << i;
  }
  EXPECT_NEAR(solution.s_at_h_max, 0.0, 1e-9);
}

double h_max_at(LayerProblem p, int cells) {
  p.cells = cells;
  return DrumLayerModel().solve(p).h_max;
}

// Observed order from three grids refined by two.
double observed_order(double coarse, double medium, double fine) {
  return std::log2(std::abs(coarse - medium) / std::abs(medium - fine));
}

TEST(GridConvergence, HmaxSettlesBelowHalfAPercentAndReportsTheOrder) {
  for (const auto scheme : {SourceScheme::trapezoid, SourceScheme::implicit_euler}) {
    LayerProblem p = prototype(28, 15, true);
    p.scheme = scheme;
    const double h100 = h_max_at(p, 100), h200 = h_max_at(p, 200), h400 = h_max_at(p, 400),
                 h800 = h_max_at(p, 800);
    const char* name = scheme == SourceScheme::trapezoid ? "trapezoid" : "implicit Euler";
    std::cout << "D-4 " << name << ": h_max/d = " << h100 / d << ", " << h200 / d << ", " << h400 / d << ", "
              << h800 / d << " (N = 100..800); observed order " << observed_order(h100, h200, h400) << ", "
              << observed_order(h200, h400, h800) << "\n";
    EXPECT_LT(std::abs(h800 / h400 - 1.0), 0.005) << name;
    if (scheme == SourceScheme::trapezoid)
      EXPECT_GT(observed_order(h200, h400, h800), 1.5);
    else
      EXPECT_GT(observed_order(h200, h400, h800), 0.7);
  }
}

TEST(UpstreamCondition, OffsetOfOneOrFivePercentChangesHmaxByLessThanOnePercent) {
  LayerProblem p = prototype(28, 15, true);
  p.upstream_offset = 0.01;
  const double near_end = DrumLayerModel().solve(p).h_max;
  p.upstream_offset = 0.05;
  const double further_in = DrumLayerModel().solve(p).h_max;
  std::cout << "D-8 h_max/d: epsilon 0.01 -> " << near_end / d << ", 0.05 -> " << further_in / d << "\n";
  EXPECT_LT(std::abs(further_in / near_end - 1.0), 0.01);
}

LayerProblem cohesive(double theta_deg, double gamma, double kappa_c) {
  LayerProblem p = prototype(theta_deg, 15, true);
  p.surface_tension = gamma;
  p.rheology.kappa_c = kappa_c;
  return p;
}

TEST(CohesiveLayer, ContinuationInKappaAtThirtyDegreesConvergesWithHmaxRising) {
  LayerProblem p = cohesive(30, 0.0365, 0.3);
  p.initial_guess = InitialGuess::local_equilibrium;  // forces the continuation path
  const auto solution = DrumLayerModel().solve(p);
  ASSERT_TRUE(solution.converged);
  ASSERT_FALSE(solution.steps.empty());
  EXPECT_DOUBLE_EQ(solution.steps.back().cohesion_fraction, 1.0);
  double previous = 0.0;
  for (const auto& step : solution.steps) {
    std::cout << "D-7 step chi " << step.chi << " cohesion " << step.cohesion_fraction << ": h_max/d "
              << step.h_max / d << " (" << step.snes_iterations << " SNES iterations)\n";
    if (step.chi == p.chi) {
      EXPECT_GE(step.h_max, previous * (1.0 - 1e-9));
      previous = step.h_max;
    }
  }
  EXPECT_NEAR(solution.h_max / DrumLayerModel().solve(cohesive(30, 0.0365, 0.3)).h_max, 1.0, 1e-6);
}

TEST(CohesiveLayer, HmaxRisesMonotonicallyWithKappa) {
  double previous = 0.0;
  for (double kappa_c = 0.0; kappa_c <= 0.3 + 1e-12; kappa_c += 0.05) {
    const auto solution = DrumLayerModel().solve(cohesive(30, 0.0365, kappa_c));
    EXPECT_GT(solution.h_max, previous) << "kappa_c " << kappa_c;
    previous = solution.h_max;
  }
}

// A layer that cannot flow names what holds it. The stop angle had been reported as "too shallow
// for the cohesion" in a dry drum, and a drum too narrow for its wall friction the same way.
TEST(NoFlowingLayer, TheMessageNamesTheStopAngleTheSideWallsOrTheCohesion) {
  const auto failure = [](const LayerProblem& p) {
    try {
      local_equilibrium_thickness(p, 0.0);
    } catch (const RunError& e) {
      return std::string(e.what());
    }
    return std::string("a layer flows");
  };
  using testing::HasSubstr;
  LayerProblem stopped = prototype(20, 15, false);  // tan 20 deg = 0.364 < mu_s = 0.38
  EXPECT_EQ(shallow_cause(stopped), ShallowCause::stop_angle);
  EXPECT_THAT(failure(stopped), HasSubstr("below the stop angle"));
  // The walls let a layer flow up to h = (tan 30 deg - mu_s) W / mu_w: 1e-5 m (below the thinnest
  // layer, 0.05 d = 1e-4 m) at mu_w = 100, 0.02 m at mu_w = 0.1, which the bed's flux overfills.
  LayerProblem walls = prototype(30, 15, false);
  walls.drum_depth = 0.01;
  for (double mu_w : {100.0, 0.1}) {
    walls.mu_w = mu_w;
    EXPECT_EQ(shallow_cause(walls), ShallowCause::side_walls);
    EXPECT_THAT(failure(walls), HasSubstr("the side walls hold it")) << "mu_w " << mu_w;
  }
  EXPECT_THAT(failure(walls), HasSubstr("a layer flows only up to h = 0.0197"));
  walls.mu_w = 0.01;
  EXPECT_GT(local_equilibrium_thickness(walls, 0.0), 0.0);
  LayerProblem sticky = cohesive(22, 1.0, 0.3);  // tan 22 deg = 0.404 > mu_s, 1 N/m
  EXPECT_EQ(shallow_cause(sticky), ShallowCause::cohesion);
  EXPECT_THAT(failure(sticky), HasSubstr("too shallow for the cohesion"));
  EXPECT_THAT(failure(cohesive(22, 0.0, 0.3)), testing::Not(HasSubstr("too shallow")));
}

TEST(CohesiveLayer, SanityValuesAtThirtyThreeDegrees) {
  const double wet = DrumLayerModel().solve(cohesive(33, 0.0365, 0.3)).h_max / d;
  const double wetter = DrumLayerModel().solve(cohesive(33, 0.146, 0.3)).h_max / d;
  std::cout << "D-5 cohesive, theta 33 deg, 15 rpm, kappa_c 0.3: h_max/d " << wet
            << " (gamma 0.0365, doc ~12), " << wetter << " (gamma 0.146, doc ~18)\n";
  EXPECT_GT(wetter, wet);
}

}  // namespace
}  // namespace grainbridge::continuum

namespace grainbridge::continuum {
namespace {

// The largest |h_a - h_b| / h_max(b) over the nodes.
double worst_over_h_max(const LayerSolution& a, const LayerSolution& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < b.h.size(); ++i) worst = std::max(worst, std::abs(a.h[i] - b.h[i]) / b.h_max);
  return worst;
}

// D-6. From the local-equilibrium profile the transient drains the toe down to the lower bound
// (near t = 0.16 s) before it refills; it must end on the SNES profile.
TEST(TransientLayer, RelaxesToTheSnesSteadyProfile) {
  LayerProblem p = prototype(28, 15, true);
  p.cells = 50;
  p.upstream_offset = 0.05;
  const DrumLayerModel model;
  const auto steady = model.solve(p);
  const auto relaxed = model.relax(p, 1e-12);
  ASSERT_TRUE(relaxed.converged);
  ASSERT_EQ(steady.h.size(), relaxed.h.size());
  double worst = 0.0;
  int skipped = 0;
  for (std::size_t i = 0; i < steady.h.size(); ++i) {
    if (steady.h[i] <= p.h_min_d * d * (1.0 + 1e-9)) {  // VI-active nodes: the bound acts differently
      ++skipped;
      continue;
    }
    worst = std::max(worst, std::abs(relaxed.h[i] / steady.h[i] - 1.0));
  }
  const double worst_scaled = worst_over_h_max(relaxed, steady);
  std::cout << "D-6 max relative difference TS vs SNES: " << worst << ", max |dh| / h_max " << worst_scaled
            << ", h_max/d " << relaxed.h_max / d << " vs " << steady.h_max / d << " ("
            << relaxed.converged_reason << ")\n";
  EXPECT_EQ(skipped, 0);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_scaled, 1e-9);
  EXPECT_NEAR(relaxed.h_max / steady.h_max, 1.0, 1e-9);
}

// The SNES solution is an exact fixed point of the semi-discrete transient equations: relaxing
// from it stops after its first step without moving.
TEST(TransientLayer, SnesSteadyProfileIsAFixedPoint) {
  LayerProblem p = prototype(28, 15, true);
  p.cells = 50;
  const DrumLayerModel model;
  const auto steady = model.solve(p);
  const auto relaxed = model.relax(p, 1e-12, steady.h);
  std::cout << "D-6 from the SNES profile: max |dh| / h_max " << worst_over_h_max(relaxed, steady) << " ("
            << relaxed.converged_reason << ")\n";
  EXPECT_LT(worst_over_h_max(relaxed, steady), 1e-13);
  EXPECT_THAT(relaxed.converged_reason, testing::HasSubstr("(TS, 1 steps"));
}

// Thicker and thinner starts, at the grid and angle where the SNES toe node sits on h_min: both
// return to the SNES profile, the toe included (there the two agree in h).
TEST(TransientLayer, PerturbedProfilesRelaxBackIncludingTheToeOnItsBound) {
  LayerProblem p = prototype(32, 15, true);
  p.cells = 50;
  const DrumLayerModel model;
  const auto steady = model.solve(p);
  ASSERT_LE(steady.h.back(), p.h_min_d * d * (1.0 + 1e-9));  // the premise: the toe is VI-active
  for (const double amplitude : {0.6, -0.6}) {
    std::vector<double> start = steady.h;
    for (std::size_t i = 0; i < start.size(); ++i)
      start[i] *=
          1.0 + amplitude * std::sin(std::numbers::pi * static_cast<double>(i) / (start.size() - 1.0));
    const auto relaxed = model.relax(p, 1e-12, start);
    std::cout << "D-6 from (1 + " << amplitude << " sin) x SNES at 32 deg: max |dh| / h_max "
              << worst_over_h_max(relaxed, steady) << " (" << relaxed.converged_reason << ")\n";
    EXPECT_LT(worst_over_h_max(relaxed, steady), 1e-9) << amplitude;
    EXPECT_NEAR(relaxed.h_max / steady.h_max, 1.0, 1e-9) << amplitude;
  }
}

// The largest |h_a - h_b| / h_max(b) over the nodes where b is off its bounds: neither at h_min
// nor stopped at its closing thickness (zero flux).
double worst_off_the_bounds(const LayerSolution& a, const LayerSolution& b, double h_min) {
  double worst = 0.0;
  for (std::size_t i = 0; i < b.h.size(); ++i)
    if (b.h[i] > h_min * (1.0 + 1e-9) && b.u_mean[i] > 1e-6)
      worst = std::max(worst, std::abs(a.h[i] - b.h[i]) / b.h_max);
  return worst;
}

// From local equilibrium with cohesion and with sidewall friction. With gamma = 0.146 the layer
// stops at its closing thickness over the last nodes; there the SNES holds h on its upper bound
// while the transient holds m at (or within 1e-9 m^2/s of) its bound 0 and lets the mass rows set
// h, up to 2e-5 of h below it. Everywhere else the profiles agree to round-off.
TEST(TransientLayer, CohesiveAndSidewallLayersRelaxToTheSnesSteadyProfile) {
  LayerProblem wet = cohesive(30, 0.0365, 0.3), wetter = cohesive(33, 0.146, 0.3),
               walls = prototype(30, 15, true);
  walls.mu_w = 0.1;
  for (LayerProblem* p : {&wet, &wetter, &walls}) {
    p->cells = 100;
    const DrumLayerModel model;
    const auto steady = model.solve(*p);
    const auto relaxed = model.relax(*p, 1e-12);
    const double off = worst_off_the_bounds(relaxed, steady, p->h_min_d * d);
    std::cout << "D-6 gamma " << p->surface_tension << " mu_w " << p->mu_w << ": max |dh| / h_max "
              << worst_over_h_max(relaxed, steady) << ", off the bounds " << off << " ("
              << relaxed.converged_reason << ")\n";
    EXPECT_LT(worst_over_h_max(relaxed, steady), 1e-5) << p->surface_tension << " " << p->mu_w;
    EXPECT_LT(off, 1e-9) << p->surface_tension << " " << p->mu_w;
    EXPECT_NEAR(relaxed.h_max / steady.h_max, 1.0, 1e-9) << p->surface_tension << " " << p->mu_w;
  }
}

// A dry layer steeper than atan(mu_2), held only by end plates 5 d apart (the medium drum's
// calibrated values): no thin layer is in equilibrium near the upper end, so the layer is born
// from rest there and accelerates.
LayerProblem steep_between_walls() {
  LayerProblem p;
  p.rheology.dry = {0.212, 0.547, 0.107};
  p.grains = {2.0e-3, 2460.0};
  p.drum_radius = 0.096;
  p.drum_depth = 0.01;
  p.fill_fraction = 0.30;
  p.phi_layer = 0.48;
  p.phi_bed = 0.558;
  p.chi = 1.61;
  p.mu_w = 0.135;
  p.theta = 45.0 * deg;
  p.omega = rpm(20);
  return p;
}

TEST(FromRestInlet, SteepLayerStartsAtTheUpperEndFromRestAndAccelerates) {
  const LayerProblem p = steep_between_walls();
  ASSERT_GT(std::tan(p.theta), p.rheology.dry.mu_2);
  const auto s = DrumLayerModel().solve(p);
  const double L = LayerPhysics(p, 1.0, p.chi).bed().geometry.half_length;
  EXPECT_NEAR(s.s_start, -(1.0 - p.upstream_offset) * L, 1e-12);  // the grid is not cut short
  const LayerPhysics physics(p, 1.0, p.chi);
  EXPECT_NEAR(s.h.front() / physics.upper_bound(s.s.front()), 1.0, 1e-9);  // q = 0: at rest
  EXPECT_LT(s.u_mean.front(), 1e-3 * s.u_mean[s.u_mean.size() / 4]);
  // Upstream the slope is in excess and the layer accelerates from rest.
  EXPECT_GT(physics.excess_slope(s.s[5], s.h[5]), 0.1);
  for (std::size_t i = 1; i < s.s.size() / 4; ++i) EXPECT_GT(s.u_mean[i], s.u_mean[i - 1]) << "node " << i;
  std::cout << "from rest: h_max/d = " << s.h_max / p.grains.diameter << " at s/L = " << s.s_at_h_max / L
            << "\n";
}

TEST(FromRestInlet, HmaxIndependentOfWhereTheInletIsAndOfTheGrid) {
  LayerProblem p = steep_between_walls();
  p.upstream_offset = 0.005;
  const double near_end = DrumLayerModel().solve(p).h_max;
  p.upstream_offset = 0.05;
  const double further_in = DrumLayerModel().solve(p).h_max;
  p.upstream_offset = 0.01;
  p.cells = 100;
  const double coarse = DrumLayerModel().solve(p).h_max;
  p.cells = 800;
  const double fine = DrumLayerModel().solve(p).h_max;
  std::cout << "from rest h_max/d: epsilon 0.005 -> " << near_end / 2e-3 << ", 0.05 -> " << further_in / 2e-3
            << "; N 100 -> " << coarse / 2e-3 << ", 800 -> " << fine / 2e-3 << "\n";
  EXPECT_LT(std::abs(further_in / near_end - 1.0), 0.01);
  EXPECT_LT(std::abs(coarse / fine - 1.0), 0.005);
}

// Away from the singular inlet (dF/dh = 0 at q = 0) the steady ODE is regular:
// h' = (S - dF/ds) / (dF/dh). RK4 from a node a tenth of the way down must reach the SNES
// profile's centre thickness.
TEST(FromRestInlet, SnesProfileAgreesWithAnIndependentRk4Integration) {
  LayerProblem p = steep_between_walls();
  p.cells = 800;
  const auto s = DrumLayerModel().solve(p);
  const LayerPhysics physics(p, 1.0, p.chi);
  const auto slope = [&](double x, double h) {
    const double dh = 1e-7 * h, dx = 1e-7 * std::abs(x) + 1e-9;
    const double F_h = (physics.momentum_flux(x, h + dh) - physics.momentum_flux(x, h - dh)) / (2 * dh);
    const double F_s = (physics.momentum_flux(x + dx, h) - physics.momentum_flux(x - dx, h)) / (2 * dx);
    return (physics.source(x, h) - F_s) / F_h;
  };
  const std::size_t start = s.s.size() / 10, centre = s.s.size() / 2;
  double x = s.s[start], h = s.h[start];
  const int steps = 20000;
  const double dx = (s.s[centre] - x) / steps;
  for (int k = 0; k < steps; ++k, x += dx) {
    const double k1 = slope(x, h), k2 = slope(x + dx / 2, h + dx / 2 * k1),
                 k3 = slope(x + dx / 2, h + dx / 2 * k2), k4 = slope(x + dx, h + dx * k3);
    h += dx / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  std::cout << "from rest, centre h/d: SNES " << s.h[centre] / 2e-3 << ", RK4 " << h / 2e-3 << "\n";
  EXPECT_NEAR(h / s.h[centre], 1.0, 2e-3);
}

// Without inertia nothing can carry the unbalanced upper end: the grid starts at the first
// equilibrium, which on this slope is the thick, wall-held branch, and the layer stops.
TEST(FromRestInlet, WithoutInertiaTheSteepLayerIsRefusedAsStopped) {
  LayerProblem p = steep_between_walls();
  p.inertia = false;
  try {
    DrumLayerModel().solve(p);
    FAIL() << "the local-equilibrium model has no flowing layer here";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("the layer stops"));
  }
}

// Where the walls can hold a thick layer at the centre there is a balance somewhere and no warning;
// without walls at 60 deg no thin layer balances anywhere: the answer comes with a warning.
TEST(FromRestInlet, NoEquilibriumEvenAtTheCentreIsSolvedWithAWarning) {
  LayerProblem p = steep_between_walls();
  EXPECT_TRUE(DrumLayerModel().solve(p).warnings.empty());
  p.mu_w = 0.0;
  p.theta = 60.0 * deg;
  const auto s = DrumLayerModel().solve(p);
  EXPECT_TRUE(s.inlet_from_rest);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_THAT(s.warnings.front(), testing::HasSubstr("accelerates along its whole length"));
}

TEST(TransientLayer, StartingProfileOfTheWrongLengthIsAnInputError) {
  LayerProblem p = prototype(28, 15, true);
  p.cells = 20;
  EXPECT_THROW(DrumLayerModel().relax(p, 1e-10, std::vector<double>(5, 1e-3)), InputError);
}

}  // namespace
}  // namespace grainbridge::continuum
