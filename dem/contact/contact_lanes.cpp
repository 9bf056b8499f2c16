// Built with -mavx and without FMA contraction (CMakeLists.txt): each operation below rounds as
// its scalar twin in hertz_mindlin.hpp and contact_kinematics.hpp does. The types and helpers of
// this file live in an unnamed namespace and the SIMD types carry the AVX ABI in their names, so
// no AVX code can stand in for a function that the rest of the program compiles without AVX.
#include "dem/contact/contact_lanes.hpp"

#include <experimental/simd>

#include "dem/contact/hertz_mindlin.hpp"  // rolling_inertia, a template for the lanes too

namespace grainbridge::dem {

namespace {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
static_assert(Lanes::size() == pack_width, "contact_lanes.cpp must be built with AVX");

struct LaneVec {
  Lanes x, y, z;
};

LaneVec operator+(const LaneVec& a, const LaneVec& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
LaneVec operator-(const LaneVec& a, const LaneVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
LaneVec operator-(const LaneVec& a) { return {-a.x, -a.y, -a.z}; }
LaneVec operator*(const Lanes& s, const LaneVec& a) { return {s * a.x, s * a.y, s * a.z}; }
LaneVec operator*(const LaneVec& a, const Lanes& s) { return {a.x * s, a.y * s, a.z * s}; }
// Left to right, as Eigen sums a Vec3's dot product.
Lanes dot(const LaneVec& a, const LaneVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
LaneVec cross(const LaneVec& a, const LaneVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// v = value in the lanes of `mask`.
void assign_where(const Lanes::mask_type& mask, LaneVec& v, const LaneVec& value) {
  stdx::where(mask, v.x) = value.x;
  stdx::where(mask, v.y) = value.y;
  stdx::where(mask, v.z) = value.z;
}

Lanes load(const PairPack::Lanes& a) { return Lanes(a, stdx::vector_aligned); }
LaneVec load(const PairPack::LaneVec& a) { return {load(a[0]), load(a[1]), load(a[2])}; }
void store(const Lanes& v, PairPack::Lanes& a) { v.copy_to(a, stdx::vector_aligned); }
void store(const LaneVec& v, PairPack::LaneVec& a) { store(v.x, a[0]), store(v.y, a[1]), store(v.z, a[2]); }

template <RollingModel Rolling>
[[gnu::flatten]] void dry_hertz_lanes(PairPack& pack, const ContactParameters& p, double dt) {
  // pair_kinematics (touching: the lever arms use the overlap itself)
  const Lanes dist = sqrt(load(pack.dist2)), r_i = load(pack.r_i), r_j = load(pack.r_j);
  const Lanes m_i = load(pack.m_i), m_j = load(pack.m_j);
  const LaneVec omega_i = load(pack.omega_i), omega_j = load(pack.omega_j);
  const LaneVec n = (load(pack.x_i) - load(pack.x_j)) * (1.0 / dist);
  const Lanes overlap = r_i + r_j - dist;
  const Lanes c_i = r_i - 0.5 * overlap, c_j = r_j - 0.5 * overlap;
  const LaneVec v_rel = load(pack.v_i) - load(pack.v_j);
  const Lanes v_n = dot(v_rel, n);
  const LaneVec v_tc = v_rel - v_n * n - cross(c_i * omega_i + c_j * omega_j, n);
  const Lanes r_sum = r_i + r_j, m_sum = m_i + m_j;
  const Lanes both = 1.0 / (r_sum * m_sum);
  const Lanes r_eff = r_i * r_j * m_sum * both;
  const Lanes m_eff = m_i * m_j * r_sum * both;
  // hertz_normal
  const Lanes a = sqrt(r_eff * overlap);
  const Lanes k_n = 4.0 / 3.0 * p.y_eff * a;
  const Lanes k_t = 8.0 * p.g_eff * a;
  const Lanes root_am = sqrt(a * m_eff);
  const Lanes gamma_n = p.hertz_damping_n * root_am;
  const Lanes gamma_t = p.hertz_damping_t * root_am;
  Lanes start = overlap + v_n * dt;  // std::max(start, 0.0)
  stdx::where(start < 0.0, start) = 0.0;
  const Lanes k_t_before = 8.0 * p.g_eff * sqrt(r_eff * start);
  const Lanes normal = k_n * overlap - gamma_n * v_n;
  // tangential_history, capped by the normal force (dry: F_n total is F_n Hertz)
  LaneVec xi = load(pack.tangential);
  const Lanes spring_before = 0.5 * k_t_before * dot(xi, xi);
  xi = xi + v_tc * dt;
  xi = xi - dot(xi, n) * n;
  const LaneVec elastic = -k_t * xi;
  const Lanes limit = p.sliding_friction * abs(normal);
  const Lanes magnitude2 = dot(elastic, elastic);
  LaneVec spring = elastic - gamma_t * v_tc;
  const auto sliding = magnitude2 > limit * limit;
  if (stdx::any_of(sliding)) {
    Lanes scale = 1.0;
    stdx::where(sliding, scale) = limit / sqrt(magnitude2);
    assign_where(sliding, spring, elastic * scale);
    assign_where(sliding, xi, xi * scale);
  }
  store(xi, pack.tangential);
  store(-dot(spring, v_tc) * dt - (0.5 * k_t * dot(xi, xi) - spring_before), pack.tangential_loss);
  // rolling_resistance
  LaneVec rolling{0.0, 0.0, 0.0};
  Lanes rolling_loss = 0.0;
  if constexpr (Rolling != RollingModel::none) {
    const LaneVec omega_rel = omega_i - omega_j;
    const LaneVec omega_r = omega_rel - dot(omega_rel, n) * n;
    const Lanes r2 = r_eff * r_eff;
    const Lanes k_r =
        Rolling == RollingModel::epsd2 ? k_t * r2 : 2.25 * k_n * p.rolling_friction * p.rolling_friction * r2;
    Lanes half_compliance = 0.0;
    stdx::where(k_r > 0.0, half_compliance) = 0.5 / k_r;
    LaneVec m = load(pack.rolling);
    const Lanes rolling_before = half_compliance * dot(m, m);
    m = m + k_r * omega_r * dt;
    const Lanes m_max = p.rolling_friction * r_eff * abs(normal);
    const Lanes m2 = dot(m, m);
    const auto at_cap = m2 > m_max * m_max;
    if (stdx::any_of(at_cap)) assign_where(at_cap, m, m * (m_max / sqrt(m2)));
    store(m, pack.rolling);
    rolling = -m;
    if constexpr (Rolling == RollingModel::epsd) {
      const Lanes i_r = rolling_inertia(m_i, r_i, m_j, r_j);
      assign_where(!at_cap, rolling, rolling - p.rolling_damping * 2.0 * sqrt(i_r * k_r) * omega_r);
    }
    rolling_loss = -dot(rolling, omega_r) * dt - (half_compliance * dot(m, m) - rolling_before);
  }
  store(rolling_loss, pack.rolling_loss);
  store(gamma_n * v_n * v_n * dt, pack.normal_damping);
  // contact_forces adds the dry kernel's zero cohesive terms too, which turns a -0.0 into +0.0
  const Lanes total_normal = normal + 0.0;
  const LaneVec tangential{spring.x + 0.0, spring.y + 0.0, spring.z + 0.0};
  const LaneVec n_x_f = cross(n, tangential);
  store(-c_i * n_x_f + rolling, pack.torque_i);
  store(-c_j * n_x_f - rolling, pack.torque_j);
  store(total_normal * n + tangential, pack.on_i);
  store(total_normal, pack.normal);
  store(overlap, pack.overlap);
}

}  // namespace

void dry_hertz_pack(RollingModel rolling, PairPack& pack, const ContactParameters& p, double dt) {
  switch (rolling) {
    case RollingModel::none:
      return dry_hertz_lanes<RollingModel::none>(pack, p, dt);
    case RollingModel::epsd:
      return dry_hertz_lanes<RollingModel::epsd>(pack, p, dt);
    case RollingModel::epsd2:
      return dry_hertz_lanes<RollingModel::epsd2>(pack, p, dt);
  }
}

}  // namespace grainbridge::dem
