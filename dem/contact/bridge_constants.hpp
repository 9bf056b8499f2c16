#pragma once
// What a pair remembers of its liquid bridge: the constants of the force law, fixed when the bridge
// forms. Plain data, so that the pair history (and the neighbour list that stores it) needs no
// force law; the laws that read these are in dem/contact/capillary_bridge.hpp.

namespace grainbridge::dem {

// Constants of one bridge, fixed for its life (computed once when it forms; cached in the pair
// history). Their meaning depends on the law:
//   soulie:  F = prefactor (c + exp_b e^(gap_scale s)), prefactor = pi gamma sqrt(r_i r_j),
//            gap_scale = a / R_2;
//   willett: F = prefactor / (1 + 1.05 S + 2.5 S^2), S = gap_scale s, prefactor = 2 pi R gamma
//            cos theta with R = 2 r_i r_j / (r_i + r_j), gap_scale = sqrt(R / V_b); exp_b = c = 0.
struct CapillaryBridge {
  double prefactor = 0;  // N
  double gap_scale = 0;  // 1/m
  double exp_b = 0;
  double c = 0;
  double rupture_distance = 0;  // D_rupt (m)
};

}  // namespace grainbridge::dem
