// The contact sub-model registry and its two additions to Hertz and Soulie: Hooke's linear
// spring-dashpot (restitution, contact duration and energy against the closed-form linear
// oscillator) and the Willett et al. (2000) bridge (force at chosen scaled gaps, energy as the
// integral of the force, radii for unequal spheres and a wall).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "dem/contact/hertz_mindlin.hpp"
#include "dem/scene/scene.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;
constexpr double pi = std::numbers::pi;
constexpr double r1 = 1e-3;
const double bead_mass = 2460 * 4.0 / 3.0 * pi * r1 * r1 * r1;

TEST(ContactModels, EveryModelOfEveryKindIsRegisteredOnce) {
  std::set<std::string> seen;
  for (const SubModel& m : sub_models()) {
    EXPECT_TRUE(seen.insert(std::string(m.kind) + "/" + std::string(m.name)).second) << m.name;
    EXPECT_FALSE(m.explain.empty()) << m.name;
    EXPECT_FALSE(m.history.empty()) << m.name;
  }
  for (NormalModel n : {NormalModel::hertz, NormalModel::hooke})
    EXPECT_NO_THROW(sub_model("normal", normal_model_name(n)));
  for (RollingModel r : {RollingModel::none, RollingModel::epsd, RollingModel::epsd2})
    EXPECT_NO_THROW(sub_model("rolling", rolling_model_name(r)));
  for (CohesionModel c : {CohesionModel::none, CohesionModel::soulie, CohesionModel::willett})
    EXPECT_NO_THROW(sub_model("cohesion", cohesion_model_name(c)));
  EXPECT_THROW(sub_model("normal", "dmt"), std::out_of_range);
}

TEST(ContactModels, DispatchCallsTheInstantiationOfTheChosenModels) {
  for (NormalModel n : {NormalModel::hertz, NormalModel::hooke})
    for (RollingModel r : {RollingModel::none, RollingModel::epsd, RollingModel::epsd2})
      for (CohesionModel c : {CohesionModel::none, CohesionModel::soulie, CohesionModel::willett})
        for (bool l : {false, true}) {
          const ModelChoice got =
              dispatch_models(n, r, c, l, []<NormalModel N, RollingModel R, CohesionModel C, bool L>() {
                return ModelChoice{N, R, C, L};
              });
          EXPECT_EQ(got.normal, n);
          EXPECT_EQ(got.rolling, r);
          EXPECT_EQ(got.cohesion, c);
          EXPECT_EQ(got.lubrication, l);
        }
}

// ---- Hooke ----

ContactParameters hooke_parameters(double stiffness, double restitution) {
  ContactParameters p =
      contact_parameters(material(6e10, 0.25, 2460, restitution), material(6e10, 0.25, 2460, restitution));
  p.normal = NormalModel::hooke;
  p.hooke_stiffness = stiffness;
  return p;
}

Scene hooke_pair(double stiffness, double restitution, double approach, double steps_per_contact) {
  const double m_eff = 0.5 * bead_mass;
  const double contact_time = pi * std::sqrt(m_eff / stiffness);
  Scene s = pair_impact(material(6e10, 0.25, 2460, restitution), r1, 0.5 * approach,
                        contact_time / steps_per_contact);
  s.contact.normal = NormalModel::hooke;
  s.contact.stiffness = stiffness;
  return s;
}

TEST(Hooke, DampingGivesTheRestitutionOfTheLinearOscillatorExactly) {
  // x'' + (gamma/m) x' + (k/m) x = 0 ends its half period at exp(-gamma t_c / 2m) of the speed.
  const double k_n = 2e4, m_eff = 0.5 * bead_mass;
  for (double e : {0.3, 0.6, 0.9, 0.99}) {
    ContactKinematics kin{};
    kin.overlap = 1e-6;
    kin.r_eff = 0.5 * r1;
    kin.m_eff = m_eff;
    const NormalContact h = hooke_normal(kin, hooke_parameters(k_n, e));
    EXPECT_EQ(h.k_n, k_n);
    EXPECT_EQ(h.k_t, k_n);
    EXPECT_EQ(h.gamma_t, h.gamma_n);
    const double rate = h.gamma_n / (2.0 * m_eff);
    const double omega_d = std::sqrt(k_n / m_eff - rate * rate);
    EXPECT_NEAR(std::exp(-rate * pi / omega_d), e, 1e-13) << e;
  }
}

