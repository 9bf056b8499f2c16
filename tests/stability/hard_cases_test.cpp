// Hard cases of the wet DEM: strong liquid on soft grains, wide size distributions, packings
// started with overlaps, a centrifuging drum. Each must finish with bounded energy or stop with
// the instability diagnostic; none may carry NaN on silently.
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "dem/contact/lubrication.hpp"
#include "tests/stability/stability_run.hpp"

namespace grainbridge::stability {
namespace {

struct Block {
  int per_side = 3;            // grains per lattice edge
  double spacing = 2.2e-3;     // lattice spacing (m)
  double radius = 1e-3;        // mean radius (m)
  double radius_spread = 0.0;  // radii uniform on r (1 +- spread)
  double speed = 0.0;          // random initial speeds up to this (m/s)
};

std::string lattice(const Block& b) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "[particles]\n";
  for (int i = 0; i < b.per_side; ++i)
    for (int j = 0; j < b.per_side; ++j)
      for (int k = 0; k < b.per_side; ++k) {
        s << "[[particles.list]]\nposition = [" << i * b.spacing << ", " << j * b.spacing << ", "
          << k * b.spacing << "]\nradius = " << b.radius * (1.0 + b.radius_spread * unit(rng))
          << "\nvelocity = [" << b.speed * unit(rng) << ", " << b.speed * unit(rng) << ", "
          << b.speed * unit(rng) << "]\n";
      }
  return s.str();
}

// Six planes enclosing the lattice with a margin of one spacing.
std::string box(const Block& b) {
  const double lo = -b.spacing, hi = b.per_side * b.spacing;
  std::ostringstream s;
  s.precision(17);
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      Vec3 normal = Vec3::Zero(), point = Vec3::Zero();
      normal[axis] = -side;
      point[axis] = side < 0 ? lo : hi;
      s << "[[walls]]\ntype = \"plane\"\npoint = [" << point.x() << ", " << point.y() << ", " << point.z()
        << "]\nnormal = [" << normal.x() << ", " << normal.y() << ", " << normal.z() << "]\n";
    }
  return s.str();
}

std::string material(double youngs_modulus, double restitution = 0.9) {
  std::ostringstream s;
  s << "[material]\nyoungs_modulus = " << youngs_modulus << "\nrestitution = " << restitution << "\n";
  return s.str();
}

std::string liquid(double surface_tension, double viscosity = 8.9e-4) {
  std::ostringstream s;
  s << "[liquid]\nsurface_tension = " << surface_tension << "\nviscosity = " << viscosity << "\n";
  return s.str();
}

RunReport run_for(const std::string& name, const std::string& toml, double duration) {
  const auto scene = load_scene(name, toml);
  Simulation sim(scene, dem::scene_particles(scene));
  const RunReport r = run(sim, static_cast<std::int64_t>(std::ceil(duration / sim.time_step())));
  print(name, r);
  return r;
}

constexpr double allowed_drift = 1e-2;

TEST(WetHardCases, StrongLiquidOnSoftGrainsPullsThemTogetherWithoutBlowingUp) {
  Block b;
  b.per_side = 2;
  b.spacing = 2.01e-3;  // gaps of 10 um, inside D_birth = 14 um: every neighbour bridges at once
  const RunReport r = run_for(
      "gamma-1-E-1e6", material(1e6) + lattice(b) + liquid(1.0) + "[guard]\nmax_overlap_ratio = 0.3\n", 0.05);
  EXPECT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, allowed_drift);
  EXPECT_GT(r.max_overlap_ratio, 0.01);  // the capillary force really squeezes these soft grains
}

// Under the default guard the bridges' squeeze is expected (docs/scenes.md, "[guard]"): the run
// must complete, not stop on an overlap the scene's own physics makes.
TEST(WetHardCases, StrongLiquidOnSoftGrainsUnderTheDefaultGuard) {
  Block b;
  b.per_side = 2;
  b.spacing = 2.01e-3;
  const RunReport r = run_for("gamma-1-E-1e6-default-guard", material(1e6) + lattice(b) + liquid(1.0), 0.05);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  EXPECT_GT(r.max_overlap_ratio, 0.05);  // beyond the former fixed guard
  expect_completed_or_diagnosed(r, allowed_drift);
}

// A soft-grain drum as a LIGGGHTS input has it (E = 5e6 Pa, e = 0.9, 3,125 beads of 2 mm +- 5 %,
// R = 48 mm, 5 d deep, dt = 2e-5 s), settling: beads landing at ~1 m/s overlap ~9 % of the radius
// by Hertz's law. The former fixed 5 % guard stopped it at step 1312; the derived one must not.
TEST(WetHardCases, SoftGrainDrumFromALiggghtsInputSettlesUnderTheDefaultGuard) {
  const std::string toml = material(5e6) +
                           "[particles]\ncount = 3125\ndiameter = 2.0e-3\nsize_spread = 0.05\n"
                           "[gravity]\n[drum]\nradius = 0.048\ndepth = 0.01\nspeed_rpm = 0.0\nlifters = 12\n"
                           "lifter_diameter = 2.0e-3\n[time]\nstep = 2e-5\n";
  const RunReport r = run_for("liggghts-soft-drum", toml, 2500 * 2e-5);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  EXPECT_GT(r.max_overlap_ratio, 0.05);  // what the former guard refused
  EXPECT_TRUE(r.finite);
}

