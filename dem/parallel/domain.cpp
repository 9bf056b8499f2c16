#include "dem/parallel/domain.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "dem/neighbour/sort_key.hpp"

namespace grainbridge::dem {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr std::size_t ghost_state_bytes = 3 * sizeof(Vec3);  // a ghost's refresh: position, velocity, spin

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void bisect_into(std::vector<Vec3>& points, std::size_t first, std::size_t last, int r0, int r1, Box box,
                 std::vector<Box>& boxes) {
  if (r1 - r0 == 1) {
    boxes[static_cast<std::size_t>(r0)] = box;
    return;
  }
  const auto begin = points.begin() + static_cast<std::ptrdiff_t>(first);
  const auto end = points.begin() + static_cast<std::ptrdiff_t>(last);
  int axis = 0;
  if (last > first) {
    Vec3 lo = *begin, hi = *begin;
    for (auto it = begin; it != end; ++it) lo = lo.cwiseMin(*it), hi = hi.cwiseMax(*it);
    (hi - lo).maxCoeff(&axis);
  }
  const int left_ranks = (r1 - r0) / 2;
  const std::size_t count = last - first;
  const std::size_t k = count * static_cast<std::size_t>(left_ranks) / static_cast<std::size_t>(r1 - r0);
  std::sort(begin, end, [axis](const Vec3& a, const Vec3& b) { return a[axis] < b[axis]; });
  double cut = 0.0;
  if (count == 0)
    cut = std::isfinite(box.lo[axis]) && std::isfinite(box.hi[axis]) ? 0.5 * (box.lo[axis] + box.hi[axis])
                                                                     : 0.0;
  else if (k == 0)
    cut = points[first][axis];
  else if (k == count)
    cut = std::nextafter(points[last - 1][axis], inf);
  else
    cut = 0.5 * (points[first + k - 1][axis] + points[first + k][axis]);
  std::size_t split = first;
  while (split < last && points[split][axis] < cut) ++split;
  Box left = box, right = box;
  left.hi[axis] = cut;
  right.lo[axis] = cut;
  bisect_into(points, first, split, r0, r0 + left_ranks, left, boxes);
  bisect_into(points, split, last, r0 + left_ranks, r1, right, boxes);
}

}  // namespace

bool Box::contains(const Vec3& x) const {
  for (int a = 0; a < 3; ++a)
    if (!(x[a] >= lo[a] && x[a] < hi[a])) return false;
  return true;
}

double Box::distance(const Vec3& x) const {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({lo[a] - x[a], 0.0, x[a] - hi[a]});
    d2 += d * d;
  }
  return std::sqrt(d2);
}

std::vector<Box> bisect(std::vector<Vec3> points, int ranks) {
  std::vector<Box> boxes(static_cast<std::size_t>(ranks));
  bisect_into(points, 0, points.size(), 0, ranks, Box{Vec3::Constant(-inf), Vec3::Constant(inf)}, boxes);
  return boxes;
}

// What a particle takes to another rank (as owner, with its wall slots and pairs, or as a ghost).
struct Domain::Record {
  OrderKey key;
  std::int64_t id = 0;
  Vec3 position, velocity, angular_velocity, force, torque, build_position;
  double radius = 0.0, mass = 0.0, inverse_mass = 0.0, inverse_inertia = 0.0;
  ContactLosses losses;
  double wall_work = 0.0;
  std::uint8_t fixed = 0;
};

// A pair with state, its history as seen from `a`.
struct Domain::KeyedPair {
  OrderKey a, b;
  PairHistory history;
};

