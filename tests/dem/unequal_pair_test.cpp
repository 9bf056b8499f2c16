// Contacts between spheres of different size: the effective radius and mass, the lever arms and
// the contact-point velocity. With equal spheres R* = r/2 and m* = m/2 whichever radius or mass
// the formula takes twice, so only an unequal pair shows a wrong one.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

constexpr double r_big = 1e-3, r_small = 0.5e-3, density = 2460;

double sphere_mass(double r) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// R* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j), lever arms r - delta/2, and the relative
// velocity of the two contact points, v_i + omega_i x (-c_i n) - (v_j + omega_j x (c_j n)), less
// its normal part: what the tangential spring and the friction cap act on.
TEST(UnequalPair, KinematicsTakeTheReducedRadiusAndMassAndTheContactPointVelocity) {
  const double overlap = 2e-6;
  const double m_big = sphere_mass(r_big), m_small = sphere_mass(r_small);
  const Vec3 x_i(0.0, 0.0, 0.0), x_j(-(r_big + r_small - overlap), 0.0, 0.0);
  const Vec3 v_i(0.01, 0.02, -0.03), v_j(-0.04, 0.005, 0.01);
  const Vec3 omega_i(3.0, -7.0, 11.0), omega_j(-5.0, 2.0, 13.0);
  ContactKinematics k{};
  ASSERT_TRUE(pair_kinematics({x_i, v_i, omega_i, r_big, m_big}, {x_j, v_j, omega_j, r_small, m_small}, k));
  EXPECT_NEAR(k.r_eff, r_big * r_small / (r_big + r_small), 1e-15 * r_small);
  EXPECT_NEAR(k.m_eff, m_big * m_small / (m_big + m_small), 1e-14 * m_small);
  EXPECT_NEAR(k.overlap, overlap, 1e-18);
  const double c_i = r_big - 0.5 * overlap, c_j = r_small - 0.5 * overlap;
  EXPECT_NEAR(k.c_i, c_i, 1e-18);
  EXPECT_NEAR(k.c_j, c_j, 1e-18);
  const Vec3 n = Vec3::UnitX();
  const Vec3 point_i = v_i + omega_i.cross(-c_i * n), point_j = v_j + omega_j.cross(c_j * n);
  const Vec3 slip = (point_i - point_j) - (point_i - point_j).dot(n) * n;
  EXPECT_NEAR((k.v_tc - slip).norm(), 0.0, 1e-15);
  EXPECT_NEAR(k.v_n, (v_i - v_j).dot(n), 1e-17);
}

// Two spheres of different size approaching at relative speed v, centre of mass at rest.
Scene unequal_impact(const Material& m, double v, double dt) {
  Scene s = bare_scene(m, dt);
  const double m_big = sphere_mass(r_big), m_small = sphere_mass(r_small);
  const double v_big = v * m_small / (m_big + m_small), v_small = v * m_big / (m_big + m_small);
  const double gap = 2.0 * v * dt;
  s.particles.push_back(sphere(Vec3(-r_big - gap, 0, 0), Vec3(v_big, 0, 0), r_big));
  s.particles.push_back(sphere(Vec3(r_small, 0, 0), Vec3(-v_small, 0, 0), r_small));
  return s;
}

HertzImpact expected_hertz(const Material& m, double v) {
  const double m_big = sphere_mass(r_big), m_small = sphere_mass(r_small);
  return hertz_impact(r_big * r_small / (r_big + r_small), m_big * m_small / (m_big + m_small),
                      effective_youngs_modulus(m, m), v);
}

double relative_speed(const Simulation& sim) {
  return sim.particles().velocity[1].x() - sim.particles().velocity[0].x();
}

// Hertz's largest overlap (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5) and contact time 2.9432 delta / v
// for the reduced radius and mass; a wrong R* or m* shifts both by the 1/5 power of its error.
TEST(UnequalPair, ElasticImpactLastsHertzsTimeForTheReducedRadiusAndMass) {
  const Material elastic = material(6e10, 0.25, density, 1.0);
  const double v = 0.2;
  const HertzImpact hertz = expected_hertz(elastic, v);
  Simulation sim = make(unequal_impact(elastic, v, hertz.duration / 400.0));
  const Impact hit = record_impact(sim, pair_overlap);
  EXPECT_NEAR(hit.max_overlap, hertz.max_overlap, 0.005 * hertz.max_overlap);
  EXPECT_NEAR(hit.max_force, hertz.max_force, 0.005 * hertz.max_force);
  EXPECT_NEAR(hit.duration, hertz.duration, 0.01 * hertz.duration);
  EXPECT_NEAR(relative_speed(sim) / v, 1.0, 1e-3);
}

// The viscoelastic damping gamma_n = -2 sqrt(5/6) beta sqrt(2 Y* m* sqrt(R* delta)) restitutes e
// only with the reduced mass of the pair that moves: m* from a wrong mass changes the rebound.
TEST(UnequalPair, DampedImpactReboundsAtTheInputRestitution) {
  for (double e : {0.9, 0.5}) {
    SCOPED_TRACE(e);
    const Material m = material(6e10, 0.25, density, e);
    const double v = 0.1;
    Simulation sim = make(unequal_impact(m, v, expected_hertz(m, v).duration / 200.0));
    record_impact(sim, pair_overlap);
    EXPECT_NEAR(relative_speed(sim) / v, e, 0.002);
  }
}

}  // namespace
}  // namespace grainbridge::dem