TEST(WetHardCases, PolydisperseTwentyPercentSettlesInABox) {
  Block b;
  b.per_side = 4;
  b.radius_spread = 0.2;
  b.spacing = 2.5e-3;
  b.speed = 0.05;
  const std::string toml = material(1e7) + lattice(b) + box(b) + liquid(0.073) + "[gravity]\n";
  const RunReport r = run_for("polydisperse-20", toml, 0.05);
  EXPECT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, allowed_drift);
}

TEST(WetHardCases, DensePackingStartedWithOverlapsRelaxes) {
  Block b;
  b.spacing = 1.96e-3;  // 4 % of the radius overlap with each of up to 6 neighbours
  const RunReport r = run_for("overlapping-start", material(6e10) + lattice(b) + liquid(0.073), 2e-4);
  EXPECT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, allowed_drift);
  EXPECT_LE(r.max_overlap_ratio, 0.0401);  // overlaps only relax
}

// A viscous liquid (1 Pa s) on soft grains (E = 1e6 Pa), started in contact, i.e. at the
// lubrication cut-off. The Rayleigh step (27 us) is 25 times the lubrication bound (1.1 us), so the
// automatic step already follows the bound; the scene sets half of the smaller of the two, the
// bound computed here independently (lubrication_critical_time_step).
TEST(WetHardCases, ViscousLiquidOnSoftGrainsAtAStepBelowTheLubricationBound) {
  Block b;
  b.per_side = 2;
  b.spacing = 1.9999e-3;
  b.speed = 0.05;
  const std::string toml = material(1e6) + lattice(b) + liquid(0.073, 1.0);
  const auto scene = load_scene("viscous-auto-step", toml);
  const auto& l = scene.liquid->properties;
  const double m = 2460.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
  const double bound = dem::lubrication_critical_time_step(0.5e-3, m / 2, l);
  std::cout << "[stability] viscous-1-Pa-s-E-1e6: automatic step " << scene.time_step()
            << " s, lubrication bound " << bound << " s\n";
  std::ostringstream step;
  step << "[time]\nstep = " << 0.5 * std::min(bound, scene.time_step()) << "\n";
  const RunReport r = run_for("viscous-1-Pa-s-E-1e6", toml + step.str(), 0.01);
  EXPECT_TRUE(r.completed) << r.diagnostic;
  expect_completed_or_diagnosed(r, allowed_drift);
}

TEST(WetHardCases, PackingStartedBeyondTheOverlapGuardStopsWithTheDiagnostic) {
  Block b;
  b.spacing = 1.8e-3;  // 20 % overlap
  const RunReport r = run_for("overlap-beyond-guard", material(6e10) + lattice(b) + liquid(0.073), 1e-5);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.diagnostic.find("overlap"), std::string::npos) << r.diagnostic;
  EXPECT_TRUE(r.finite);
}

// Mean over grains of (distance from the axis, angular velocity about it).
std::pair<double, double> mean_orbit(const Simulation& sim) {
  const auto& p = sim.particles();
  double radius = 0.0, omega = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    const Vec3& x = p.position[i];
    const double rho2 = x.x() * x.x() + x.y() * x.y();
    radius += std::sqrt(rho2);
    omega += (x.x() * p.velocity[i].y() - x.y() * p.velocity[i].x()) / rho2;
  }
  return {radius / p.owned, omega / p.owned};
}

TEST(WetHardCases, CentrifugingDrumAboveFroudeOne) {
  // R = 15 mm at 500 rpm: Fr = omega^2 R / g = 4.2, the bed is plastered to the wall and turns with it.
  const std::string toml = material(1e8) +
                           "[particles]\ncount = 60\ndiameter = 2.0e-3\nsize_spread = 0.05\n"
                           "[drum]\nradius = 0.015\ndepth = 0.006\nspeed_rpm = 500.0\nlifters = 4\n"
                           "[time]\nsettle = 0.02\n[gravity]\n" +
                           liquid(0.073);
  const auto scene = load_scene("drum-Fr-4", toml);
  Simulation sim(scene, dem::scene_particles(scene));
  const RunReport r = run(sim, static_cast<std::int64_t>(std::ceil(0.3 / sim.time_step())));
  print("drum-Fr-4", r);
  expect_completed_or_diagnosed(r, allowed_drift);
  ASSERT_TRUE(r.completed) << r.diagnostic;
  const auto [radius, omega] = mean_orbit(sim);
  std::cout << "[stability] drum-Fr-4: mean distance from the axis " << radius << " m, mean angular velocity "
            << omega << " rad/s (drum " << scene.drum_omega() << " rad/s)\n";
  EXPECT_GT(radius, 0.015 - 2 * 2.1e-3);
  EXPECT_NEAR(omega, scene.drum_omega(), 0.05 * scene.drum_omega());
}

}  // namespace
}  // namespace grainbridge::stability
