#pragma once
// The dry Hertz contact of contact_kernel.hpp on four touching pairs at once, one pair per lane of
// an AVX register (dem/contact/contact_lanes.cpp, the one file built with -mavx). The lanes
// perform the scalar kernel's operations in its order, and its branches (the Coulomb and rolling
// caps) become per-lane selections, so every lane's result is the scalar kernel's to the bit
// (tests/dem/contact_lanes_test.cpp): a run gives the same numbers on a machine without AVX, where
// the pair loop takes the scalar kernel. Wet and Hooke contacts always take the scalar kernel.
#include <cstddef>

#include "dem/contact/contact_models.hpp"
#include "dem/contact/material.hpp"

namespace grainbridge::dem {

inline constexpr std::size_t pack_width = 4;

// The pairs of one pack, column l = pair l, components as rows. Pairs past `size` repeat a valid
// pair (any lane computes, only the pack's size is read back).
struct alignas(32) PairPack {
  using Lanes = double[pack_width];
  using LaneVec = Lanes[3];
  // in
  LaneVec x_i, v_i, omega_i, x_j, v_j, omega_j;
  Lanes r_i, m_i, r_j, m_j;
  Lanes dist2;  // |x_i - x_j|^2 as the touching test computed it, > 0
  // in and out: the springs xi and M_old, advanced over dt
  LaneVec tangential, rolling;
  // out
  LaneVec on_i;  // normal and tangential force on i
  LaneVec torque_i, torque_j;
  Lanes normal;                                         // along n, positive = repulsive
  Lanes overlap;                                        // delta
  Lanes normal_damping, tangential_loss, rolling_loss;  // ContactLosses over dt
};

// True when this processor runs dry_hertz_pack (AVX).
bool pack_kernel_available();

// One dry Hertz contact per column of `pack`, with the tangential spring and the given rolling model.
void dry_hertz_pack(RollingModel rolling, PairPack& pack, const ContactParameters& p, double dt);

}  // namespace grainbridge::dem
