// Cost of the wet pair force (Hertz-Mindlin + capillary bridge + lubrication) against the dry one
// (Hertz-Mindlin only) over the same pairs. The spec allows the wet kernel 1.5x the dry cost.
// Pairs mimic a dense wet bed of 2 mm beads: half touching, half separated within the bridge
// range, all bridged in the wet case.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>  // cross(), used by contact_kinematics.hpp
#include <random>
#include <vector>

#include "dem/contact/capillary_bridge.hpp"
#include "dem/contact/hertz_mindlin.hpp"
#include "dem/contact/lubrication.hpp"

namespace grainbridge::dem {
namespace {

constexpr CohesionModel soulie = CohesionModel::soulie;

struct PairSample {
  Vec3 x_i, x_j, v_i, v_j, w_i, w_j;
  double r_i, r_j, m_i, m_j;
  Vec3 xi = Vec3::Zero();
  CapillaryBridge bridge;
  bool bridged = false;
};

LiquidProperties water() {
  LiquidProperties liquid;
  liquid.surface_tension = 0.073;
  liquid.viscosity = 8.9e-4;
  return liquid;
}

std::vector<PairSample> dense_wet_pairs(std::size_t count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(0.95e-3, 1.05e-3), unit(-1.0, 1.0);
  std::uniform_real_distribution<double> gap(-2e-6, 0.15e-3);
  std::vector<PairSample> pairs(count);
  for (std::size_t p = 0; p < count; ++p) {
    auto& s = pairs[p];
    s.r_i = radius(rng);
    s.r_j = radius(rng);
    s.m_i = 2460.0 * 4.18879 * s.r_i * s.r_i * s.r_i;
    s.m_j = 2460.0 * 4.18879 * s.r_j * s.r_j * s.r_j;
    const Vec3 n = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    const double surface_gap = p % 2 ? gap(rng) : -std::abs(gap(rng)) * 1e-2;
    s.x_i = Vec3::Zero();
    s.x_j = -n * (s.r_i + s.r_j + surface_gap);
    s.v_i = 0.05 * Vec3(unit(rng), unit(rng), unit(rng));
    s.v_j = 0.05 * Vec3(unit(rng), unit(rng), unit(rng));
    s.w_i = 20.0 * Vec3(unit(rng), unit(rng), unit(rng));
    s.w_j = 20.0 * Vec3(unit(rng), unit(rng), unit(rng));
  }
  return pairs;
}

ContactParameters glass() {
  Material m;
  return contact_parameters(m, m);
}

bool kinematics(const PairSample& s, ContactKinematics& k) {
  return pair_kinematics({s.x_i, s.v_i, s.w_i, s.r_i, s.m_i}, {s.x_j, s.v_j, s.w_j, s.r_j, s.m_j}, k);
}

Vec3 dry_force(PairSample& s, const ContactParameters& p, double dt) {
  ContactKinematics k;
  if (!kinematics(s, k) || k.overlap <= 0.0) return Vec3::Zero();
  const NormalContact h = hertz_normal(k, p, dt);
  double lost = 0.0;
  return h.force * k.n + tangential_history(k, h, h.force, p.sliding_friction, dt, s.xi, lost);
}

template <bool Lubricated>
Vec3 wet_force(PairSample& s, const ContactParameters& p, const LiquidProperties& liquid, double dt) {
  ContactKinematics k;
  if (!kinematics(s, k)) return Vec3::Zero();
  const double gap = k.gap();
  const bool was_bridged = s.bridged;
  s.bridged = bridge_present_after(was_bridged, gap, birth_distance(s.r_i, s.r_j, liquid),
                                   was_bridged ? s.bridge.rupture_distance : 0.0);
  if (s.bridged && !was_bridged) s.bridge = form_bridge(s.r_i, s.r_j, liquid);
  Vec3 force = Vec3::Zero();
  if (k.overlap > 0.0) {
    const NormalContact h = hertz_normal(k, p, dt);
    double lost = 0.0;
    force = h.force * k.n + tangential_history(k, h, h.force, p.sliding_friction, dt, s.xi, lost);
  }
  if (s.bridged) {
    force -= capillary_force(s.bridge, soulie, gap) * k.n;
    if constexpr (Lubricated)
      force += lubrication_normal(k.r_eff, gap, k.v_n, liquid) * k.n +
               lubrication_tangential(k.r_eff, gap, k.v_tc, liquid);
  }
  return force;
}

void BM_DryPairForce(benchmark::State& state) {
  auto pairs = dense_wet_pairs(state.range(0));
  const auto p = glass();
  for (auto _ : state) {
    Vec3 sum = Vec3::Zero();
    for (auto& s : pairs) sum += dry_force(s, p, 1e-8);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

template <bool Lubricated>
void BM_WetPairForce(benchmark::State& state) {
  auto pairs = dense_wet_pairs(state.range(0));
  const auto p = glass();
  const auto liquid = water();
  for (auto& s : pairs) wet_force<Lubricated>(s, p, liquid, 1e-8);  // form every bridge before timing
  for (auto _ : state) {
    Vec3 sum = Vec3::Zero();
    for (auto& s : pairs) sum += wet_force<Lubricated>(s, p, liquid, 1e-8);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_CapillaryForceOnly(benchmark::State& state) {
  const auto bridge = form_bridge(0.97e-3, 1.03e-3, water());
  std::vector<double> gaps(state.range(0));
  for (std::size_t k = 0; k < gaps.size(); ++k) gaps[k] = 0.2e-3 * k / gaps.size();
  for (auto _ : state) {
    double sum = 0;
    for (double gap : gaps) sum += capillary_force(bridge, soulie, gap);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(BM_DryPairForce)->Arg(4096);
BENCHMARK(BM_WetPairForce<false>)->Arg(4096);
BENCHMARK(BM_WetPairForce<true>)->Arg(4096);
BENCHMARK(BM_CapillaryForceOnly)->Arg(4096);

}  // namespace
}  // namespace grainbridge::dem

BENCHMARK_MAIN();
