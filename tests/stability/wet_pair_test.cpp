// Two wet spheres in the full DEM (scene file -> Simulation): separation, capture, a bridge held at
// its rupture gap, and unequal radii / contact angles. Energies follow from the Soulie force law
// (docs/wet-physics.md).
#include <cmath>
#include <numbers>
#include <sstream>

#include "dem/contact/capillary_bridge.hpp"
#include "tests/stability/stability_run.hpp"

namespace grainbridge::stability {
namespace {

constexpr dem::CohesionModel soulie = dem::CohesionModel::soulie;

struct PairSetup {
  double r_i = 1e-3, r_j = 1e-3;
  double gap = 0.0;             // initial surface gap (m)
  double separating_speed = 0;  // relative normal speed, positive = moving apart (m/s)
  double contact_angle_deg = 0.0;
  double surface_tension = 0.073;
  double viscosity = 0.0;
  double youngs_modulus = 6e10;
  double restitution = 1.0;
  bool fixed = false;
};

std::string particle(double x, double v, double r, bool fixed) {
  std::ostringstream s;
  s.precision(17);
  s << "[[particles.list]]\nposition = [" << x << ", 0.0, 0.0]\nvelocity = [" << v
    << ", 0.0, 0.0]\nradius = " << r << "\nfixed = " << (fixed ? "true" : "false") << "\n";
  return s.str();
}

// Sphere i on the left, j on the right; the pair normal (from j to i) is -x.
std::string pair_scene(const PairSetup& p) {
  std::ostringstream s;
  s.precision(17);
  s << "name = \"wet-pair\"\n[material]\nyoungs_modulus = " << p.youngs_modulus
    << "\nrestitution = " << p.restitution << "\nsliding_friction = 0.5\nrolling_model = \"none\"\n"
    << "[particles]\n"
    << particle(-(p.r_i + p.gap / 2), -p.separating_speed / 2, p.r_i, p.fixed)
    << particle(p.r_j + p.gap / 2, p.separating_speed / 2, p.r_j, p.fixed)
    << "[liquid]\nsurface_tension = " << p.surface_tension << "\ncontact_angle_deg = " << p.contact_angle_deg
    << "\nviscosity = " << p.viscosity << "\n";
  return s.str();
}

dem::LiquidProperties liquid_of(const PairSetup& p) {
  dem::LiquidProperties l;
  l.surface_tension = p.surface_tension;
  l.contact_angle = p.contact_angle_deg * std::numbers::pi / 180.0;
  l.viscosity = p.viscosity;
  return l;
}

double gap_of(const Simulation& sim) {
  const auto& p = sim.particles();
  return (p.position[1] - p.position[0]).norm() - p.radius[0] - p.radius[1];
}

double separating_speed_of(const Simulation& sim) {
  const auto& p = sim.particles();
  return (p.velocity[1] - p.velocity[0]).x();
}

double reduced_mass(const Simulation& sim) {
  const auto& p = sim.particles();
  return p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]);
}

// Runs until the gap passes `beyond` or `max_time` elapses.
RunReport run_until_gap(Simulation& sim, double beyond, double max_time) {
  RunReport total;
  const auto steps = static_cast<std::int64_t>(max_time / sim.time_step());
  total = run(sim, 0);
  while (total.steps < steps && gap_of(sim) <= beyond && !sim.instability()) {
    const RunReport part = run(sim, 50, 50);
    total.steps += part.steps;
    total.energy_created = std::max(total.energy_created, part.energy_created);
    total.energy_scale = std::max(total.energy_scale, part.energy_scale);
    total.completed = part.completed;
    total.diagnostic = part.diagnostic;
    total.max_overlap_ratio = part.max_overlap_ratio;
    total.finite = part.finite;
  }
  return total;
}

TEST(WetPair, PulledApartAboveEscapeSpeedSeparatesWithTheBridgeWorkRemoved) {
  PairSetup setup;
  setup.separating_speed = 0.12;
  const auto scene = load_scene("pulled-apart", pair_scene(setup));
  Simulation sim(scene, dem::scene_particles(scene));
  const auto bridge = dem::form_bridge(1e-3, 1e-3, liquid_of(setup));
  const RunReport r = run_until_gap(sim, 1.2 * bridge.rupture_distance, 0.02);
  print("pulled apart at 0.12 m/s", r);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  EXPECT_TRUE(r.finite);
  EXPECT_GT(gap_of(sim), bridge.rupture_distance);
  // Started bridged at contact: 1/2 m* v'^2 = 1/2 m* v^2 - W(0).
  const double expected =
      std::sqrt(0.12 * 0.12 - 2 * capillary_energy(bridge, soulie, 0.0) / reduced_mass(sim));
  EXPECT_NEAR(separating_speed_of(sim), expected, 1e-3 * expected);
  EXPECT_LE(r.drift(), 1e-3);
}

TEST(WetPair, PulledApartBelowEscapeSpeedIsCapturedAndStaysBounded) {
  PairSetup setup;
  setup.separating_speed = 0.09;
  const auto scene = load_scene("captured", pair_scene(setup));
  Simulation sim(scene, dem::scene_particles(scene));
  const auto bridge = dem::form_bridge(1e-3, 1e-3, liquid_of(setup));
  const RunReport r = run(sim, static_cast<std::int64_t>(0.004 / sim.time_step()), 200);
  print("pulled apart at 0.09 m/s", r);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  EXPECT_TRUE(r.finite);
  EXPECT_LE(gap_of(sim), bridge.rupture_distance);
  EXPECT_TRUE(sim.neighbours().history(0).bridged);
  EXPECT_LE(r.drift(), 1e-3);
}

