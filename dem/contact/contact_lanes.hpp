#pragma once
// The Hertz contact of contact_kernel.hpp on four contacts at once, one per lane of an AVX register
// (dem/contact/contact_lanes.cpp, the one file built with -mavx): touching dry pairs, dry
// particle-wall contacts, and wet pairs (touching, or held by a bridge). The
// lanes perform the scalar kernel's operations in its order, and its branches (the Coulomb and
// rolling caps, touching or apart) become per-lane selections, so every lane's result is the
// scalar kernel's to the bit (tests/dem/contact_lanes_test.cpp): a run gives the same numbers on a
// machine without AVX, where the pair loop takes the scalar kernel. Hooke contacts and wet walls
// always take the scalar kernel.
#include <cstddef>

#include "dem/contact/contact_models.hpp"
#include "dem/contact/material.hpp"

namespace grainbridge::dem {

inline constexpr std::size_t pack_width = 4;

using PackLanes = double[pack_width];
using PackLaneVec = PackLanes[3];  // components as rows

// The pairs of one pack, column l = pair l. Pairs past the pack's size repeat a valid pair (every
// lane computes, only the pack's size is read back).
struct alignas(32) PairPack {
  // in
  PackLaneVec x_i, v_i, omega_i, x_j, v_j, omega_j;
  PackLanes r_i, m_i, r_j, m_j;
  PackLanes dist2;  // |x_i - x_j|^2 as the touching test computed it, > 0
  // in and out: the springs xi and M_old, advanced over dt
  PackLaneVec tangential, rolling;
  // out
  PackLaneVec on_i;  // normal and tangential force on i
  PackLaneVec torque_i, torque_j;
  PackLanes normal;                                         // along n, positive = repulsive
  PackLanes overlap;                                        // delta
  PackLanes normal_damping, tangential_loss, rolling_loss;  // ContactLosses over dt
};

// Wet pairs (touching or bridged) whose bridge state is already this step's: a bridged column
// carries its bridge's constants (CapillaryBridge).
struct alignas(32) WetPairPack : PairPack {
  PackLanes bridged;  // 1: a bridge holds the pair after this step's birth and rupture test, 0: none
  PackLanes prefactor, gap_scale, exp_b, c;
  PackLanes lubrication_loss;  // out: ContactLosses::lubrication over dt
};

// The liquid's laws for wet_hertz_pack (LiquidContext, LiquidProperties).
struct WetLaw {
  CohesionModel law = CohesionModel::soulie;  // none: lubrication alone
  double friction_total_weight = 0.0;         // 1: friction capped by F_n total, 0: by the contact force
  bool lubrication = false;
  double viscosity = 0.0;             // Pa s
  double min_separation_ratio = 0.0;  // s_min / R*
};

// Touching particle-wall contacts, column l = contact l, as WallTouch gives them.
struct alignas(32) WallPack {
  // in
  PackLaneVec v_i, omega_i, n, wall_velocity;
  PackLanes r_i, m_i, overlap;
  // in and out
  PackLaneVec tangential, rolling;
  // out
  PackLaneVec force_normal, force_tangential, torque_i;
  PackLanes elastic_energy;  // 2/5 k_n delta^2 + 1/2 k_t |xi|^2
  PackLanes normal_damping, tangential_loss, rolling_loss;
};

// True when this processor runs dry_hertz_pack (AVX).
bool pack_kernel_available();

// One dry Hertz contact per column of `pack`, with the tangential spring and the given rolling model.
void dry_hertz_pack(RollingModel rolling, PairPack& pack, const ContactParameters& p, double dt);
void dry_hertz_wall_pack(RollingModel rolling, WallPack& pack, const ContactParameters& p, double dt);
// A wet pair: the capillary law, lubrication if on, the friction cap from the Hertz force plus
// friction_total_weight times the bridge's.
void wet_hertz_pack(RollingModel rolling, WetPairPack& pack, const ContactParameters& p, const WetLaw& w,
                    double dt);

}  // namespace grainbridge::dem
