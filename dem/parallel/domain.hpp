#pragma once
// Spatial domain decomposition of the DEM over MPI ranks (docs/parallel.md).
//
// Each rank owns the particles inside its box (recursive coordinate bisection on particle counts)
// and holds as ghosts the other ranks' particles within one cut-off plus skin of it. The local
// store keeps owned particles and ghosts together in the particles' canonical order, the order a
// single process holds them in; a pair is listed under the particle first in that order, and
// each particle's force is summed over its partners in that order. Every pair a rank lists is
// therefore the pair a single process lists, computed from the same numbers in the same order:
// the trajectory does not depend on the number of ranks, bit for bit. A pair between an owned
// particle and a ghost is computed (with its history) on both ranks, identically.
//
// Ghost positions and velocities are refreshed after each drift. At a list rebuild particles
// migrate with their wall slots, losses and the histories of their pairs; the boxes are bisected
// again when the largest rank holds more than `rebalance_threshold` times the mean.
#include <compare>
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/parallel/communicator.hpp"
#include "dem/simulation/simulation.hpp"

namespace grainbridge::dem {

// A particle's place in the canonical order: its index in the single-process store (major 0) until
// the first spatial sort, then its SlabOrder key with ties by id (docs/scenes.md, "[neighbour]").
struct OrderKey {
  std::uint64_t major = 0;
  std::int64_t minor = 0;
  auto operator<=>(const OrderKey&) const = default;
};

struct Box {
  Vec3 lo, hi;  // infinite at the outside of the system
  bool contains(const Vec3& x) const;
  double distance(const Vec3& x) const;  // 0 inside
};

// Cuts space into one box per rank, each holding a near-equal share of the points.
std::vector<Box> bisect(std::vector<Vec3> points, int ranks);

struct DomainStats {
  int ranks = 1;
  std::int64_t particles = 0;
  std::int64_t most_owned = 0;  // on the busiest rank
  double imbalance = 1.0;       // most_owned / mean
  std::int64_t ghosts = 0;      // over the ranks
  std::int64_t most_ghosts = 0;
  std::int64_t pairs = 0;       // listed pairs over the ranks (a cross-boundary pair on both)
  std::int64_t most_pairs = 0;  // on the busiest rank: the pair loop's work
  double bytes_per_step = 0.0;  // the ghost refresh, sent by the busiest rank per step
  std::int64_t migrations = 0;  // particles that changed rank, over the run
  std::int64_t rebalances = 0;
  double exchange_seconds = 0.0;  // rank 0's time in ghost refreshes and migrations
  double gather_seconds = 0.0;    // rank 0's time gathering the whole system for the outputs
};

class Domain final : public DomainHooks {
 public:
  static constexpr double rebalance_threshold = 1.1;

  // Every rank passes the same whole system (a fresh scene or a read checkpoint); this rank keeps its part.
  Domain(const Communicator& comm, const Simulation& whole);
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;

  Simulation& local() { return local_; }
  const Simulation& local() const { return local_; }
  // Collective: rank 0's `whole` takes the system's present state, as a single process would hold
  // it (the other ranks' is left alone), for the outputs. Before the first step it is `whole` already.
  void gather(Simulation& whole);
  DomainStats stats() const;  // collective

  bool any(bool mine) override { return comm_.any(mine); }
  double max(double mine) override { return comm_.max(mine); }
  void refresh_ghosts() override;
  void redistribute() override;
  std::optional<Instability> first_instability(const std::optional<Instability>& mine,
                                               std::size_t index) override;

 private:
  struct Record;
  struct KeyedPair;
  int rank_of(const Vec3& x) const;
  void place(std::vector<Record> owned, std::vector<WallSlot> slots, std::vector<KeyedPair> pairs);
  std::vector<KeyedPair> pairs_of(std::size_t i) const;
  void rekey_for_sort();
  void rebalance_if_needed();

  const Communicator& comm_;
  Simulation local_;
  std::vector<OrderKey> key_;  // per local particle, ascending
  std::vector<Box> boxes_;     // per rank
  double ghost_width_ = 0.0;
  std::vector<std::vector<std::uint32_t>> send_;  // per rank: owned particles it holds as ghosts
  std::vector<std::vector<std::uint32_t>> recv_;  // per rank: its particles held here, in its order
  bool stepped_ = false;  // a step has run since the domains were cut from the whole system
  std::int64_t gathered_step_ = -1;
  double gather_seconds_ = 0.0;
  std::int64_t migrations_ = 0, rebalances_ = 0;
  double refresh_bytes_ = 0.0;  // sent per refresh
  double exchange_seconds_ = 0.0;
};

}  // namespace grainbridge::dem