TEST(WetPair, ApproachLosesExactlyTheWorkOfTheHysteresisLoop) {
  PairSetup setup;
  setup.gap = 0.05e-3;
  setup.separating_speed = -0.3;
  const auto scene = load_scene("approach", pair_scene(setup));
  Simulation sim(scene, dem::scene_particles(scene));
  const auto liquid = liquid_of(setup);
  const auto bridge = dem::form_bridge(1e-3, 1e-3, liquid);
  const RunReport r = run_until_gap(sim, 1.2 * bridge.rupture_distance, 0.02);
  print("approach at 0.3 m/s, bounce, escape", r);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  // Born at D_birth, broken at D_rupt: the cycle costs W(D_birth) = 2.42e-8 J.
  const double birth = dem::birth_distance(1e-3, 1e-3, liquid);
  const double expected =
      std::sqrt(0.3 * 0.3 - 2 * capillary_energy(bridge, soulie, birth) / reduced_mass(sim));
  EXPECT_NEAR(separating_speed_of(sim), expected, 1e-3 * expected);
  EXPECT_NEAR(sim.energy().dissipated, capillary_energy(bridge, soulie, birth),
              1e-3 * capillary_energy(bridge, soulie, birth));
}

// Places the two fixed spheres at `gap` (largest double spacing whose computed gap is <= gap).
void hold_at(Simulation& sim, double gap) {
  auto& p = sim.particles();
  const double centre = p.radius[0] + p.radius[1] + gap;
  double x = p.position[0].x() + centre;
  while ((Vec3(x, 0, 0) - p.position[0]).norm() - p.radius[0] - p.radius[1] > gap) x = std::nextafter(x, 0.0);
  p.position[1].x() = x;
}

TEST(WetPair, BridgeHeldExactlyAtRuptureGapKeepsItsLastForceThenBreaks) {
  PairSetup setup;
  setup.fixed = true;
  const auto scene = load_scene("held", pair_scene(setup));
  Simulation sim(scene, dem::scene_particles(scene));
  ASSERT_TRUE(sim.neighbours().history(0).bridged);
  const auto bridge = dem::form_bridge(1e-3, 1e-3, liquid_of(setup));
  hold_at(sim, bridge.rupture_distance);
  sim.advance(1);
  sim.clock().initial_energy -= sim.energy().dissipated;  // moving the sphere released W(0)
  const RunReport held = run(sim, 1000, 100);
  print("held at D_rupt", held);
  ASSERT_TRUE(held.completed) << held.diagnostic;
  const std::size_t k = sim.neighbours().find(0, 1);
  ASSERT_NE(k, dem::NeighbourList::npos);
  EXPECT_TRUE(sim.neighbours().history(k).bridged);
  EXPECT_NEAR(sim.frame().force[1].x(), -3.89492e-5, 0.5e-10);  // pulled back towards i
  EXPECT_NEAR(sim.frame().force[0].x(), 3.89492e-5, 0.5e-10);
  sim.particles().position[1].x() += 1e-9;
  sim.advance(1);
  EXPECT_FALSE(sim.neighbours().history(sim.neighbours().find(0, 1)).bridged);
  EXPECT_EQ(sim.frame().force[1].norm(), 0.0);
}

struct Shape {
  double r_i, r_j, contact_angle_deg;
};

class WetPairShapes : public testing::TestWithParam<Shape> {};

TEST_P(WetPairShapes, HeadOnCollisionAndEscapeConserveEnergyButTheLoop) {
  PairSetup setup;
  setup.r_i = GetParam().r_i;
  setup.r_j = GetParam().r_j;
  setup.contact_angle_deg = GetParam().contact_angle_deg;
  setup.gap = 0.05e-3;
  setup.separating_speed = -0.4;
  const auto scene = load_scene("shapes", pair_scene(setup));
  Simulation sim(scene, dem::scene_particles(scene));
  const auto liquid = liquid_of(setup);
  const auto bridge = dem::form_bridge(setup.r_i, setup.r_j, liquid);
  const RunReport r = run_until_gap(sim, 1.2 * bridge.rupture_distance, 0.02);
  std::ostringstream name;
  name << "r_i " << setup.r_i << ", r_j " << setup.r_j << ", theta " << setup.contact_angle_deg << " deg";
  print(name.str(), r);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  EXPECT_TRUE(r.finite);
  const double loss = capillary_energy(bridge, soulie, dem::birth_distance(setup.r_i, setup.r_j, liquid));
  EXPECT_NEAR(sim.energy().dissipated, loss, 2e-3 * loss);
  EXPECT_GT(gap_of(sim), bridge.rupture_distance);
}

INSTANTIATE_TEST_SUITE_P(RadiiAndContactAngles, WetPairShapes,
                         testing::Values(Shape{1e-3, 1e-3, 0}, Shape{1e-3, 1e-3, 20},
                                         Shape{0.95e-3, 1.05e-3, 0}, Shape{0.8e-3, 1.2e-3, 40},
                                         Shape{1.2e-3, 0.8e-3, 80}));

}  // namespace
}  // namespace grainbridge::stability
