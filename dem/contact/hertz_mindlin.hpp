#pragma once
// The normal sub-models (Hertz with viscoelastic damping, Hooke's linear spring-dashpot), the
// tangential history spring with Coulomb cap and EPSD/EPSD2 rolling resistance, exactly as
// LIGGGHTS computes them (docs/dem.md, "Model choices" and "Contact sub-models").
#include <cmath>

#include "dem/contact/contact_kinematics.hpp"
#include "dem/contact/material.hpp"

namespace grainbridge::dem {

// The normal force of one contact and the stiffnesses the tangential and rolling terms take from it.
struct NormalContact {
  double k_n = 0.0;  // Hertz: (4/3) Y* sqrt(R* delta); Hooke: constant
  double k_t = 0.0;  // Hertz: 8 G* sqrt(R* delta); Hooke: k_n
  double gamma_n = 0.0;
  double gamma_t = 0.0;
  double k_t_before = 0.0;  // k_t at the step's start, overlap delta + v_n dt (Hertz); Hooke: k_t
  double force = 0.0;       // k_n delta - gamma_n v_n (section 3; may be slightly negative, limitForce off)
};

// `dt` only sets k_t_before: the step's start is dt back, when the overlap was delta + v_n dt.
inline NormalContact hertz_normal(const ContactKinematics& k, const ContactParameters& p, double dt) {
  NormalContact h;
  const double a = std::sqrt(k.r_eff * k.overlap);
  h.k_n = 4.0 / 3.0 * p.y_eff * a;
  h.k_t = 8.0 * p.g_eff * a;
  const double root_am = std::sqrt(a * k.m_eff);  // gamma_n = -2 sqrt(5/6) beta sqrt(2 Y* a m*), etc.
  h.gamma_n = p.hertz_damping_n * root_am;
  h.gamma_t = p.hertz_damping_t * root_am;
  h.k_t_before = 8.0 * p.g_eff * std::sqrt(k.r_eff * std::max(k.overlap + k.v_n * dt, 0.0));
  h.force = h.k_n * k.overlap - h.gamma_n * k.v_n;
  return h;
}

// Hooke's k_n: the scene's stiffness, or LIGGGHTS' choice for a characteristic impact speed v,
// 16/15 sqrt(R*) Y* (15 m* v^2 / (16 sqrt(R*) Y*))^(1/5), which gives Hertz's largest overlap at v.
inline double hooke_stiffness(double r_eff, double m_eff, const ContactParameters& p) {
  if (p.hooke_stiffness > 0.0) return p.hooke_stiffness;
  const double y_root_r = p.y_eff * std::sqrt(r_eff);
  const double v = p.characteristic_velocity;
  return 16.0 / 15.0 * y_root_r * std::pow(15.0 * m_eff * v * v / (16.0 * y_root_r), 0.2);
}

// Linear spring-dashpot as LIGGGHTS model hooke: k_t = k_n and gamma_t = gamma_n, with
// gamma_n = -2 beta sqrt(m* k_n), the damping under which a free collision restitutes exactly e.
inline NormalContact hooke_normal(const ContactKinematics& k, const ContactParameters& p) {
  NormalContact h;
  h.k_n = hooke_stiffness(k.r_eff, k.m_eff, p);
  h.k_t = h.k_n;
  h.gamma_n = -2.0 * p.beta * std::sqrt(k.m_eff * h.k_n);
  h.gamma_t = h.gamma_n;
  h.k_t_before = h.k_t;
  h.force = h.k_n * k.overlap - h.gamma_n * k.v_n;
  return h;
}

template <NormalModel Model>
inline NormalContact normal_contact(const ContactKinematics& k, const ContactParameters& p, double dt) {
  if constexpr (Model == NormalModel::hooke)
    return hooke_normal(k, p);
  else
    return hertz_normal(k, p, dt);
}

inline NormalContact normal_contact(NormalModel model, const ContactKinematics& k, const ContactParameters& p,
                                    double dt) {
  return model == NormalModel::hooke ? hooke_normal(k, p) : hertz_normal(k, p, dt);
}

// The normal spring's energy: 2/5 k_n delta^2 for Hertz (k_n ~ delta^1/2), 1/2 k_n delta^2 for Hooke.
inline double normal_elastic_energy(NormalModel model, const NormalContact& h, double overlap) {
  return (model == NormalModel::hooke ? 0.5 : 0.4) * h.k_n * overlap * overlap;
}

// The energy a spring-and-dashpot term dissipated over dt: the work its force did against the
// relative motion, less what went into its spring, -F.v dt - (E_after - E_before). It counts
// damping, Coulomb slip and the spring energy a cap cuts off alike.
inline double dissipated_work(const Vec3& force, const Vec3& velocity, double dt, double spring_before,
                              double spring_after) {
  return -force.dot(velocity) * dt - (spring_after - spring_before);
}

// Section 4: advances the spring xi and returns the tangential force on i; `lost` gets the energy
// it dissipated over dt (dissipated_work, with the spring energy 1/2 k_t |xi|^2). The energy
// before is taken at the step's start, with k_t_before (Hertz's k_t ~ sqrt(delta) follows the
// overlap), so the energy the spring gains or loses as its stiffness changes (which no force term
// pays for) is booked here too.
inline Vec3 tangential_history(const ContactKinematics& k, const NormalContact& h, double cap_normal_force,
                               double sliding_friction, double dt, Vec3& xi, double& lost) {
  const double before = 0.5 * h.k_t_before * xi.squaredNorm();
  xi += k.v_tc * dt;
  xi -= xi.dot(k.n) * k.n;
  const Vec3 elastic = -h.k_t * xi;
  const double limit = sliding_friction * std::abs(cap_normal_force);
  const double magnitude2 = elastic.squaredNorm();
  Vec3 force = elastic - h.gamma_t * k.v_tc;
  if (magnitude2 > limit * limit) {  // sliding: the spring is cut back to the Coulomb cap
    const double scale = limit / std::sqrt(magnitude2);
    force = elastic * scale;
    xi *= scale;
  }
  lost = dissipated_work(force, k.v_tc, dt, before, 0.5 * h.k_t * xi.squaredNorm());
  return force;
}

// Section 5: advances the stored rolling torque M and returns the torque on i (j gets minus it);
// `lost` gets the energy it dissipated over dt (dissipated_work on the rolling rate, with the
// spring energy |M|^2 / 2 k_r).
template <RollingModel Model>
inline Vec3 rolling_resistance(const ContactKinematics& k, const NormalContact& h, double cap_normal_force,
                               const ContactParameters& p, double inertia_eff, double dt, Vec3& m_old,
                               double& lost) {
  lost = 0.0;
  if constexpr (Model == RollingModel::none) {
    return Vec3::Zero();
  } else {
    const Vec3 omega_r = k.omega_rel - k.omega_rel.dot(k.n) * k.n;
    const double r2 = k.r_eff * k.r_eff;
    const double k_r = Model == RollingModel::epsd2
                           ? h.k_t * r2
                           : 2.25 * h.k_n * p.rolling_friction * p.rolling_friction * r2;
    const double half_compliance = k_r > 0.0 ? 0.5 / k_r : 0.0;  // spring energy |M|^2 / 2 k_r
    const double before = half_compliance * m_old.squaredNorm();
    Vec3 m = m_old + k_r * omega_r * dt;
    const double m_max = p.rolling_friction * k.r_eff * std::abs(cap_normal_force);
    const double magnitude2 = m.squaredNorm();
    const bool at_cap = magnitude2 > m_max * m_max;
    if (at_cap) m *= m_max / std::sqrt(magnitude2);
    m_old = m;
    Vec3 torque = -m;
    if constexpr (Model == RollingModel::epsd) {
      if (!at_cap) torque -= p.rolling_damping * 2.0 * std::sqrt(inertia_eff * k_r) * omega_r;
    }
    lost = dissipated_work(torque, omega_r, dt, before, half_compliance * m.squaredNorm());
    return torque;
  }
}

// EPSD's I_r (section 5): 1.4 (I'_i I'_j)/(I'_i + I'_j) with I' = m r^2; wall: 1.4 m R*^2.
// A template so that the SIMD lanes of contact_lanes.cpp share it.
template <class T>
inline T rolling_inertia(const T& m_i, const T& r_i, const T& m_j, const T& r_j) {
  const T a = m_i * r_i * r_i, b = m_j * r_j * r_j;
  return 1.4 * a * b / (a + b);
}

}  // namespace grainbridge::dem
