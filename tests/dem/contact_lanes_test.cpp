// The AVX pair and wall kernels against the scalar one: every lane bitwise as contact_forces computes it.
#include "dem/contact/contact_lanes.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "dem/contact/contact_kernel.hpp"
#include "dem_test_support.hpp"

namespace grainbridge::dem {
namespace {

using namespace testing;

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

#define EXPECT_BITS(a, b) EXPECT_EQ(bits(a), bits(b)) << #a " = " << (a) << ", scalar " << (b)

void expect_bits(const Vec3& a, const Vec3& b, const char* what) {
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(bits(a[c]), bits(b[c])) << what << "[" << c << "] " << a[c] << " vs " << b[c];
}

struct RandomPair {
  Vec3 x_i, v_i, omega_i, x_j, v_j, omega_j, tangential, rolling;
  double r_i, m_i, r_j, m_j;
};

// Beads of 2 mm +-5 % overlapping by up to 2 % of a radius, in any direction, with velocities and
// springs large enough that some lanes slide and some hit the rolling cap.
RandomPair random_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), spread(0.95, 1.05), depth(1e-7, 2e-5);
  const auto vec = [&](double scale) {
    const double x = unit(rng), y = unit(rng), z = unit(rng);
    return Vec3(scale * x, scale * y, scale * z);
  };
  RandomPair p;
  p.r_i = 1e-3 * spread(rng), p.r_j = 1e-3 * spread(rng);
  p.m_i = 2460 * 4.19 * p.r_i * p.r_i * p.r_i, p.m_j = 2460 * 4.19 * p.r_j * p.r_j * p.r_j;
  p.x_i = vec(0.05);
  const Vec3 n = vec(1.0).normalized();
  p.x_j = p.x_i - n * (p.r_i + p.r_j - depth(rng));
  p.v_i = vec(0.5), p.v_j = vec(0.5), p.omega_i = vec(300.0), p.omega_j = vec(300.0);
  p.tangential = vec(2e-6), p.rolling = vec(2e-7);
  return p;
}

// Soft glass (E = 5e6 Pa, mu = 0.5, mu_r = 0.02, EPSD damping 0.3); the rolling model is the
// kernel's template argument, so `none` only needs some model here.
ContactParameters soft_glass(RollingModel rolling) {
  Material m = material(5e6, 0.25, 2460, 0.9, 0.5, 0.02,
                        rolling == RollingModel::none ? RollingModel::epsd2 : rolling);
  m.rolling_damping = 0.3;
  return contact_parameters(m, m);
}

Vec3 lane_vec(const PackLaneVec& a, std::size_t l) { return Vec3(a[0][l], a[1][l], a[2][l]); }

// The particles and histories a pack's lanes read. Lane l's particles i and j differ from each
// other and from l, and so does its history entry from l, so a lane that read another's would show.
struct PackedBodies {
  static constexpr std::size_t count = 2 * pack_width;
  std::vector<Vec3> x = std::vector<Vec3>(count), v = x, omega = x;
  std::vector<double> r = std::vector<double>(count), m = r;
  std::vector<PairHistory> history = std::vector<PairHistory>(pack_width);  // wall slots'
  std::vector<PairSprings> springs = std::vector<PairSprings>(pack_width);  // listed pairs', as the list
  std::vector<BridgeState> bridges = std::vector<BridgeState>(pack_width);  // keeps them

  static std::size_t row(std::size_t l) { return pack_width + l; }
  static std::size_t partner(std::size_t l) { return pack_width - 1 - l; }
  static std::size_t entry(std::size_t l) { return (l + 1) % pack_width; }
  ParticleColumns columns() const { return {x.data(), v.data(), omega.data(), r.data(), m.data()}; }
  void set(std::size_t p, const Vec3& x_p, const Vec3& v_p, const Vec3& omega_p, double r_p, double m_p) {
    x[p] = x_p, v[p] = v_p, omega[p] = omega_p, r[p] = r_p, m[p] = m_p;
  }
  // Pair q with history h as lane l of `pack`.
  void place(PairPack& pack, std::size_t l, const RandomPair& q, const PairHistory& h) {
    set(row(l), q.x_i, q.v_i, q.omega_i, q.r_i, q.m_i);
    set(partner(l), q.x_j, q.v_j, q.omega_j, q.r_j, q.m_j);
    springs[entry(l)] = h, bridges[entry(l)] = h;  // its two parts, as the list keeps them
    pack.particles = columns(), pack.springs = springs.data(), pack.bridges = bridges.data();
    pack.i[l] = row(l), pack.j[l] = partner(l), pack.entry[l] = entry(l);
    pack.dist2[l] = (q.x_i - q.x_j).squaredNorm();
  }
  // Bead i of q, with history h, touching a wall as lane l of `pack`.
  void place(WallPack& pack, std::size_t l, const RandomPair& q, const PairHistory& h) {
    set(row(l), q.x_i, q.v_i, q.omega_i, q.r_i, q.m_i);
    history[entry(l)] = h;
    pack.particles = columns();
    pack.i[l] = row(l), pack.history[l] = &history[entry(l)];
  }
};

