// The "fill dry, then wet" protocol of docs/wet-physics.md: settle a dry drum, checkpoint it,
// restart the checkpoint with a scene that adds [liquid]. Bridges form on the first wet step at
// every contact, and the run continues with bounded energy.
#include <filesystem>

#include "dem/contact/capillary_bridge.hpp"
#include "dem/io/checkpoint.hpp"
#include "tests/stability/stability_run.hpp"

namespace grainbridge::stability {
namespace {

const std::string drum_scene =
    "[material]\nyoungs_modulus = 1e8\n"
    "[particles]\ncount = 80\ndiameter = 2.0e-3\nsize_spread = 0.05\n"
    "[drum]\nradius = 0.015\ndepth = 0.006\nspeed_rpm = 20.0\nlifters = 4\n"
    "[gravity]\n";

// Listed pairs whose bridge state disagrees with "gap <= D_birth" (+ slack) at the current positions.
int bridges_off_the_birth_rule(const Simulation& sim, double slack) {
  const auto& p = sim.particles();
  const auto& liquid = sim.scene().liquid->properties;
  int wrong = 0;
  for (std::size_t k = 0; k < sim.neighbours().pairs(); ++k) {
    const std::size_t i = sim.neighbours().owner(k), j = sim.neighbours().partner(k);
    const double gap = (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j];
    const double birth = dem::birth_distance(p.radius[i], p.radius[j], liquid);
    const bool bridged = sim.neighbours().history(k).bridged;
    if ((gap <= birth - slack && !bridged) || (gap > birth + slack && bridged)) ++wrong;
  }
  return wrong;
}

int bridges(const Simulation& sim) {
  int n = 0;
  for (std::size_t k = 0; k < sim.neighbours().pairs(); ++k) n += sim.neighbours().history(k).bridged;
  return n;
}

TEST(FillDryThenWet, RestartedDryBedFormsBridgesAtItsContactsAndStaysBounded) {
  const auto dry = load_scene("fill-dry", drum_scene + "[time]\nsettle = 1.0\n");
  Simulation settling(dry, dem::scene_particles(dry));
  const RunReport filled = run(settling, static_cast<std::int64_t>(0.06 / settling.time_step()), 500);
  print("fill dry", filled);
  ASSERT_TRUE(filled.completed) << filled.diagnostic;
  EXPECT_EQ(bridges(settling), 0);
  const auto checkpoint = scratch_directory() / "fill-dry.h5";
  dem::write_checkpoint(checkpoint, settling);

  const auto wet =
      load_scene("then-wet", drum_scene + "[time]\nsettle = 0.08\n[liquid]\nsurface_tension = 0.073\n");
  Simulation wetted = dem::read_checkpoint(checkpoint, wet);
  EXPECT_EQ(wetted.time(), settling.time());
  wetted.advance(1);
  const int formed = bridges(wetted);
  std::cout << "[stability] then wet: " << formed << " bridges formed on the first wet step\n";
  EXPECT_GT(formed, 0);
  double fastest = 0.0;
  for (const Vec3& v : wetted.particles().velocity) fastest = std::max(fastest, v.norm());
  EXPECT_EQ(bridges_off_the_birth_rule(wetted, 2 * fastest * wetted.time_step()), 0);
  const RunReport r = run(wetted, static_cast<std::int64_t>(0.06 / wetted.time_step()), 500);
  print("then wet (settle, then 20 rpm)", r);
  EXPECT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, 1e-2);
  EXPECT_GE(bridges(wetted), formed / 2);
}

// The other way: a wet bed continued dry. Its bridges stretched past the dry list's reach are not
// in the dry scene's list; they break with the liquid, and the run continues.
TEST(FillDryThenWet, AWetBedContinuedDryLetsGoOfTheBridgesBeyondTheDryList) {
  const auto wet = load_scene("wet", drum_scene +
                                         "[time]\nsettle = 0.02\n[liquid]\nsurface_tension = 0.073\n"
                                         "volume_fraction = 0.1\nbridge_share = 0.2\n");
  Simulation wetted(wet, dem::scene_particles(wet));
  ASSERT_TRUE(run(wetted, static_cast<std::int64_t>(0.08 / wetted.time_step()), 500).completed);
  const auto dry = load_scene("dry", drum_scene + "[time]\nsettle = 0.02\n");
  const double reach = dry.neighbour_skin();
  int beyond = 0;
  const auto& p = wetted.particles();
  for (std::size_t k = 0; k < wetted.neighbours().pairs(); ++k) {
    const std::size_t i = wetted.neighbours().owner(k), j = wetted.neighbours().partner(k);
    const double gap = (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j];
    beyond += wetted.neighbours().history(k).bridged && gap > reach;
  }
  ASSERT_GT(beyond, 0) << "no bridge reaches past the dry list: the case does not test what it is for";
  const auto checkpoint = scratch_directory() / "wet-then-dry.h5";
  dem::write_checkpoint(checkpoint, wetted);
  Simulation dried = dem::read_checkpoint(checkpoint, dry);
  EXPECT_LT(dried.neighbours().pairs(), wetted.neighbours().pairs());
  const RunReport r = run(dried, static_cast<std::int64_t>(0.02 / dried.time_step()), 500);
  EXPECT_TRUE(r.completed) << r.diagnostic;
}

}  // namespace
}  // namespace grainbridge::stability
