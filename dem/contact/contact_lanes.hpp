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
#include "dem/contact/pair_history.hpp"

namespace grainbridge::dem {

inline constexpr std::size_t pack_width = 4;

using PackLanes = double[pack_width];
using PackLaneVec = PackLanes[3];  // components as rows

// The particles' columns (ParticleStore), where the lanes read their contacts' particles.
struct ParticleColumns {
  const Vec3 *position, *velocity, *angular_velocity;
  const double *radius, *mass;
};

// The pairs of one pack, lane l = pair l: particles i[l] and j[l], with springs[entry[l]] and
// (wet) bridges[entry[l]], already this step's. Pairs past the pack's size repeat a
// valid pair (every lane computes, only the pack's size is read back). The lanes read the particles
// themselves: a pack filled value by value and then loaded a register at a time stalls every load
// on the stores it spans.
struct alignas(32) PairPack {
  // in
  ParticleColumns particles{};
  const PairSprings* springs = nullptr;  // the neighbour list's
  const BridgeState* bridges = nullptr;
  std::size_t i[pack_width]{}, j[pack_width]{}, entry[pack_width]{};
  alignas(32) PackLanes dist2;  // |x_i - x_j|^2 as the touching test computed it, > 0
  // out
  PackLaneVec tangential, rolling;  // the springs xi and M_old, advanced over dt
  PackLaneVec on_i;                 // normal and tangential force on i
  PackLaneVec torque_i, torque_j;
  PackLanes normal;                                         // along n, positive = repulsive
  PackLanes overlap;                                        // delta
  PackLanes normal_damping, tangential_loss, rolling_loss;  // ContactLosses over dt
};

// Wet pairs (touching or bridged) whose histories hold this step's bridge state.
struct alignas(32) WetPairPack : PairPack {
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

// Touching particle-wall contacts, lane l = contact l: particle i[l], its slot's history[l], and the
// contact as WallTouch gives it.
struct alignas(32) WallPack {
  // in
  ParticleColumns particles{};
  std::size_t i[pack_width]{};
  const PairHistory* history[pack_width]{};
  alignas(32) PackLaneVec n, wall_velocity;
  PackLanes overlap;
  // out
  PackLaneVec tangential, rolling;  // the springs xi and M_old, advanced over dt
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