namespace {

template <class Record>
Record record_of(const Simulation& sim, std::size_t i, const OrderKey& key, const Vec3& build_position) {
  const ParticleStore& p = sim.particles();
  return Record{key,
                p.id[i],
                p.position[i],
                p.velocity[i],
                p.angular_velocity[i],
                p.force[i],
                p.torque[i],
                build_position,
                p.radius[i],
                p.mass[i],
                p.inverse_mass[i],
                p.inverse_inertia[i],
                sim.losses()[i],
                sim.wall_work()[i],
                p.fixed[i]};
}

template <class Record>
void append(ParticleStore& p, const Record& r, bool ghost) {
  p.id.push_back(r.id);
  p.position.push_back(r.position);
  p.velocity.push_back(r.velocity);
  p.angular_velocity.push_back(r.angular_velocity);
  p.force.push_back(r.force);
  p.torque.push_back(r.torque);
  p.radius.push_back(r.radius);
  p.mass.push_back(r.mass);
  p.inverse_mass.push_back(r.inverse_mass);
  p.inverse_inertia.push_back(r.inverse_inertia);
  p.fixed.push_back(r.fixed);
  p.ghost.push_back(ghost ? 1 : 0);
  p.owned = p.id.size();
}

// One particle of a migration or a gather message: its record, its wall slots and how many pair
// entries follow.
template <class Record>
void put_particle(Packer& out, const Record& r, const WallSlot* slots, std::size_t per, std::size_t pairs) {
  out.put(r);
  for (std::size_t s = 0; s < per; ++s) out.put(slots[s]);
  out.put(pairs);
}

template <class Record>
std::size_t take_particle(Unpacker& in, std::size_t per, std::vector<Record>& records,
                          std::vector<WallSlot>& slots) {
  records.push_back(in.get<Record>());
  for (std::size_t s = 0; s < per; ++s) slots.push_back(in.get<WallSlot>());
  return in.get<std::size_t>();
}

std::int64_t owned_count(const ParticleStore& p) {
  std::int64_t owned = 0;
  for (std::size_t i = 0; i < p.size(); ++i) owned += p.is_ghost(i) ? 0 : 1;
  return owned;
}

std::size_t index_of(const std::vector<OrderKey>& keys, const OrderKey& k) {
  const auto it = std::lower_bound(keys.begin(), keys.end(), k);
  return it != keys.end() && *it == k ? static_cast<std::size_t>(it - keys.begin()) : NeighbourList::npos;
}

}  // namespace

Domain::Domain(const Communicator& comm, const Simulation& whole)
    : comm_(comm),
      local_(whole.scene(), ParticleStore{},
             SimulationOptions{whole.options_.force_bridge_kernel, false, whole.system_max_radius(),
                               whole.options_.packed_pairs}) {
  local_.clock_ = whole.clock_;
  local_.sorts_ = whole.sorts_;
  local_.attach(this);
  ghost_width_ = local_.sort_cell();
  const ParticleStore& p = whole.particles();
  const NeighbourList& list = whole.neighbours();
  std::vector<Vec3> build = list.built_for(p) ? list.build_positions() : p.position;
  boxes_ = bisect(build, comm_.size());
  // The whole system is on every rank: each takes its own particles, as a migration would bring them.
  std::vector<Record> owned;
  std::vector<WallSlot> slots;
  std::vector<KeyedPair> pairs;
  const auto per = static_cast<std::size_t>(whole.slots_per_particle_);
  const auto key = [](std::size_t i) { return OrderKey{0, static_cast<std::int64_t>(i)}; };
  std::vector<std::uint8_t> mine(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (rank_of(build[i]) != comm_.rank()) continue;
    mine[i] = 1;
    owned.push_back(record_of<Record>(whole, i, key(i), build[i]));
    slots.insert(slots.end(), whole.wall_slots_.begin() + static_cast<std::ptrdiff_t>(i * per),
                 whole.wall_slots_.begin() + static_cast<std::ptrdiff_t>((i + 1) * per));
  }
  if (list.built_for(p))
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t k = list.begin(i); k < list.end(i); ++k)
        if ((mine[i] || mine[list.partner(k)]) && list.history(k).holds_state())
          pairs.push_back({key(i), key(list.partner(k)), list.history(k)});
  place(std::move(owned), std::move(slots), std::move(pairs));
}

int Domain::rank_of(const Vec3& x) const {
  for (std::size_t r = 0; r < boxes_.size(); ++r)
    if (boxes_[r].contains(x)) return static_cast<int>(r);
  return 0;  // not finite: the step that made it stops the run
}

