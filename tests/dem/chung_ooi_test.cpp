// Chung & Ooi (2011) impact benchmarks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

double contact_time_step(double r_eff, double m_eff, double y_eff, double v, double per_contact) {
  return hertz_impact(r_eff, m_eff, y_eff, v).duration / per_contact;
}

struct ElasticCase {
  const char* name;
  Material m;
  double radius, speed, overlap, force, duration;
};

TEST(ChungOoi, Test1ElasticPairImpactMatchesHertz) {
  const ElasticCase cases[] = {
      {"glass", material(48e9, 0.20, 2800, 1.0), 0.01, 10.0, 274.11e-6, 10.697e3, 40.34e-6},
      {"limestone", material(20e9, 0.25, 2500, 1.0), 0.01, 10.0, 368.30e-6, 7.108e3, 54.20e-6},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    Scene s = pair_impact(c.m, c.radius, c.speed, c.duration / 400.0);
    Simulation sim = make(s);
    const Impact hit = record_impact(sim, pair_overlap);
    EXPECT_NEAR(hit.max_overlap, c.overlap, 0.005 * c.overlap);
    EXPECT_NEAR(hit.max_force, c.force, 0.005 * c.force);
    EXPECT_NEAR(hit.duration, c.duration, 0.01 * c.duration);
    EXPECT_NEAR(-hit.velocity.x() / c.speed, 1.0, 1e-3);
  }
}

TEST(ChungOoi, Test2ElasticSphereOnRigidPlaneMatchesHertz) {
  const ElasticCase cases[] = {
      {"Al alloy", material(70e9, 0.30, 2699, 1.0), 0.10, 0.2, 49.717e-6, 11.370e3, 0.7317e-3},
      {"Mg alloy", material(40e9, 0.35, 1800, 1.0), 0.10, 0.2, 52.123e-6, 7.233e3, 0.7671e-3},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    Scene s = wall_impact(c.m, rigid(c.m), c.radius, Vec3(0, -c.speed, 0), c.duration / 400.0);
    Simulation sim = make(s);
    const Impact hit = record_impact(sim, plane_overlap);
    EXPECT_NEAR(hit.max_overlap, c.overlap, 0.005 * c.overlap);
    EXPECT_NEAR(hit.max_force, c.force, 0.005 * c.force);
    EXPECT_NEAR(hit.duration, c.duration, 0.01 * c.duration);
    EXPECT_NEAR(hit.velocity.y() / c.speed, 1.0, 1e-3);
  }
}

TEST(ChungOoi, Test3RestitutionOnPlaneEqualsInputForEveryCoefficient) {
  const Material materials[] = {material(380e9, 0.23, 4000, 1.0), material(100e9, 0.25, 7000, 1.0)};
  const double r = 2.5e-3, v = 3.9;
  for (Material m : materials) {
    for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      SCOPED_TRACE(e);
      m.restitution = e;
      const Material w = rigid(m);
      const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      const double dt = contact_time_step(r, mass, effective_youngs_modulus(m, w), v, 400.0);
      Simulation sim = make(wall_impact(m, w, r, Vec3(0, -v, 0), dt));
      const Impact hit = record_impact(sim, plane_overlap);
      EXPECT_NEAR(hit.velocity.y() / v, e, 0.005);
    }
  }
}

// Gross sliding (tan theta >= 3.5 mu (1 + e)): rigid-body impulse relations.
TEST(ChungOoi, Test4ObliqueImpactSlidingRegimeMatchesImpulseTheory) {
  Material m = material(380e9, 0.23, 4000, 0.98, 0.092);
  const Material w = rigid(m);
  const double r = 2.5e-3, v = 3.9;
  const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double dt = contact_time_step(r, mass, effective_youngs_modulus(m, w), v, 400.0);
  for (double angle_deg : {40.0, 50.0, 60.0, 70.0, 80.0}) {
    SCOPED_TRACE(angle_deg);
    const double theta = angle_deg * std::numbers::pi / 180.0;
    const Vec3 v0(v * std::sin(theta), -v * std::cos(theta), 0.0);
    Simulation sim = make(wall_impact(m, w, r, v0, dt));
    const Impact hit = record_impact(sim, plane_overlap);
    const double e_n = hit.velocity.y() / (v * std::cos(theta));
    const double e_t = hit.velocity.x() / v0.x();
    const double expected_e_t = 1.0 - m.sliding_friction * (1.0 + e_n) / std::tan(theta);
    const double expected_spin = 5.0 * m.sliding_friction * (1.0 + e_n) * v * std::cos(theta) / (2.0 * r);
    EXPECT_NEAR(e_t, expected_e_t, 0.01 * expected_e_t);
    // Sliding to +x on a floor spins the sphere clockwise about +z.
    EXPECT_NEAR(-hit.angular_velocity.z(), expected_spin, 0.01 * expected_spin);
    const double rebound = std::atan((hit.velocity.x() + r * hit.angular_velocity.z()) / hit.velocity.y());
    const double expected_rebound =
        std::atan((v0.x() * expected_e_t - r * expected_spin) / (e_n * v * std::cos(theta)));
    EXPECT_NEAR(rebound, expected_rebound, 0.01 * std::abs(expected_rebound) + 1e-3);
  }
}

TEST(ChungOoi, Test4AluminiumOxideReferenceValues) {
  Material m = material(380e9, 0.23, 4000, 0.98, 0.092);
  const double r = 2.5e-3, v = 3.9;
  const Material w = rigid(m);
  const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double dt = contact_time_step(r, mass, effective_youngs_modulus(m, w), v, 400.0);
  const double theta = 60.0 * std::numbers::pi / 180.0;
  Simulation sim = make(wall_impact(m, w, r, Vec3(v * std::sin(theta), -v * std::cos(theta), 0.0), dt));
  const Impact hit = record_impact(sim, plane_overlap);
  EXPECT_NEAR(hit.velocity.x() / (v * std::sin(theta)), 0.8948, 0.01 * 0.8948);
  EXPECT_NEAR(-hit.angular_velocity.z(), 355.2, 0.01 * 355.2);
}

// Surfaces co-moving at the contact: no tangential force, spins unchanged.
TEST(ChungOoi, Test7OppositeSpinsGiveNoTangentialForce) {
  const Material m = material(70e9, 0.33, 2700, 0.5, 0.4);
  const double r = 0.1, v = 0.2;
  for (double omega : {1.0, 10.0, 25.0}) {
    SCOPED_TRACE(omega);
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double dt = contact_time_step(0.5 * r, 0.5 * mass, effective_youngs_modulus(m, m), 2 * v, 200.0);
    Simulation sim = make(pair_impact(m, r, v, dt, Vec3(0, omega, 0), Vec3(0, -omega, 0)));
    const Impact hit = record_impact(sim, pair_overlap);
    EXPECT_LT(std::abs(hit.angular_velocity.y() - omega) / omega, 1e-6);
    EXPECT_LT(std::abs(hit.velocity.z()), 1e-9);
    EXPECT_LT(std::abs(hit.velocity.y()), 1e-9);
    EXPECT_NEAR(-hit.velocity.x() / v, 0.5, 0.005);
  }
}

}  // namespace
}  // namespace grainbridge::dem
