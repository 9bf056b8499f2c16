#pragma once
// What a contact remembers from step to step. Kept per pair and keyed by the partner's id, so it
// survives neighbour-list rebuilds and (later) migration between domains.
#include "common/frame.hpp"
#include "dem/contact/bridge_constants.hpp"

namespace grainbridge::dem {

struct PairHistory {
  Vec3 tangential = Vec3::Zero();  // xi, the tangential spring displacement (m)
  Vec3 rolling = Vec3::Zero();     // M_old, the rolling-resistance torque (N m)
  CapillaryBridge bridge{};        // constants fixed when the bridge formed
  bool bridged = false;

  bool holds_state() const {
    return bridged || tangential.squaredNorm() > 0.0 || rolling.squaredNorm() > 0.0;
  }
};

}  // namespace grainbridge::dem