// Makes `owned` (with their wall slots, slots_per_particle each, and the pairs they hold) this
// rank's particles: sends the ghosts, merges all in the canonical order and builds the list at the
// records' build positions.
void Domain::place(std::vector<Record> owned, std::vector<WallSlot> slots, std::vector<KeyedPair> pairs) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const auto me = static_cast<std::size_t>(comm_.rank());
  std::vector<Bytes> to(ranks);
  std::vector<std::vector<std::size_t>> sent(ranks);  // positions in `owned`
  for (std::size_t r = 0; r < ranks; ++r) {
    if (r == me) continue;
    Packer out;
    for (std::size_t q = 0; q < owned.size(); ++q)
      if (boxes_[r].distance(owned[q].build_position) < ghost_width_) {
        out.put(owned[q]);
        sent[r].push_back(q);
      }
    to[r] = std::move(out.bytes);
  }
  const std::vector<Bytes> from = comm_.exchange(to);
  struct Entry {
    OrderKey key;
    std::size_t rank, at;  // where the record is: owned[at] (rank me) or ghosts[rank][at]
  };
  std::vector<std::vector<Record>> ghosts(ranks);
  std::vector<Entry> entries;
  for (std::size_t q = 0; q < owned.size(); ++q) entries.push_back({owned[q].key, me, q});
  for (std::size_t r = 0; r < ranks; ++r) {
    if (r == me) continue;
    Unpacker in(from[r]);
    while (!in.done()) {
      ghosts[r].push_back(in.get<Record>());
      entries.push_back({ghosts[r].back().key, r, ghosts[r].size() - 1});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });

  const auto per = static_cast<std::size_t>(local_.slots_per_particle_);
  ParticleStore p;
  std::vector<Vec3> build;
  std::vector<WallSlot> wall_slots(entries.size() * per);
  std::vector<ContactLosses> losses(entries.size());
  std::vector<double> wall_work(entries.size(), 0.0);
  std::vector<std::size_t> local_of_owned(owned.size());
  std::vector<std::vector<std::size_t>> local_of_ghost(ranks);
  for (std::size_t r = 0; r < ranks; ++r) local_of_ghost[r].resize(ghosts[r].size());
  key_.clear();
  for (std::size_t n = 0; n < entries.size(); ++n) {
    const Entry& e = entries[n];
    const bool ghost = e.rank != me;
    const Record& rec = ghost ? ghosts[e.rank][e.at] : owned[e.at];
    append(p, rec, ghost);
    build.push_back(rec.build_position);
    key_.push_back(rec.key);
    if (ghost) {
      local_of_ghost[e.rank][e.at] = n;
      continue;
    }
    local_of_owned[e.at] = n;
    losses[n] = rec.losses;
    wall_work[n] = rec.wall_work;
    std::copy_n(slots.begin() + static_cast<std::ptrdiff_t>(e.at * per), per,
                wall_slots.begin() + static_cast<std::ptrdiff_t>(n * per));
  }
  send_.assign(ranks, {});
  recv_.assign(ranks, {});
  for (std::size_t r = 0; r < ranks; ++r) {
    for (std::size_t q : sent[r]) send_[r].push_back(static_cast<std::uint32_t>(local_of_owned[q]));
    for (std::size_t n : local_of_ghost[r]) recv_[r].push_back(static_cast<std::uint32_t>(n));
  }

  std::vector<NeighbourList::HeldPair> held;
  for (const KeyedPair& kp : pairs) {
    const std::size_t a = index_of(key_, kp.a), b = index_of(key_, kp.b);
    if (a == NeighbourList::npos || b == NeighbourList::npos || (p.is_ghost(a) && p.is_ghost(b))) continue;
    held.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), kp.history});
  }
  const std::size_t n = p.size();
  Simulation& s = local_;
  s.p_ = std::move(p);
  s.wall_slots_ = std::move(wall_slots);
  s.mark_used_wall_slots();  // the step under way has passed its own check
  s.wall_work_ = std::move(wall_work);
  s.losses_ = std::move(losses);
  s.particle_overlap_ratio_.assign(n, 0.0);
  s.list_.hold(n, std::move(held));
  s.list_.build(s.p_, build, s.neighbour_settings());
  s.fit_scratch();
  refresh_bytes_ = 0.0;
  for (const auto& list : send_) refresh_bytes_ += static_cast<double>(list.size() * ghost_state_bytes);
}

