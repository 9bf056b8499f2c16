// Robustness of the continuum prediction over the paper's range: gamma 0 .. 0.3 N/m and omega
// 5 .. 40 rpm in the paper's drum, theta from the case file's fit. Inside the paper's own range
// (15 .. 25 rpm, 0 .. 0.146 N/m) every case converges to a finite profile; outside it a case may
// fail, but only for a physical reason the model documents (never a solver that did not
// converge), and never with NaN or a silent answer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "common/error.hpp"
#include "common/scales.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/rheology_file.hpp"

namespace grainbridge {
namespace {

bool physical_failure(const std::string& message) {
  for (const char* reason : {"too steep for the rheology", "too shallow for the cohesion",
                             "below the stop angle", "the side walls hold it", "the layer stops"})
    if (message.find(reason) != std::string::npos) return true;
  return false;
}

TEST(PredictRobustness, PaperRangeConvergesOrFailsWithTheDocumentedReason) {
  const auto file = continuum::read_rheology_file(std::string(GRAINBRIDGE_SOURCE_DIR) +
                                                  "/cases/rheology/jop_glass_beads.toml");
  const continuum::DrumLayerModel model;
  int converged = 0, failed = 0;
  for (double gamma = 0.0; gamma <= 0.3 + 1e-12; gamma += 0.05) {
    for (double rpm = 5.0; rpm <= 40.0 + 1e-12; rpm += 5.0) {
      continuum::LayerProblem p = file.problem;
      grainbridge::DrumState state;
      state.omega_rpm = rpm;
      state.surface_tension = gamma;
      state.drum_radius = p.drum_radius;
      state.particle_radius = 0.5 * p.grains.diameter;
      state.density = p.grains.density;
      p.theta = file.theta_fit->theta_deg(grainbridge::dimensionless_numbers(state).C_E) * M_PI / 180.0;
      p.omega = grainbridge::rpm_to_rad_per_s(rpm);
      p.surface_tension = gamma;
      p.cells = 100;
      try {
        const auto s = model.solve(p);
        ++converged;
        EXPECT_TRUE(s.converged);
        EXPECT_TRUE(std::isfinite(s.h_max) && s.h_max > 0.0) << gamma << " N/m, " << rpm << " rpm";
        for (std::size_t i = 0; i < s.h.size(); ++i)
          ASSERT_TRUE(std::isfinite(s.h[i]) && std::isfinite(s.u_mean[i]) && std::isfinite(s.u_surface[i]) &&
                      std::isfinite(s.plug_depth[i]))
              << gamma << " N/m, " << rpm << " rpm, node " << i;
      } catch (const RunError& e) {
        ++failed;
        const bool paper_range = rpm >= 15.0 - 1e-9 && rpm <= 25.0 + 1e-9 && gamma <= 0.146 + 1e-9;
        EXPECT_FALSE(paper_range) << gamma << " N/m, " << rpm
                                  << " rpm, inside the paper's range: " << e.what();
        EXPECT_TRUE(physical_failure(e.what())) << gamma << " N/m, " << rpm << " rpm: " << e.what();
      }
    }
  }
  std::cout << "robustness grid: " << converged << " converged, " << failed
            << " failed for a physical reason\n";
  EXPECT_GT(converged, failed);
}

// The profile reported a surface velocity below the mean (impossible for a profile that rises towards
// the surface) without a word: at the toe of the paper's wet drum (15 rpm, 0.0365 N/m) and at every
// node at 80 deg. There T_b stops at the limit ratio mu_2 + c/P, where the uniform layer's flux
// diverges only logarithmically, and the quadrature's profile carries less than q. Such nodes are
// now named in a warning; a dry layer (flux infinite at mu_2) has none.
TEST(PredictRobustness, ASurfaceVelocityBelowTheMeanIsWarnedOf) {
  const auto file = continuum::read_rheology_file(std::string(GRAINBRIDGE_SOURCE_DIR) +
                                                  "/cases/rheology/jop_glass_beads.toml");
  const continuum::DrumLayerModel model;
  for (const auto& [gamma, theta_deg] :
       {std::pair{0.0365, 31.0}, std::pair{0.0365, 80.0}, std::pair{0.0, 31.0}}) {
    continuum::LayerProblem p = file.problem;
    p.theta = theta_deg * M_PI / 180.0;
    p.omega = grainbridge::rpm_to_rad_per_s(15.0);
    p.surface_tension = gamma;
    p.cells = 100;
    const auto s = model.solve(p);
    int below = 0;
    for (std::size_t i = 0; i < s.h.size(); ++i) {
      below += s.u_surface[i] < s.u_mean[i] ? 1 : 0;
      // At the limit ratio itself the base shear rate is infinite: T_b stops short of it.
      EXPECT_TRUE(std::isfinite(s.u_surface[i])) << theta_deg << " deg, node " << i;
    }
    int warned = 0;
    for (const auto& warning : s.warnings)
      if (warning.find("the basal friction is held at its limit ratio") != std::string::npos)
        warned = std::stoi(warning.substr(3));  // "at N of M nodes"
    if (gamma == 0.0) {
      EXPECT_EQ(below, 0);
      EXPECT_EQ(warned, 0);
    } else {
      EXPECT_GT(below, 0) << theta_deg << " deg";  // the premise
      EXPECT_GE(warned, below) << theta_deg << " deg";
    }
  }
}

}  // namespace
}  // namespace grainbridge