PairHistory springs(const RandomPair& q) {
  PairHistory h;
  h.tangential = q.tangential, h.rolling = q.rolling;
  return h;
}

// Column l of a pair pack against the scalar kernel's forces f and history h after the step.
void expect_pair_lane(const PairPack& pack, std::size_t l, const ContactKinematics& k, const ContactForces& f,
                      const PairHistory& h) {
  expect_bits(lane_vec(pack.on_i, l), f.normal * k.n + f.tangential, "on_i");
  expect_bits(lane_vec(pack.torque_i, l), f.torque_i, "torque_i");
  expect_bits(lane_vec(pack.torque_j, l), f.torque_j, "torque_j");
  expect_bits(lane_vec(pack.tangential, l), h.tangential, "tangential spring");
  expect_bits(lane_vec(pack.rolling, l), h.rolling, "rolling spring");
  EXPECT_BITS(pack.normal[l], f.normal);
  EXPECT_BITS(pack.overlap[l], k.overlap);
  EXPECT_BITS(pack.normal_damping[l], f.losses.normal_damping);
  EXPECT_BITS(pack.tangential_loss[l], f.losses.tangential);
  EXPECT_BITS(pack.rolling_loss[l], f.losses.rolling);
}

template <RollingModel Rolling>
void expect_lanes_match_scalar(double dt) {
  using E = Effects<NormalModel::hertz, Rolling, CohesionModel::none, false>;
  const ContactParameters params = soft_glass(Rolling);
  std::mt19937_64 rng(11);
  int sliding = 0, rolling_at_cap = 0;
  for (int trial = 0; trial < 500; ++trial) {
    PairPack pack;
    PackedBodies bodies;
    RandomPair pair[pack_width];
    for (std::size_t l = 0; l < pack_width; ++l) {
      pair[l] = random_pair(rng);
      bodies.place(pack, l, pair[l], springs(pair[l]));
    }
    dry_hertz_pack(Rolling, pack, params, dt);
    for (std::size_t l = 0; l < pack_width; ++l) {
      const RandomPair& q = pair[l];
      const Body bi{q.x_i, q.v_i, q.omega_i, q.r_i, q.m_i}, bj{q.x_j, q.v_j, q.omega_j, q.r_j, q.m_j};
      ContactKinematics k;
      ASSERT_TRUE(pair_kinematics(bi, bj, k));
      ASSERT_GT(k.overlap, 0.0);
      PairHistory h = springs(q);
      const ContactForces f = contact_forces<E>(
          k, h, params, LiquidContext{}, rolling_inertia(q.m_i, q.r_i, q.m_j, q.r_j),
          -std::numeric_limits<double>::infinity(), [] { return CapillaryBridge{}; }, dt, false);
      const Vec3 tangential_after = q.tangential + k.v_tc * dt;
      sliding += h.tangential.squaredNorm() <
                 0.999 * (tangential_after - tangential_after.dot(k.n) * k.n).squaredNorm();
      rolling_at_cap += Rolling != RollingModel::none && h.rolling.norm() < 0.999 * q.rolling.norm();
      expect_pair_lane(pack, l, k, f, h);
      if (::testing::Test::HasFailure()) return;
    }
  }
  if (dt > 0.0) {  // both branches of each cap were taken
    EXPECT_GT(sliding, 100);
    EXPECT_LT(sliding, 1900);
    if (Rolling != RollingModel::none) {
      EXPECT_GT(rolling_at_cap, 100);
    }
  }
}

