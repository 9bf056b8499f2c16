#pragma once
// What a contact remembers from step to step. Kept per pair and keyed by the partner's id, so it
// survives neighbour-list rebuilds and migration between domains.
#include "common/frame.hpp"
#include "dem/contact/bridge_constants.hpp"

namespace grainbridge::dem {

// The springs of a contact: what a dry step reads and writes.
struct PairSprings {
  Vec3 tangential = Vec3::Zero();  // xi, the tangential spring displacement (m)
  Vec3 rolling = Vec3::Zero();     // M_old, the rolling-resistance torque (N m)
};

// A pair's liquid bridge, if it holds one.
struct BridgeState {
  CapillaryBridge bridge{};  // constants fixed when the bridge formed
  bool bridged = false;
};

inline bool holds_state(const Vec3& tangential, const Vec3& rolling, bool bridged) {
  return bridged || tangential.squaredNorm() > 0.0 || rolling.squaredNorm() > 0.0;
}

// One contact's whole history, as a value: a wall slot's, and a pair's in checkpoints and between
// domains. PairHistory{springs, bridge} joins the parts; each part is the base it is copied from.
struct PairHistory : PairSprings, BridgeState {
  bool holds_state() const { return dem::holds_state(tangential, rolling, bridged); }
};

// A listed pair's history where the neighbour list keeps it: springs and bridges in arrays of
// their own, so that a dry step streams 48 bytes a pair instead of 96. PairHistory's members, as
// references.
struct PairHistoryRef {
  Vec3& tangential;
  Vec3& rolling;
  CapillaryBridge& bridge;
  bool& bridged;

  PairHistoryRef(PairSprings& s, BridgeState& b)
      : tangential(s.tangential), rolling(s.rolling), bridge(b.bridge), bridged(b.bridged) {}
  bool holds_state() const { return dem::holds_state(tangential, rolling, bridged); }
  operator PairHistory() const { return {{tangential, rolling}, {bridge, bridged}}; }
  const PairHistoryRef& operator=(const PairHistory& h) const {
    tangential = h.tangential, rolling = h.rolling, bridge = h.bridge, bridged = h.bridged;
    return *this;
  }
};

}  // namespace grainbridge::dem