void Domain::refresh_ghosts() {
  const auto t0 = Clock::now();
  stepped_ = true;
  const ParticleStore& p = local_.p_;
  std::vector<Bytes> to(send_.size());
  for (std::size_t r = 0; r < send_.size(); ++r) {
    Packer out;
    for (std::uint32_t i : send_[r])
      out.put(p.position[i]), out.put(p.velocity[i]), out.put(p.angular_velocity[i]);
    to[r] = std::move(out.bytes);
  }
  std::vector<std::size_t> expect(recv_.size());
  for (std::size_t r = 0; r < recv_.size(); ++r) expect[r] = recv_[r].size() * ghost_state_bytes;
  const std::vector<Bytes> from = comm_.exchange_known(to, expect);
  ParticleStore& q = local_.p_;
  for (std::size_t r = 0; r < recv_.size(); ++r) {
    Unpacker in(from[r]);
    for (std::uint32_t i : recv_[r]) {
      q.position[i] = in.get<Vec3>();
      q.velocity[i] = in.get<Vec3>();
      q.angular_velocity[i] = in.get<Vec3>();
    }
  }
  exchange_seconds_ += seconds_since(t0);
}

// The pairs with state that particle i is in, each as seen from its first particle.
std::vector<Domain::KeyedPair> Domain::pairs_of(std::size_t i) const {
  const NeighbourList& list = local_.list_;
  std::vector<KeyedPair> out;
  for (std::size_t k = list.begin(i); k < list.end(i); ++k)
    if (list.history(k).holds_state()) out.push_back({key_[i], key_[list.partner(k)], list.history(k)});
  for (std::size_t r = list.reverse_begin(i); r < list.reverse_end(i); ++r) {
    const std::size_t k = list.reverse_entry(r);
    if (list.history(k).holds_state()) out.push_back({key_[list.owner(k)], key_[i], list.history(k)});
  }
  return out;
}

// The spatial sort's keys, as a single process computes them over all particles at this rebuild.
void Domain::rekey_for_sort() {
  const ParticleStore& p = local_.p_;
  Bounds box;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_ghost(i)) box.add(p.position[i]);
  for (int a = 0; a < 3; ++a) box.lo[a] = comm_.min(box.lo[a]), box.hi[a] = comm_.max(box.hi[a]);
  const SlabOrder slabs = SlabOrder::of(box, local_.sort_cell());
  for (std::size_t i = 0; i < p.size(); ++i) key_[i] = OrderKey{slabs.key(p.position[i]), p.id[i]};
  ++local_.sorts_;
}

void Domain::rebalance_if_needed() {
  const ParticleStore& p = local_.p_;
  const std::int64_t owned = owned_count(p);
  const double most = comm_.max(static_cast<double>(owned));
  const double mean = static_cast<double>(comm_.sum(owned)) / comm_.size();
  if (most <= rebalance_threshold * mean) return;
  Packer out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_ghost(i)) out.put(p.position[i]);
  std::vector<Vec3> all;
  for (const Bytes& b : comm_.all_gather(out.bytes)) {
    Unpacker in(b);
    while (!in.done()) all.push_back(in.get<Vec3>());
  }
  boxes_ = bisect(std::move(all), comm_.size());
  ++rebalances_;
}

