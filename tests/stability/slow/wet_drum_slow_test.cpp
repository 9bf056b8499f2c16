// Longer wet drum runs (label `slow`): the paper's glass at its strongest liquid, and a strong
// liquid on soft grains in a centrifuging drum.
#include "tests/stability/stability_run.hpp"

namespace grainbridge::stability {
namespace {

RunReport run_drum(const std::string& name, const std::string& toml, double duration) {
  const auto scene = load_scene(name, toml);
  Simulation sim(scene, dem::scene_particles(scene));
  const RunReport r = run(sim, static_cast<std::int64_t>(std::ceil(duration / sim.time_step())), 1000);
  print(name, r);
  return r;
}

TEST(WetDrumSlow, PaperGlassAtTheStrongestLiquidTurnsWithBoundedEnergy) {
  const std::string toml =
      "[material]\nyoungs_modulus = 6e10\n"
      "[particles]\ncount = 120\ndiameter = 2.0e-3\nsize_spread = 0.05\n"
      "[drum]\nradius = 0.02\ndepth = 0.006\nspeed_rpm = 25.0\nlifters = 6\n"
      "[time]\nsettle = 0.02\n[gravity]\n"
      "[liquid]\nsurface_tension = 0.146\nviscosity = 8.9e-4\n";
  const RunReport r = run_drum("drum-paper-glass-gamma-0.146", toml, 0.05);
  EXPECT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, 1e-2);
}

TEST(WetDrumSlow, StrongLiquidOnSoftGrainsInACentrifugingDrum) {
  const std::string toml =
      "[material]\nyoungs_modulus = 1e6\n"
      "[particles]\ncount = 120\ndiameter = 2.0e-3\nsize_spread = 0.2\n"
      "[drum]\nradius = 0.015\ndepth = 0.006\nspeed_rpm = 500.0\nlifters = 4\n"
      "[time]\nsettle = 0.05\n[gravity]\n[guard]\nmax_overlap_ratio = 0.3\n"
      "[liquid]\nsurface_tension = 1.0\n";
  // A hard case to run, not to refuse: it had passed whether it completed or stopped. It completes
  // with the bridges squeezing the soft grains to about a fifth of their radius (0.21 on 2026-12-25).
  const RunReport r = run_drum("drum-gamma-1-E-1e6-Fr-4", toml, 0.5);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, 1e-2);
  EXPECT_GT(r.max_overlap_ratio, 0.05);
}

}  // namespace
}  // namespace grainbridge::stability