TEST(Hooke, PairImpactReboundsAtTheRestitutionAfterTheDampedHalfPeriod) {
  const double k_n = 2e4, m_eff = 0.5 * bead_mass, approach = 0.2;
  for (double e : {0.5, 0.9}) {
    Simulation sim = make(hooke_pair(k_n, e, approach, 400));
    const Impact hit = record_impact(sim, pair_overlap);
    const double beta = damping_beta(e), rate = -beta * std::sqrt(k_n / m_eff);  // gamma_n / 2m*
    const double omega_d = std::sqrt(k_n / m_eff - rate * rate);
    EXPECT_NEAR(-2.0 * hit.velocity.x() / approach, e, 2e-3) << e;
    EXPECT_NEAR(hit.duration, pi / omega_d, 5e-3 * pi / omega_d) << e;
  }
}

TEST(Hooke, ElasticImpactStoresTheKineticEnergyAsHalfKDeltaSquared) {
  const double k_n = 2e4, approach = 0.2;
  Simulation sim = make(hooke_pair(k_n, 1.0, approach, 2000));
  const double before = sim.energy().kinetic_translational;
  double peak_elastic = 0.0;
  const Impact hit = record_impact(sim, [&](const Simulation& s) {
    peak_elastic = std::max(peak_elastic, s.energy().elastic);
    return pair_overlap(s);
  });
  EXPECT_NEAR(peak_elastic, before, 1e-4 * before);
  EXPECT_NEAR(0.5 * k_n * hit.max_overlap * hit.max_overlap, before, 1e-4 * before);
  EXPECT_NEAR(hit.max_overlap, approach * std::sqrt(0.5 * bead_mass / k_n), 1e-4 * hit.max_overlap);
  EXPECT_LT(std::abs(sim.energy().dissipated) / before, 1e-6);
}

TEST(Hooke, CharacteristicVelocityStiffnessMatchesHertzsLargestOverlapAtThatSpeed) {
  ContactParameters p = hooke_parameters(0.0, 0.9);
  const double r_eff = 0.5 * r1, m_eff = 0.5 * bead_mass;
  for (double v : {0.05, 0.5, 2.0}) {
    p.characteristic_velocity = v;
    const double delta_hooke = v * std::sqrt(m_eff / hooke_stiffness(r_eff, m_eff, p));
    EXPECT_NEAR(delta_hooke, hertz_impact(r_eff, m_eff, p.y_eff, v).max_overlap, 1e-12 * delta_hooke) << v;
  }
}

TEST(Hooke, AutomaticStepFollowsTheSpringAndTheGuardItsOverlap) {
  Scene s = hooke_pair(1e7, 0.9, 0.2, 100);
  s.time.step.reset();
  s.time.rayleigh_fraction = 0.1;
  const double limit = std::sqrt(0.5 * bead_mass / 1e7);  // the pair; a wall contact (m* = m) is slower
  ASSERT_LT(limit, s.rayleigh_time());
  EXPECT_NEAR(s.hooke_time_limit(), limit, 1e-15);
  EXPECT_NEAR(s.time_step(), 0.1 * limit, 1e-15);
  Scene hertz = s;
  hertz.contact = ContactSettings{};
  EXPECT_TRUE(std::isinf(hertz.hooke_time_limit()));
}

// ---- Willett ----

LiquidProperties willett_water() {
  LiquidProperties l;
  l.surface_tension = 0.073;
  l.law = CohesionModel::willett;
  return l;
}

constexpr CohesionModel willett = CohesionModel::willett;