// A bead pressed into a wall of any orientation, the wall moving as a drum's surface does.
template <RollingModel Rolling>
void expect_wall_lanes_match_scalar(double dt) {
  using E = Effects<NormalModel::hertz, Rolling, CohesionModel::none, false>;
  const ContactParameters params = soft_glass(Rolling);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> depth(1e-7, 2e-5);
  int sliding = 0;
  for (int trial = 0; trial < 500; ++trial) {
    WallPack pack;
    PackedBodies bodies;
    RandomPair bead[pack_width];
    Vec3 normal[pack_width], wall_velocity[pack_width];
    double overlap[pack_width];
    for (std::size_t l = 0; l < pack_width; ++l) {
      const RandomPair& q = bead[l] = random_pair(rng);
      normal[l] = (q.x_i - q.x_j).normalized(), wall_velocity[l] = q.v_j, overlap[l] = depth(rng);
      bodies.place(pack, l, q, springs(q));
      for (int c = 0; c < 3; ++c) pack.n[c][l] = normal[l][c], pack.wall_velocity[c][l] = wall_velocity[l][c];
      pack.overlap[l] = overlap[l];
    }
    dry_hertz_wall_pack(Rolling, pack, params, dt);
    for (std::size_t l = 0; l < pack_width; ++l) {
      const RandomPair& q = bead[l];
      const Body bi{q.x_i, q.v_i, q.omega_i, q.r_i, q.m_i};
      ContactKinematics k;
      wall_kinematics(bi, normal[l], overlap[l], wall_velocity[l], k);
      PairHistory h = springs(q);
      const ContactForces f = contact_forces<E>(
          k, h, params, LiquidContext{}, 1.4 * q.m_i * q.r_i * q.r_i,
          -std::numeric_limits<double>::infinity(), [] { return CapillaryBridge{}; }, dt, true);
      const Vec3 tangential_after = q.tangential + k.v_tc * dt;
      sliding += h.tangential.squaredNorm() <
                 0.999 * (tangential_after - tangential_after.dot(k.n) * k.n).squaredNorm();
      const auto lane = [&](const PackLaneVec& a) { return lane_vec(a, l); };
      expect_bits(lane(pack.force_normal), f.normal * k.n, "force_normal");
      expect_bits(lane(pack.force_tangential), f.tangential, "force_tangential");
      expect_bits(lane(pack.torque_i), f.torque_i, "torque_i");
      expect_bits(lane(pack.tangential), h.tangential, "tangential spring");
      expect_bits(lane(pack.rolling), h.rolling, "rolling spring");
      EXPECT_BITS(pack.elastic_energy[l], f.elastic_energy);
      EXPECT_BITS(pack.normal_damping[l], f.losses.normal_damping);
      EXPECT_BITS(pack.tangential_loss[l], f.losses.tangential);
      EXPECT_BITS(pack.rolling_loss[l], f.losses.rolling);
      if (::testing::Test::HasFailure()) return;
    }
  }
  if (dt > 0.0) {
    EXPECT_GT(sliding, 100);
    EXPECT_LT(sliding, 1900);
  }
}

