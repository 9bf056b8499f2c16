#pragma once
// Linked cells + Verlet list (docs/dem.md, "Model choices"). Each pair is listed once, under its
// lower index i (a half list, CSR layout), sorted by partner index so that the force sums do not
// depend on the bin size or the skin. Pair history lives beside each entry and is carried over
// rebuilds by partner index (renumber() follows a renumbering of the particles).
#include <cstdint>
#include <vector>

#include "common/frame.hpp"
#include "dem/contact/pair_history.hpp"
#include "dem/particles/particle_store.hpp"

namespace grainbridge::dem {

struct NeighbourSettings {
  double skin = 0.0;      // m
  double reach = 0.0;     // extra range beyond contact (longest bridge), m
  double bin_size = 0.0;  // m; 0: half the largest cut-off
};

class NeighbourList {
 public:
  // Builds the list from the current positions, keeping the history of pairs still listed.
  void build(const ParticleStore& p, const NeighbourSettings& s) { build(p, p.position, s); }
  // Builds as if the particles stood at `positions` (a restart rebuilds its checkpoint's list).
  void build(const ParticleStore& p, const std::vector<Vec3>& positions, const NeighbourSettings& s);
  // Follows a renumbering of the particles (new_index[old] = new) with the histories that hold
  // state, so that the next build carries them over: a pair listed under its other particle now
  // has its history seen from that side (the springs change sign).
  void renumber(const std::vector<std::uint32_t>& new_index);
  // Replaces the list by these pairs with state, for particles 0..n-1 (a migration between
  // domains), so that the next build carries them over. A pair listed under its higher index is
  // seen from the other side (its springs change sign); a pair given twice is kept once.
  struct HeldPair {
    std::uint32_t owner, partner;
    PairHistory history;  // as seen from owner
  };
  void hold(std::size_t n, std::vector<HeldPair> pairs);
  // A rebuild is due when the list was not built for these particles, or once any particle has
  // moved more than skin/2 since the last build (tested by the loops that move the particles).
  bool built_for(const ParticleStore& p) const { return build_position_.size() == p.size(); }
  bool moved_too_far(std::size_t i, const Vec3& x) const {
    return (x - build_position_[i]).squaredNorm() > 0.25 * skin_ * skin_;
  }

  std::size_t pairs() const { return partner_.size(); }
  std::size_t begin(std::size_t i) const { return offset_[i]; }
  std::size_t end(std::size_t i) const { return offset_[i + 1]; }
  std::uint32_t partner(std::size_t k) const { return partner_[k]; }
  std::uint32_t owner(std::size_t k) const { return owner_[k]; }
  PairHistoryRef history(std::size_t k) { return {springs_[k], bridges_[k]}; }
  PairHistory history(std::size_t k) const { return {springs_[k], bridges_[k]}; }
  PairSprings& springs(std::size_t k) { return springs_[k]; }
  const PairSprings* springs_data() const { return springs_.data(); }
  const BridgeState* bridges_data() const { return bridges_.data(); }
  // Entries in which particle j is the partner, in increasing owner index.
  std::size_t reverse_begin(std::size_t j) const { return reverse_offset_[j]; }
  std::size_t reverse_end(std::size_t j) const { return reverse_offset_[j + 1]; }
  std::size_t reverse_entry(std::size_t r) const { return reverse_entry_[r]; }
  // Entry for (i, j) with i < j, or npos.
  std::size_t find(std::size_t i, std::size_t j) const;
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  const std::vector<Vec3>& build_positions() const { return build_position_; }
  double skin() const { return skin_; }
  std::int64_t builds() const { return builds_; }

 private:
  void bin_particles(const std::vector<Vec3>& positions, double bin);
  void build_reverse(std::size_t n);

  std::vector<std::size_t> offset_{0};
  std::vector<std::uint32_t> partner_;
  std::vector<std::uint32_t> owner_;
  // The pairs' histories (PairHistoryRef): springs and bridges apart, as a dry step reads only the
  // springs.
  std::vector<PairSprings> springs_;
  std::vector<BridgeState> bridges_;
  std::vector<std::uint32_t> spare_partner_;  // the previous build's, kept for their storage
  std::vector<PairSprings> spare_springs_;
  std::vector<BridgeState> spare_bridges_;
  std::vector<std::size_t> reverse_offset_{0};
  std::vector<std::size_t> reverse_entry_;
  std::vector<Vec3> build_position_;
  double skin_ = 0.0;
  std::int64_t builds_ = 0;

  // cells
  Vec3 origin_ = Vec3::Zero();
  double bin_ = 1.0;
  std::int64_t dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_particles_;
  std::vector<std::int64_t> cell_of_;
};

}  // namespace grainbridge::dem