TEST(Willett, ForceAtScaledGapsZeroOneAndTwo) {
  // F / (2 pi R gamma cos theta) = 1 / (1 + 1.05 S + 2.5 S^2), S = s sqrt(R / V_b)
  LiquidProperties l = willett_water();
  l.contact_angle = pi / 6.0;
  const CapillaryBridge b = form_bridge(r1, r1, l);
  const double v_b = bridge_volume(r1, r1, l);
  const double f0 = 2.0 * pi * r1 * 0.073 * std::cos(pi / 6.0);
  const double unit_gap = std::sqrt(v_b / r1);  // S = 1
  EXPECT_NEAR(capillary_force(b, willett, 0.0), f0, 1e-15);
  EXPECT_NEAR(capillary_force(b, willett, -1e-6), f0, 1e-15);  // overlapping: the contact value
  EXPECT_NEAR(capillary_force(b, willett, unit_gap), f0 / 4.55, 1e-12 * f0);
  EXPECT_NEAR(capillary_force(b, willett, 2.0 * unit_gap), f0 / 13.1, 1e-12 * f0);
  EXPECT_NEAR(b.rupture_distance, (1.0 + pi / 12.0) * std::cbrt(v_b), 1e-18);
  EXPECT_EQ(capillary_force<CohesionModel::willett>(b, unit_gap), capillary_force(b, willett, unit_gap));
}

TEST(Willett, WorkedValuesOfDocsWetPhysics) {
  // docs/wet-physics.md, "Two bridge laws": gamma = 0.073 N/m, theta = 0, two 1 mm beads, the
  // default bridge (0.05 of each grain's 2 % liquid).
  const CapillaryBridge b = form_bridge(r1, r1, willett_water());
  EXPECT_NEAR(capillary_force(b, willett, 0.0), 4.58673e-4, 1e-9);
  EXPECT_NEAR(capillary_force(b, willett, 0.05e-3), 1.97735e-4, 1e-9);
  EXPECT_NEAR(b.rupture_distance, 0.203098e-3, 1e-9);
  EXPECT_NEAR(capillary_force(b, willett, b.rupture_distance), 2.93284e-5, 1e-10);
  EXPECT_NEAR(capillary_energy(b, willett, 0.0), 2.79091e-8, 1e-13);
}

TEST(Willett, UnequalSpheresTakeTheHarmonicRadiusAndAWallTwiceTheGrains) {
  const LiquidProperties l = willett_water();
  const double r_i = 0.9e-3, r_j = 1.2e-3, harmonic = 2.0 * r_i * r_j / (r_i + r_j);
  EXPECT_NEAR(capillary_force(form_bridge(r_i, r_j, l), willett, 0.0), 2.0 * pi * harmonic * 0.073, 1e-15);
  EXPECT_NEAR(form_bridge(r_i, r_j, l).gap_scale, std::sqrt(harmonic / bridge_volume(r_i, r_j, l)), 1e-9);
  const CapillaryBridge wall = form_wall_bridge(r_i, l);
  EXPECT_NEAR(capillary_force(wall, willett, 0.0), 2.0 * pi * 2.0 * r_i * 0.073,
              1e-15);  // sphere-plane: 4 pi r gamma
  EXPECT_NEAR(wall.gap_scale, std::sqrt(2.0 * r_i / wall_bridge_volume(r_i, l)), 1e-9);
}

double simpson(const CapillaryBridge& b, double from, double to, int intervals) {
  const double h = (to - from) / intervals;
  double sum = capillary_force(b, willett, from) + capillary_force(b, willett, to);
  for (int k = 1; k < intervals; ++k) sum += (k % 2 ? 4.0 : 2.0) * capillary_force(b, willett, from + k * h);
  return sum * h / 3.0;
}