void Domain::redistribute() {
  const auto t0 = Clock::now();
  refresh_ghosts();  // the drift moved them; their keys and boxes follow their new positions
  if (local_.scene_.spatial_sort) rekey_for_sort();
  rebalance_if_needed();
  const ParticleStore& p = local_.p_;
  const auto per = static_cast<std::size_t>(local_.slots_per_particle_);
  // Particles that stay are taken as they are; the others are packed for their new rank.
  std::vector<Record> owned;
  std::vector<WallSlot> slots;
  std::vector<KeyedPair> pairs;
  std::vector<Packer> out(static_cast<std::size_t>(comm_.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_ghost(i)) continue;
    const Record record = record_of<Record>(local_, i, key_[i], p.position[i]);
    const auto first_slot = local_.wall_slots_.begin() + static_cast<std::ptrdiff_t>(i * per);
    std::vector<KeyedPair> held = pairs_of(i);
    const int rank = rank_of(p.position[i]);
    if (rank == comm_.rank()) {
      owned.push_back(record);
      slots.insert(slots.end(), first_slot, first_slot + static_cast<std::ptrdiff_t>(per));
      pairs.insert(pairs.end(), held.begin(), held.end());
      continue;
    }
    Packer& o = out[static_cast<std::size_t>(rank)];
    put_particle(o, record, &*first_slot, per, held.size());
    for (const KeyedPair& kp : held) o.put(kp);
  }
  std::vector<Bytes> to;
  for (Packer& o : out) to.push_back(std::move(o.bytes));
  const std::vector<Bytes> from = comm_.exchange(to);
  for (const Bytes& b : from) {
    Unpacker in(b);
    while (!in.done()) {
      const std::size_t count = take_particle(in, per, owned, slots);
      for (std::size_t c = 0; c < count; ++c) pairs.push_back(in.get<KeyedPair>());
      ++migrations_;
    }
  }
  place(std::move(owned), std::move(slots), std::move(pairs));
  exchange_seconds_ += seconds_since(t0);
}

void Domain::gather(Simulation& whole) {
  // Before the first step `whole` is the state the domains were cut from, with its forces; and a
  // second output at the same step (a snapshot, then a checkpoint) finds it gathered already.
  if (!stepped_ || gathered_step_ == local_.steps()) return;
  gathered_step_ = local_.steps();
  const auto t0 = Clock::now();
  const Simulation& s = local_;
  const ParticleStore& p = s.p_;
  const NeighbourList& list = s.list_;
  const auto per = static_cast<std::size_t>(s.slots_per_particle_);
  Packer out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_ghost(i)) continue;
    put_particle(out, record_of<Record>(s, i, key_[i], list.build_positions()[i]), &s.wall_slots_[i * per],
                 per, list.end(i) - list.begin(i));
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      out.put(key_[list.partner(k)]), out.put(list.history(k));
      out.put(s.buffer_.entry[k]), out.put(s.buffer_.normal[k]), out.put(s.buffer_.interacting[k]);
    }
  }
  const std::vector<Bytes> from = comm_.gather(out.bytes, 0);
  if (comm_.rank() != 0) return;
  struct Timer {  // the whole gather, on rank 0
    Clock::time_point t0;
    double& total;
    ~Timer() { total += seconds_since(t0); }
  } timer{t0, gather_seconds_};

  struct Pair {
    OrderKey a, b;
    PairHistory history;
    PairForces::Entry entry;
    double normal;
    std::uint8_t interacting;
  };
  std::vector<Record> records;
  std::vector<WallSlot> slots;
  std::vector<Pair> pairs;
  for (const Bytes& b : from) {
    Unpacker in(b);
    while (!in.done()) {
      const std::size_t count = take_particle(in, per, records, slots);
      for (std::size_t c = 0; c < count; ++c) {
        Pair e;
        e.a = records.back().key;
        e.b = in.get<OrderKey>();
        e.history = in.get<PairHistory>();
        e.entry = in.get<PairForces::Entry>();
        e.normal = in.get<double>();
        e.interacting = in.get<std::uint8_t>();
        pairs.push_back(e);
      }
    }
  }
  std::vector<std::size_t> order(records.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return records[a].key < records[b].key; });
  ParticleStore all;
  std::vector<Vec3> build;
  std::vector<OrderKey> keys;
  whole.wall_slots_.assign(records.size() * per, WallSlot{});
  whole.losses_.assign(records.size(), ContactLosses{});
  whole.wall_work_.assign(records.size(), 0.0);
  for (std::size_t n = 0; n < order.size(); ++n) {
    const Record& r = records[order[n]];
    append(all, r, false);
    build.push_back(r.build_position);
    keys.push_back(r.key);
    whole.losses_[n] = r.losses;
    whole.wall_work_[n] = r.wall_work;
    std::copy_n(slots.begin() + static_cast<std::ptrdiff_t>(order[n] * per), per,
                whole.wall_slots_.begin() + static_cast<std::ptrdiff_t>(n * per));
  }
  all.ghost.clear();
  const std::size_t n = all.size();
  whole.p_ = std::move(all);
  whole.wall_used_.assign(n, 0);
  whole.wall_used_stale_ = true;
  whole.particle_overlap_ratio_.assign(n, 0.0);
  whole.clock_ = s.clock_;
  whole.sorts_ = s.sorts_;
  whole.rebuild_neighbours_at(build);
  std::fill(whole.buffer_.interacting.begin(), whole.buffer_.interacting.end(), 0);
  for (const Pair& e : pairs) {
    const std::size_t k = whole.list_.find(index_of(keys, e.a), index_of(keys, e.b));
    if (k == NeighbourList::npos)
      throw RunError("gathering the domains: a pair the whole system does not list");
    whole.list_.history(k) = e.history;
    whole.buffer_.entry[k] = e.entry;
    whole.buffer_.normal[k] = e.normal;
    whole.buffer_.interacting[k] = e.interacting;
  }
}