// Wet pairs from 2e-5 m of overlap to beyond their bridge's rupture distance, bridged or not, with
// the bridge state advanced as the pair loop advances it before packing.
template <RollingModel Rolling, CohesionModel Law, bool Lubricated = false>
void expect_wet_lanes_match_scalar(double friction_total_weight, double dt) {
  using E = Effects<NormalModel::hertz, Rolling, Law, Lubricated>;
  const ContactParameters params = soft_glass(Rolling);
  LiquidContext liquid;
  liquid.properties.surface_tension = 0.073;
  liquid.properties.law = Law == CohesionModel::none ? CohesionModel::soulie : Law;
  liquid.properties.viscosity = Lubricated ? 1e-3 : 0.0;
  liquid.friction_total_weight = friction_total_weight;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int touching = 0, pulling_apart = 0;
  for (int trial = 0; trial < 500; ++trial) {
    WetPairPack pack;
    PackedBodies bodies;
    RandomPair pair[pack_width];
    PairHistory before[pack_width];
    for (std::size_t l = 0; l < pack_width; ++l) {
      RandomPair& q = pair[l] = random_pair(rng);
      const Vec3 n = (q.x_i - q.x_j).normalized();
      const double rupture = form_bridge(q.r_i, q.r_j, liquid.properties).rupture_distance;
      const double gap = -2e-5 + unit(rng) * (1.1 * rupture + 2e-5);
      q.x_j = q.x_i - n * (q.r_i + q.r_j + gap);
      PairHistory& h = before[l] = springs(q);
      h.bridged = unit(rng) < 0.7;
      if (h.bridged) h.bridge = form_bridge(q.r_i, q.r_j, liquid.properties);
      const double dist2 = (q.x_i - q.x_j).squaredNorm();
      const double pack_gap = -(q.r_i + q.r_j - std::sqrt(dist2));
      const bool present = bridge_present_after(
          h.bridged, pack_gap, birth_distance(q.r_i, q.r_j, liquid.properties), h.bridge.rupture_distance);
      PairHistory advanced = h;  // as the pair loop leaves it for the lanes
      if (present && !h.bridged) advanced.bridge = form_bridge(q.r_i, q.r_j, liquid.properties);
      advanced.bridged = present;
      bodies.place(pack, l, q, advanced);
      ASSERT_EQ(bits(pack.dist2[l]), bits(dist2));
    }
    wet_hertz_pack(Rolling, pack, params,
                   WetLaw{Law, friction_total_weight, Lubricated, liquid.properties.viscosity,
                          liquid.properties.min_separation_ratio},
                   dt);
    for (std::size_t l = 0; l < pack_width; ++l) {
      const RandomPair& q = pair[l];
      const Body bi{q.x_i, q.v_i, q.omega_i, q.r_i, q.m_i}, bj{q.x_j, q.v_j, q.omega_j, q.r_j, q.m_j};
      ContactKinematics k;
      ASSERT_TRUE(pair_kinematics(bi, bj, k));
      PairHistory h = before[l];
      const ContactForces f = contact_forces<E>(
          k, h, params, liquid, rolling_inertia(q.m_i, q.r_i, q.m_j, q.r_j),
          birth_distance(q.r_i, q.r_j, liquid.properties),
          [&] { return form_bridge(q.r_i, q.r_j, liquid.properties); }, dt, false);
      touching += k.overlap > 0.0;
      pulling_apart += k.overlap <= 0.0 && h.bridged;
      EXPECT_EQ(bodies.bridges[PackedBodies::entry(l)].bridged, h.bridged);
      expect_pair_lane(pack, l, k, f, h);
      EXPECT_BITS(pack.lubrication_loss[l], f.losses.lubrication);
      if (::testing::Test::HasFailure()) return;
    }
  }
  EXPECT_GT(touching, 100);
  EXPECT_GT(pulling_apart, 100);
}

class ContactLanes : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!pack_kernel_available()) GTEST_SKIP() << "this processor has no AVX; runs take the scalar kernel";
  }
};

// Each rolling model, and the evaluation of the initial state (dt = 0: the springs do not advance).
TEST_F(ContactLanes, PairLanesAreTheScalarKernelBitForBit) {
  expect_lanes_match_scalar<RollingModel::epsd2>(2e-5);
  expect_lanes_match_scalar<RollingModel::epsd>(2e-5);
  expect_lanes_match_scalar<RollingModel::none>(2e-5);
  expect_lanes_match_scalar<RollingModel::epsd2>(0.0);
}

TEST_F(ContactLanes, WallLanesAreTheScalarKernelBitForBit) {
  expect_wall_lanes_match_scalar<RollingModel::epsd2>(2e-5);
  expect_wall_lanes_match_scalar<RollingModel::epsd>(2e-5);
  expect_wall_lanes_match_scalar<RollingModel::none>(2e-5);
  expect_wall_lanes_match_scalar<RollingModel::epsd2>(0.0);
}

// Both bridge laws, friction capped by the contact force (weight 0) or the total normal force (1).
TEST_F(ContactLanes, WetLanesAreTheScalarKernelBitForBit) {
  expect_wet_lanes_match_scalar<RollingModel::epsd2, CohesionModel::soulie>(0.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::epsd2, CohesionModel::soulie>(1.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::epsd, CohesionModel::willett>(1.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::none, CohesionModel::soulie>(0.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::epsd2, CohesionModel::soulie>(0.0, 0.0);
}

// Lubrication (1 mPa s) with either bridge law, and alone.
TEST_F(ContactLanes, LubricatedLanesAreTheScalarKernelBitForBit) {
  expect_wet_lanes_match_scalar<RollingModel::epsd2, CohesionModel::soulie, true>(0.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::epsd, CohesionModel::willett, true>(1.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::epsd2, CohesionModel::none, true>(0.0, 2e-5);
  expect_wet_lanes_match_scalar<RollingModel::none, CohesionModel::soulie, true>(0.0, 0.0);
}

}  // namespace
}  // namespace grainbridge::dem