TEST(Willett, EnergyIsTheWorkToPullTheBridgeToRupture) {
  const CapillaryBridge b = form_bridge(r1, 1.1e-3, willett_water());
  for (double gap : {0.0, 0.01e-3, 0.05e-3, 0.5 * b.rupture_distance}) {
    const double work = simpson(b, gap, b.rupture_distance, 2000);
    EXPECT_NEAR(capillary_energy(b, willett, gap), work, 1e-10 * work) << gap;
  }
  EXPECT_NEAR(capillary_energy(b, willett, b.rupture_distance), 0.0,
              1e-15 * capillary_energy(b, willett, 0.0));
  const double overlap = 2e-6;  // the constant contact force over the overlap
  EXPECT_NEAR(capillary_energy(b, willett, -overlap),
              capillary_energy(b, willett, 0.0) + capillary_force(b, willett, 0.0) * overlap, 1e-15);
}

TEST(Willett, RupturesWhereSoulieDoesAndAgreesWithItAtContactWithinAFifth) {
  // Both give about 2 pi R gamma at contact (Soulie's fit 0.88 of it for this bridge); Willett's
  // decays as 1/(1 + 1.05 S + 2.5 S^2), Soulie's exponentially to a finite value at rupture.
  LiquidProperties soulie_law = willett_water();
  soulie_law.law = CohesionModel::soulie;
  const CapillaryBridge w = form_bridge(r1, r1, willett_water()), s = form_bridge(r1, r1, soulie_law);
  EXPECT_EQ(w.rupture_distance, s.rupture_distance);
  EXPECT_NEAR(capillary_force(w, willett, 0.0) / capillary_force(s, CohesionModel::soulie, 0.0), 1.0, 0.2);
  EXPECT_GT(capillary_force(w, willett, w.rupture_distance), 0.0);
}

// A wet soft drum on every new kernel: Hooke contacts with Willett bridges give the same state on
// one and two threads, and the bridges pull.
TEST(Willett, HookeAndWillettDrumIsBitwiseIndependentOfTheThreadCount) {
  Scene s = soft_drum_scene({0.025, 0.008, 6, 0.005, 30.0, 800, 7});
  s.gravity *= 5.0;
  s.max_overlap_ratio = 0.2;
  s.contact.normal = NormalModel::hooke;
  s.contact.characteristic_velocity = 0.5;
  LiquidSettings wet;
  wet.properties = willett_water();
  s.liquid = wet;
  auto state_after = [&](int threads) {
    omp_set_num_threads(threads);
    Simulation sim = make(s);
    sim.advance(700);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_FALSE(sim.instability()) << sim.instability()->reason;
    return sim;
  };
  const Simulation one = state_after(1), two = state_after(2);
  EXPECT_EQ(one.models().normal, NormalModel::hooke);
  EXPECT_EQ(one.models().cohesion, CohesionModel::willett);
  std::size_t pulling = 0;
  for (const auto& f : two.frame().contacts.force_capillary) pulling += f.squaredNorm() > 0.0;
  EXPECT_GT(pulling, 50u);  // 73 when written
  for (std::size_t i = 0; i < one.particles().size(); ++i)
    ASSERT_EQ(one.particles().position[i], two.particles().position[i]) << "particle " << i;
}

TEST(ContactModels, SceneKeysChooseTheModelsAndResolvedTomlKeepsThem) {
  const std::string text = R"(name = "wet_hooke"
[contact]
normal = "hooke"
stiffness = 500.0
cohesion = "willett"
[particles]
count = 50
[liquid]
surface_tension = 0.05
[gravity]
[drum]
radius = 0.02
depth = 0.006
)";
  const Scene s = parse_scene_text(text, "scene.toml");
  EXPECT_EQ(s.contact.normal, NormalModel::hooke);
  EXPECT_EQ(s.contact.stiffness, 500.0);
  EXPECT_EQ(s.liquid->properties.law, CohesionModel::willett);
  const Scene again = parse_scene_text(resolved_toml(s), "resolved.toml");
  EXPECT_EQ(again.contact.normal, NormalModel::hooke);
  EXPECT_EQ(again.contact.stiffness, 500.0);
  EXPECT_EQ(again.liquid->properties.law, CohesionModel::willett);
  EXPECT_EQ(resolved_toml(again), resolved_toml(s));
}

}  // namespace
}  // namespace grainbridge::dem