std::optional<Instability> Domain::first_instability(const std::optional<Instability>& mine,
                                                     std::size_t index) {
  Packer out;
  if (mine) {
    out.put(key_[index]), out.put(mine->particle_id), out.put(mine->step), out.put(mine->time);
    for (char c : mine->reason) out.put(c);
  }
  std::optional<Instability> first;
  OrderKey first_key;
  const std::vector<Bytes> all = comm_.all_gather(out.bytes);
  for (std::size_t r = 0; r < all.size(); ++r) {
    if (all[r].empty()) continue;
    Unpacker in(all[r]);
    const auto key = in.get<OrderKey>();
    Instability found;
    found.particle_id = in.get<std::int64_t>();
    found.step = in.get<std::int64_t>();
    found.time = in.get<double>();
    while (!in.done()) found.reason.push_back(in.get<char>());
    if (first && !(key < first_key)) continue;
    if (comm_.parallel()) found.reason += " (on rank " + std::to_string(r) + ")";
    first = found, first_key = key;
  }
  return first;
}

DomainStats Domain::stats() const {
  const ParticleStore& p = local_.p_;
  const std::int64_t owned = owned_count(p);
  const auto ghosts = static_cast<std::int64_t>(p.size()) - owned;
  DomainStats s;
  s.ranks = comm_.size();
  s.particles = comm_.sum(owned);
  s.most_owned = static_cast<std::int64_t>(comm_.max(static_cast<double>(owned)));
  s.imbalance =
      s.particles > 0 ? static_cast<double>(s.most_owned) * s.ranks / static_cast<double>(s.particles) : 1.0;
  s.ghosts = comm_.sum(ghosts);
  s.most_ghosts = static_cast<std::int64_t>(comm_.max(static_cast<double>(ghosts)));
  const auto pairs = static_cast<std::int64_t>(local_.list_.pairs());
  s.pairs = comm_.sum(pairs);
  s.most_pairs = static_cast<std::int64_t>(comm_.max(static_cast<double>(pairs)));
  s.bytes_per_step = comm_.max(refresh_bytes_);
  s.migrations = comm_.sum(migrations_);
  s.rebalances = rebalances_;
  s.exchange_seconds = exchange_seconds_;
  s.gather_seconds = gather_seconds_;
  return s;
}

}  // namespace grainbridge::dem
