#pragma once
// The dry Hertz contact of contact_kernel.hpp on four touching pairs (or particle-wall contacts) at once, one
// pair per lane of an AVX register (dem/contact/contact_lanes.cpp, the one file built with -mavx). The lanes
// perform the scalar kernel's operations in its order, and its branches (the Coulomb and rolling
// caps) become per-lane selections, so every lane's result is the scalar kernel's to the bit
// (tests/dem/contact_lanes_test.cpp): a run gives the same numbers on a machine without AVX, where
// the pair loop takes the scalar kernel. Wet and Hooke contacts always take the scalar kernel.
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

}  // namespace grainbridge::dem
