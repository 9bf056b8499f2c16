#pragma once
// One contact, all enabled force terms, in LIGGGHTS order (docs/dem.md, "Model choices"):
// kinematics -> normal -> cohesion -> tangential -> rolling. The enabled terms are template
// parameters (docs/dem.md, "Model choices"): a dry scene compiles without any liquid code
// and the hot loop carries no test of effect flags.
#include <cmath>

#include "dem/contact/capillary_bridge.hpp"
#include "dem/contact/hertz_mindlin.hpp"
#include "dem/contact/lubrication.hpp"
#include "dem/contact/pair_history.hpp"

namespace grainbridge::dem {

// The sub-models of one kernel (dem/contact/contact_models.hpp).
template <NormalModel Normal, RollingModel Rolling, CohesionModel Cohesion, bool Lubrication>
struct Effects {
  static constexpr NormalModel normal = Normal;
  static constexpr RollingModel rolling = Rolling;
  static constexpr CohesionModel cohesion = Cohesion;
  static constexpr bool capillary = Cohesion != CohesionModel::none;
  static constexpr bool lubrication = Lubrication;
  static constexpr bool bridges = capillary || Lubrication;
};

struct LiquidContext {
  LiquidProperties properties{};
  double friction_total_weight = 1.0;  // 1: Coulomb and rolling caps use F_n total, 0: Hertz + damping only
};

// Energy a contact dissipated over the step (J), by where it went; summed per particle over the
// run, they close the energy balance of energy.csv up to the integrator's own error.
struct ContactLosses {
  double normal_damping = 0.0;    // gamma_n v_n^2 dt
  double tangential = 0.0;        // -F_t.v_t dt less the spring's gain: damping, slip, stiffness change
  double rolling = 0.0;           // the same for the rolling torque on the rolling rate
  double lubrication = 0.0;       // c_n v_n^2 dt + c_t |v_t|^2 dt
  double bridge_formation = 0.0;  // the potential a bridge starts with: energy(gap) at its birth
  double total() const { return normal_damping + tangential + rolling + lubrication + bridge_formation; }
  ContactLosses& operator+=(const ContactLosses& o) {
    normal_damping += o.normal_damping, tangential += o.tangential, rolling += o.rolling;
    lubrication += o.lubrication, bridge_formation += o.bridge_formation;
    return *this;
  }
};

struct ContactForces {
  double normal = 0.0;             // on i along n, all normal terms, positive = repulsive (N)
  double capillary = 0.0;          // attractive capillary magnitude contained in `normal` (N)
  Vec3 tangential = Vec3::Zero();  // on i (N), spring/friction plus viscous
  Vec3 torque_i = Vec3::Zero();
  Vec3 torque_j = Vec3::Zero();
  double elastic_energy = 0.0;  // 2/5 k_n delta^2 + 1/2 k_t |xi|^2 (J)
  double bridge_energy = 0.0;   // capillary potential, <= 0, zero at rupture (J)
  bool interacting = false;     // touching or bridged
  ContactLosses losses;         // over dt (zero for the evaluation of the initial state, dt = 0)
};

// Energy stored in a contact: the normal spring and the tangential history spring.
inline double contact_elastic_energy(NormalModel model, const NormalContact& normal, double overlap,
                                     const Vec3& tangential) {
  return normal_elastic_energy(model, normal, overlap) + 0.5 * normal.k_t * tangential.squaredNorm();
}

// `birth` is the gap at which a bridge forms (-inf: this surface never carries one); `form`
// returns the constants of a new bridge. With `energies` false the stored energies are left at
// zero (a bridge's potential costs two exp() a step): the pair loop does not keep them, energy()
// recomputes them when asked. The losses are booked either way.
// `h`: a PairHistory, or a listed pair's PairHistoryRef.
template <class E, class History, class FormBridge>
inline ContactForces contact_forces(const ContactKinematics& k, History&& h, const ContactParameters& p,
                                    const LiquidContext& liquid, double rolling_inertia_eff, double birth,
                                    FormBridge&& form, double dt, bool energies) {
  ContactForces f;
  const bool touching = k.overlap > 0.0;
  double cohesive_normal = 0.0;
  Vec3 viscous_tangential = Vec3::Zero();
  if constexpr (E::bridges) {
    const double gap = k.gap();
    const bool forms = step_bridge(h.bridged, h.bridge, gap, birth, form);
    const bool present = h.bridged;
    if (present) {
      if constexpr (E::capillary) {
        f.capillary = capillary_force<E::cohesion>(h.bridge, gap);
        if (energies || forms) f.bridge_energy = -capillary_energy(h.bridge, E::cohesion, gap);
        cohesive_normal -= f.capillary;
        if (forms) f.losses.bridge_formation = -f.bridge_energy;
      }
      if constexpr (E::lubrication) {
        const double viscous_normal = lubrication_normal(k.r_eff, gap, k.v_n, liquid.properties);
        cohesive_normal += viscous_normal;
        viscous_tangential = lubrication_tangential(k.r_eff, gap, k.v_tc, liquid.properties);
        f.losses.lubrication = -(viscous_normal * k.v_n + viscous_tangential.dot(k.v_tc)) * dt;
      }
    }
    f.interacting = present;
  }
  if (!touching) {
    // "Surfaces close" branch: springs are reset, only the bridge acts (section 4).
    h.tangential.setZero();
    h.rolling.setZero();
    if constexpr (E::bridges) {
      f.normal = cohesive_normal;
      f.tangential = viscous_tangential;
      const Vec3 n_x_f = k.n.cross(f.tangential);
      f.torque_i = -k.c_i * n_x_f;
      f.torque_j = -k.c_j * n_x_f;
    }
    return f;
  }
  const NormalContact normal = normal_contact<E::normal>(k, p, dt);
  double cap_normal = normal.force;
  if constexpr (E::bridges) cap_normal += liquid.friction_total_weight * cohesive_normal;
  const Vec3 spring =
      tangential_history(k, normal, cap_normal, p.sliding_friction, dt, h.tangential, f.losses.tangential);
  const Vec3 rolling = rolling_resistance<E::rolling>(k, normal, cap_normal, p, rolling_inertia_eff, dt,
                                                      h.rolling, f.losses.rolling);
  f.losses.normal_damping = normal.gamma_n * k.v_n * k.v_n * dt;
  f.normal = normal.force + cohesive_normal;
  f.tangential = spring + viscous_tangential;
  const Vec3 n_x_f = k.n.cross(f.tangential);
  f.torque_i = -k.c_i * n_x_f + rolling;
  f.torque_j = -k.c_j * n_x_f - rolling;
  if (energies) f.elastic_energy = contact_elastic_energy(E::normal, normal, k.overlap, h.tangential);
  f.interacting = true;
  return f;
}

}  // namespace grainbridge::dem
