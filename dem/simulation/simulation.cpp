#include "dem/simulation/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string_view>

#include "common/error.hpp"
#include "common/reorder.hpp"
#include "dem/neighbour/sort_key.hpp"
#include "dem/scene/overlap_guard.hpp"
#include "dem/scene/packing.hpp"

namespace grainbridge::dem {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double never = -std::numeric_limits<double>::infinity();  // birth distance of a dry surface

// GRAINBRIDGE_SCALAR_KERNEL=1: the scalar kernel where the AVX lanes would run, for checking that
// both give the same numbers (docs/dem.md, "Speed").
bool scalar_kernel_asked_for() {
  const char* setting = std::getenv("GRAINBRIDGE_SCALAR_KERNEL");
  return setting != nullptr && std::string_view(setting) == "1";
}

}  // namespace

void PairForces::resize(std::size_t n) {
  entry.resize(n);
  normal.resize(n);
  interacting.resize(n);
}

ParticleStore scene_particles(const Scene& scene) {
  std::vector<ExplicitParticle> list = scene.particles;
  if (scene.packing) {
    PortableRng rng(scene.packing->seed);
    list = generate_packing(*scene.packing, *scene.drum, rng);
  }
  ParticleStore p;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const ExplicitParticle& e = list[k];
    p.add(static_cast<std::int64_t>(k), e.position, e.velocity, e.angular_velocity, e.radius,
          scene.material.density, e.fixed);
  }
  return p;
}

Simulation::Simulation(const Scene& scene, ParticleStore particles, SimulationOptions options)
    : scene_(scene), p_(std::move(particles)), options_(options) {
  walls_ = Walls(scene.drum ? std::optional<DrumWalls>(scene.drum->walls) : std::nullopt, scene.planes);
  pair_params_ = scene.contact_parameters_with(scene.material);
  wall_params_ = scene.contact_parameters_with(scene.wall_material());
  dt_ = scene.time_step();
  gravity_ = scene.gravity;
  system_max_radius_ = options.system_max_radius > 0.0 ? options.system_max_radius : p_.max_radius();
  rolling_ = scene.material.rolling_friction > 0.0 ? scene.material.rolling_model : RollingModel::none;
  if (scene.liquid) {
    liquid_.properties = scene.liquid->properties;
    liquid_.friction_total_weight =
        scene.liquid->friction_normal_force == FrictionNormalForce::total ? 1.0 : 0.0;
    if (liquid_.properties.surface_tension > 0.0 || options.force_bridge_kernel)
      cohesion_ = liquid_.properties.law;
    lubrication_ = liquid_.properties.viscosity > 0.0 || options.force_bridge_kernel;
  }
  const bool liquid = cohesion_ != CohesionModel::none || lubrication_;
  if (liquid) {
    bridge_reach_ = max_rupture_distance(system_max_radius_, liquid_.properties);
    if (walls_.bridges())  // else the walls feel no liquid: dry contacts, in the wall lanes too
      wall_bridge_reach_ = form_wall_bridge(system_max_radius_, liquid_.properties).rupture_distance;
  }
  kernel_ = select_kernel(pair_params_.normal, rolling_, cohesion_, lubrication_);
  packed_pairs_ = options.packed_pairs && !scalar_kernel_asked_for() && pack_kernel_available() &&
                  pair_params_.normal == NormalModel::hertz;
  packed_walls_ = packed_pairs_ && (!liquid || !walls_.bridges());
  slots_per_particle_ = walls_.max_touches() + 2;
  wall_slots_.assign(p_.size() * static_cast<std::size_t>(slots_per_particle_), WallSlot{});
  wall_used_.assign(p_.size(), 0);
  wall_work_.assign(p_.size(), 0.0);
  losses_.assign(p_.size(), ContactLosses{});
  particle_overlap_ratio_.assign(p_.size(), 0.0);
  clock_.drum_angle = 0.0;
  if (!options.initial_forces) return;
  if (scene_.spatial_sort) sort_particles();
  list_.build(p_, neighbour_settings());
  (this->*kernel_)(false);
  clock_.initial_energy = mechanical_energy(energy());
}

NeighbourSettings Simulation::neighbour_settings() const {
  return {scene_.neighbour_skin(), bridge_reach_, scene_.bin_size ? *scene_.bin_size : 0.0};
}

void Simulation::mark_used_wall_slots() {
  const auto per = static_cast<std::size_t>(slots_per_particle_);
  wall_used_.assign(p_.size(), 0);
  for (std::size_t i = 0; i < wall_used_.size(); ++i)
    for (std::size_t s = 0; s < per; ++s)
      if (wall_slots_[i * per + s].key != 0) wall_used_[i] |= 1u << s;
  wall_used_stale_ = false;
}

double Simulation::sort_cell() const {
  const NeighbourSettings s = neighbour_settings();
  return std::max(2.0 * system_max_radius_ + s.reach + s.skin, 1e-12);
}

void Simulation::rebuild_neighbours_at(const std::vector<Vec3>& build_positions) {
  list_ = NeighbourList{};
  list_.build(p_, build_positions, neighbour_settings());
  fit_scratch();
}

void Simulation::fit_scratch() {
  buffer_.resize(list_.pairs());
  row_losses_.resize(p_.size());
}

double Simulation::drum_omega_at(double t) const {
  return t > scene_.time.settle ? scene_.drum_omega() : 0.0;
}

WallState Simulation::wall_state() const {
  return {clock_.drum_angle, drum_omega_at(clock_.time), clock_.time};
}

Simulation::ForceKernel Simulation::select_kernel(NormalModel normal, RollingModel rolling,
                                                  CohesionModel cohesion, bool lubrication) {
  return dispatch_models(normal, rolling, cohesion, lubrication,
                         []<NormalModel N, RollingModel R, CohesionModel C, bool L>() -> ForceKernel {
                           return &Simulation::compute_forces<Effects<N, R, C, L>>;
                         });
}

namespace {

// Bitwise zero (a -0.0 component still counts as set, so that skipping the store changes nothing).
bool zero_bits(const Vec3& v) {
  return std::bit_cast<std::uint64_t>(v.x()) == 0 && std::bit_cast<std::uint64_t>(v.y()) == 0 &&
         std::bit_cast<std::uint64_t>(v.z()) == 0;
}

// Resets the springs of a pair that is not in contact; untouched history stays clean in the cache.
template <class History>  // PairSprings, PairHistoryRef
void clear_springs(History&& h) {
  if (!zero_bits(h.tangential)) h.tangential.setZero();
  if (!zero_bits(h.rolling)) h.rolling.setZero();
}

// overlap / smaller radius of a listed pair as the pair loop sees it (inf when the centres coincide).
double pair_overlap_ratio(const ParticleStore& p, std::size_t i, std::size_t j) {
  const double dist = (p.position[i] - p.position[j]).norm();
  if (!(dist > 0.0)) return std::numeric_limits<double>::infinity();
  return std::max(p.radius[i] + p.radius[j] - dist, 0.0) / std::min(p.radius[i], p.radius[j]);
}

// How a dry pair stands, as pair_kinematics would find it from the same squared distance. A pair
// clearly apart or clearly touching is told by the squared distance, without a sqrt (the margins
// lie far beyond its rounding); the distance itself decides every pair near the threshold. The
// one branch is on that rare case, so that the pair loop does not stall on the half of its pairs
// that touch.
enum class DryPair { apart, touching, coincident };  // coincident: no normal (or centres not finite)

DryPair dry_pair(double dist2, double touch) {
  const double touch2 = touch * touch;
  const bool far = dist2 > touch2 * (1.0 + 1e-12);
  const bool inside = (dist2 < touch2 * (1.0 - 1e-12)) & (dist2 > 0.0);
  if (far | inside) return inside ? DryPair::touching : DryPair::apart;
  const double dist = std::sqrt(dist2);
  if (!(dist > 0.0)) return DryPair::coincident;
  return touch - dist > 0.0 ? DryPair::touching : DryPair::apart;
}

// A pair apart that no bridge holds or can form needs no kinematics: the gap alone, as
// pair_kinematics computes it (dry: apart; wet: unbridged and beyond the birth distance). A wet
// pair clearly apart is told by its squared distance, as dry_pair tells it.
template <class E>
bool apart(const Body& i, const Body& j, bool bridged, const LiquidProperties& liquid) {
  const double dist2 = (i.x - j.x).squaredNorm();
  const double touch = i.r + j.r;
  if constexpr (!E::bridges) {
    return dry_pair(dist2, touch) == DryPair::apart;
  } else {
    if (bridged) return false;
    const double birth = birth_distance(i.r, j.r, liquid);
    if (dist2 > (touch + birth) * (touch + birth) * (1.0 + 1e-12)) return true;
    const double dist = std::sqrt(dist2);
    if (!(dist > 0.0)) return false;
    const double overlap = touch - dist;
    return overlap <= 0.0 && -overlap > birth;
  }
}

}  // namespace

// All pairs that i owns (partners j > i). The results for j go to the buffer; i's own share is
// summed here, in the same order as the list, and left in force[i] / torque[i] for particle_row.
template <class E>
[[gnu::flatten]] void Simulation::pair_row(std::size_t i) {
  const Body bi{p_.position[i], p_.velocity[i], p_.angular_velocity[i], p_.radius[i], p_.mass[i]};
  Vec3 force = p_.mass[i] * gravity_;
  Vec3 torque = Vec3::Zero();
  double ratio = 0.0;
  ContactLosses losses;
  for (std::size_t k = list_.begin(i); k < list_.end(i); ++k) {
    const std::size_t j = list_.partner(k);
    const Body bj{p_.position[j], p_.velocity[j], p_.angular_velocity[j], p_.radius[j], p_.mass[j]};
    const PairHistoryRef h = list_.history(k);
    if (apart<E>(bi, bj, h.bridged, liquid_.properties)) {
      clear_springs(h);
      buffer_.interacting[k] = 0;
      continue;
    }
    ContactKinematics kin;
    const bool defined = pair_kinematics(bi, bj, kin);
    if (!defined || (!E::bridges && kin.overlap <= 0.0)) {
      clear_springs(h);
      buffer_.interacting[k] = 0;
      ratio = std::max(ratio, defined ? 0.0 : std::numeric_limits<double>::infinity());
      continue;
    }
    const double inertia = rolling_inertia(bi.m, bi.r, bj.m, bj.r);
    const double birth = E::bridges ? birth_distance(bi.r, bj.r, liquid_.properties) : never;
    const ContactForces f = contact_forces<E>(
        kin, h, pair_params_, liquid_, inertia, birth,
        [&] { return form_bridge(bi.r, bj.r, liquid_.properties); }, spring_dt_, false);
    losses += f.losses;
    const Vec3 on_i = f.normal * kin.n + f.tangential;
    buffer_.entry[k] = {on_i, f.torque_j};
    buffer_.normal[k] = f.normal;
    buffer_.interacting[k] = f.interacting ? 1 : 0;
    ratio = std::max(ratio, std::max(kin.overlap, 0.0) / std::min(bi.r, bj.r));
    if (!f.interacting) continue;
    force += on_i;
    torque += f.torque_i;
  }
  losses_[i] += losses;
  p_.force[i] = force;
  p_.torque[i] = torque;
  particle_overlap_ratio_[i] = ratio;
}

namespace {

ParticleColumns columns(const ParticleStore& p) {
  return {p.position.data(), p.velocity.data(), p.angular_velocity.data(), p.radius.data(), p.mass.data()};
}

}  // namespace

// The pair rows [begin, end): pair_row's, or for a Hertz scene on a processor with AVX the same
// sums from packed_pair_rows.
template <class E>
void Simulation::pair_rows(std::size_t begin, std::size_t end) {
  if constexpr (E::normal == NormalModel::hertz)
    if (packed_pairs_) return packed_pair_rows<E>(begin, end);
  for (std::size_t i = begin; i < end; ++i) pair_row<E>(i);
}

// pair_row over the rows [begin, end) of a Hertz scene: the pairs that touch
// (wet: or that a bridge holds, queue_wet_pairs), of one row or of several, go through the lanes
// pack_width at a time in list order, and each result is summed into its row as pair_row sums it.
// The rows' sums, histories and buffer entries are pair_row's to the bit.
template <class E>
[[gnu::flatten]] void Simulation::packed_pair_rows(std::size_t begin, std::size_t end) {
  PackQueue queue;
  queue.pack.particles = columns(p_);
  queue.pack.springs = list_.springs_data();
  queue.pack.bridges = list_.bridges_data();
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3& x_i = p_.position[i];
    const double r_i = p_.radius[i];
    p_.force[i] = p_.mass[i] * gravity_;
    p_.torque[i] = Vec3::Zero();
    particle_overlap_ratio_[i] = 0.0;
    row_losses_[i] = ContactLosses{};
    if constexpr (E::bridges) {
      queue_wet_pairs<E>(i, queue);
      continue;
    }
    for (std::size_t k = list_.begin(i); k < list_.end(i); ++k) {
      const std::size_t j = list_.partner(k);
      const double dist2 = (x_i - p_.position[j]).squaredNorm();
      const DryPair state = dry_pair(dist2, r_i + p_.radius[j]);
      const bool touching = state == DryPair::touching;
      if (state == DryPair::coincident) particle_overlap_ratio_[i] = std::numeric_limits<double>::infinity();
      // Queued either way; only a touching pair advances the queue (no branch on touching).
      queue.stage(i, j, k, dist2);
      buffer_.interacting[k] = 0;  // the pack sets its own
      PairSprings& h = list_.springs(k);
      if (!touching & !(zero_bits(h.tangential) & zero_bits(h.rolling))) clear_springs(h);
      queue.size += touching;
      if (queue.size == pack_width) contact_pack<E>(queue);
    }
  }
  if (queue.size > 0) contact_pack<E>(queue);
  for (std::size_t i = begin; i < end; ++i) losses_[i] += row_losses_[i];
}

// packed_pair_rows' row i of a wet scene: pairs apart are cleared as pair_row clears them; the
// others have their bridge born or broken here (as contact_forces would, with the bridge's
// formation loss) and are queued, touching or not.
template <class E>
void Simulation::queue_wet_pairs(std::size_t i, PackQueue& queue) {
  const Body bi{p_.position[i], p_.velocity[i], p_.angular_velocity[i], p_.radius[i], p_.mass[i]};
  const LiquidProperties& liquid = liquid_.properties;
  for (std::size_t k = list_.begin(i); k < list_.end(i); ++k) {
    const std::size_t j = list_.partner(k);
    const Body bj{p_.position[j], p_.velocity[j], p_.angular_velocity[j], p_.radius[j], p_.mass[j]};
    const PairHistoryRef h = list_.history(k);
    if (apart<E>(bi, bj, h.bridged, liquid)) {
      clear_springs(h);
      buffer_.interacting[k] = 0;
      continue;
    }
    const double dist2 = (bi.x - bj.x).squaredNorm();
    if (!(dist2 > 0.0)) {  // no normal: centres coincide
      clear_springs(h);
      buffer_.interacting[k] = 0;
      particle_overlap_ratio_[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double gap = -(bi.r + bj.r - std::sqrt(dist2));
    const bool formed = step_bridge(h.bridged, h.bridge, gap, birth_distance(bi.r, bj.r, liquid),
                                    [&] { return form_bridge(bi.r, bj.r, liquid); });
    double formation = 0.0;
    if constexpr (E::capillary)
      if (formed) formation = capillary_energy(h.bridge, E::cohesion, gap);
    queue.formation[queue.stage(i, j, k, dist2)] = formation;
    if (++queue.size == pack_width) contact_pack<E>(queue);
  }
}

namespace {

void put(PackLaneVec& a, std::size_t l, const Vec3& v) { a[0][l] = v.x(), a[1][l] = v.y(), a[2][l] = v.z(); }
Vec3 get(const PackLaneVec& a, std::size_t l) { return {a[0][l], a[1][l], a[2][l]}; }

}  // namespace

// The queued contacts through the lanes (dry_hertz_pack or wet_hertz_pack), their results into
// the buffer, the histories and their rows' sums, in queue order; empties the queue. Lanes past
// its size repeat its first pair.
template <class E>
[[gnu::flatten]] void Simulation::contact_pack(PackQueue& queue) {
  WetPairPack& pack = queue.pack;
  constexpr bool rolling = E::rolling != RollingModel::none;
  for (std::size_t l = queue.size; l < pack_width; ++l)
    pack.i[l] = pack.i[0], pack.j[l] = pack.j[0], pack.entry[l] = pack.entry[0],
    pack.dist2[l] = pack.dist2[0];
  if constexpr (E::bridges)
    wet_hertz_pack(E::rolling, pack, pair_params_,
                   WetLaw{E::cohesion, liquid_.friction_total_weight, E::lubrication,
                          liquid_.properties.viscosity, liquid_.properties.min_separation_ratio},
                   spring_dt_);
  else
    dry_hertz_pack(E::rolling, pack, pair_params_, spring_dt_);
  for (std::size_t l = 0; l < queue.size; ++l) {
    const std::size_t i = pack.i[l], k = pack.entry[l];
    const PairHistoryRef h = list_.history(k);
    const bool touching = !E::bridges || pack.overlap[l] > 0.0;
    const bool interacting = touching || h.bridged;
    h.tangential = get(pack.tangential, l);
    if (rolling || !touching) h.rolling = get(pack.rolling, l);  // apart: reset
    const Vec3 on_i = get(pack.on_i, l);
    buffer_.entry[k] = {on_i, get(pack.torque_j, l)};
    buffer_.normal[k] = pack.normal[l];
    buffer_.interacting[k] = interacting ? 1 : 0;
    ContactLosses& losses = row_losses_[i];
    losses.normal_damping += pack.normal_damping[l];
    losses.tangential += pack.tangential_loss[l];
    losses.rolling += pack.rolling_loss[l];
    if constexpr (E::lubrication) losses.lubrication += pack.lubrication_loss[l];
    if constexpr (E::bridges) losses.bridge_formation += queue.formation[l];
    const double ratio = std::max(pack.overlap[l], 0.0) / std::min(p_.radius[i], p_.radius[pack.j[l]]);
    particle_overlap_ratio_[i] = std::max(particle_overlap_ratio_[i], ratio);
    if (!interacting) continue;
    p_.force[i] += on_i;
    p_.torque[i] += get(pack.torque_i, l);
  }
  queue.size = 0;
}

// The pairs that list i as partner, summed into its force and torque.
void Simulation::reverse_sums(std::size_t i, Vec3& force, Vec3& torque) const {
  for (std::size_t r = list_.reverse_begin(i); r < list_.reverse_end(i); ++r) {
    const std::size_t k = list_.reverse_entry(r);
    if (!buffer_.interacting[k]) continue;
    force -= buffer_.entry[k].force;
    torque += buffer_.entry[k].torque_j;
  }
}

// The slot of particle i that keeps the history of surface `key`, or a fresh one (-1: none free,
// which cannot happen, as max_touches() bounds the surfaces); `used` marks the slots in use.
int Simulation::wall_slot(WallSlot* slots, std::uint32_t& used, std::int64_t key) const {
  for (std::uint32_t m = used; m != 0; m &= m - 1)
    if (slots[std::countr_zero(m)].key == key) return std::countr_zero(m);
  const int s = std::countr_zero(~used);  // the first free slot
  if (s >= slots_per_particle_) return -1;
  slots[s] = WallSlot{};
  slots[s].key = key;
  used |= 1u << s;
  return s;
}

// Frees the slots of particle i that no surface came near this step (a free slot, key 0, is
// always a default slot: only slots that held a surface need clearing).
void Simulation::release_wall_slots(std::size_t i, WallSlot* slots, std::uint32_t used, std::uint32_t seen) {
  for (std::uint32_t m = used & ~seen; m != 0; m &= m - 1) slots[std::countr_zero(m)] = WallSlot{};
  wall_used_[i] = used & seen;
}

// After its walls: with `finish`, the wall work, the second half kick and the stability test of i.
void Simulation::finish_particle(std::size_t i, const WallFrame& wf, bool finish, double power,
                                 bool near_wall, double& worst, int& bad) {
  if (!finish) return;
  wall_work_[i] += power * dt_;
  const double half = 0.5 * dt_;
  p_.velocity[i] += half * p_.inverse_mass[i] * p_.force[i];
  p_.angular_velocity[i] += half * p_.inverse_inertia[i] * p_.torque[i];
  worst = std::max(worst, particle_overlap_ratio_[i]);
  // A centre outside the walls is always within reach of one of them (its overlap with that
  // surface exceeds its radius), so particles no wall came near need no outside() test.
  if (!p_.position[i].allFinite() || !p_.velocity[i].allFinite() || !p_.angular_velocity[i].allFinite())
    bad = 1;
  else if (near_wall && walls_.outside(p_.position[i], wf.state))
    bad = 1;
}

// The pairs that list i as partner, then the walls, then finish_particle.
template <class E>
[[gnu::flatten]] void Simulation::particle_row(std::size_t i, const WallFrame& wf, bool finish, double& worst,
                                               int& bad) {
  Vec3 force = p_.force[i];
  Vec3 torque = p_.torque[i];
  double ratio = particle_overlap_ratio_[i];
  reverse_sums(i, force, torque);
  WallSlot* slots = wall_slots_.data() + i * static_cast<std::size_t>(slots_per_particle_);
  std::uint32_t seen = 0;
  double power = 0.0;
  bool near_wall = false;
  const Body bi{p_.position[i], p_.velocity[i], p_.angular_velocity[i], p_.radius[i], p_.mass[i]};
  const double reach = E::bridges ? wall_bridge_reach_ : 0.0;
  std::uint32_t used = wall_used_[i];
  walls_.near(bi.x, bi.r, reach, wf, [&](const WallTouch& t) {
    near_wall = true;
    const int s = wall_slot(slots, used, t.key);
    if (s < 0) return;
    seen |= 1u << s;
    WallSlot& slot = slots[s];
    ContactKinematics kin;
    wall_kinematics(bi, t.n, t.overlap, t.velocity, kin);
    const double birth = (E::bridges && t.bridges) ? wall_birth_distance(bi.r, liquid_.properties) : never;
    const ContactForces f = contact_forces<E>(
        kin, slot.history, wall_params_, liquid_, 1.4 * bi.m * bi.r * bi.r, birth,
        [&] { return form_wall_bridge(bi.r, liquid_.properties); }, spring_dt_, true);
    losses_[i] += f.losses;
    slot.frame_id = t.frame_id;
    slot.point = t.point;
    slot.force_normal = f.normal * kin.n;
    slot.force_tangential = f.tangential;
    slot.capillary = f.capillary;
    slot.elastic_energy = f.elastic_energy;
    slot.bridge_energy = f.bridge_energy;
    slot.interacting = f.interacting;
    const Vec3 on_particle = slot.force_normal + slot.force_tangential;
    force += on_particle;
    torque += f.torque_i;
    power += on_particle.dot(t.velocity);
    ratio = std::max(ratio, std::max(t.overlap, 0.0) / bi.r);
  });
  release_wall_slots(i, slots, used, seen);
  p_.force[i] = force;
  p_.torque[i] = torque;
  particle_overlap_ratio_[i] = ratio;
  finish_particle(i, wf, finish, power, near_wall, worst, bad);
}

// The particle rows [begin, end) of a Hertz scene whose walls carry no bridges (packed_walls_; its
// pairs may be wet): particle_row's sums, with the wall contacts of several particles four at a
// time through dry_hertz_wall_pack. A batch of particles takes its reverse sums and queues its
// wall contacts; once the queue is empty, each particle of the batch is finished. Every sum runs
// in particle_row's order, to the bit.
template <class E>
[[gnu::flatten]] void Simulation::packed_particle_rows(std::size_t begin, std::size_t end,
                                                       const WallFrame& wf, bool finish, double& worst,
                                                       int& bad) {
  WallQueue queue;
  queue.pack.particles = columns(p_);
  std::array<double, WallQueue::batch> power;
  std::array<bool, WallQueue::batch> near_wall;
  for (std::size_t first = begin; first < end; first += WallQueue::batch) {
    const std::size_t last = std::min(first + WallQueue::batch, end);
    queue.first = first;
    for (std::size_t i = first; i < last; ++i) {
      power[i - first] = 0.0, near_wall[i - first] = false;
      if (p_.is_ghost(i)) continue;
      reverse_sums(i, p_.force[i], p_.torque[i]);
      WallSlot* slots = wall_slots_.data() + i * static_cast<std::size_t>(slots_per_particle_);
      std::uint32_t used = wall_used_[i], seen = 0;
      walls_.near(p_.position[i], p_.radius[i], 0.0, wf, [&](const WallTouch& t) {
        near_wall[i - first] = true;
        const int s = wall_slot(slots, used, t.key);
        if (s < 0) return;
        seen |= 1u << s;
        queue.add(i, slots[s], t);
        if (queue.size == pack_width) wall_contact_pack<E>(queue, power);
      });
      release_wall_slots(i, slots, used, seen);
    }
    if (queue.size > 0) wall_contact_pack<E>(queue, power);
    for (std::size_t i = first; i < last; ++i)
      if (!p_.is_ghost(i)) finish_particle(i, wf, finish, power[i - first], near_wall[i - first], worst, bad);
  }
}

std::size_t Simulation::PackQueue::stage(std::size_t i, std::size_t j, std::size_t k, double dist2) {
  pack.i[size] = i, pack.j[size] = j, pack.entry[size] = k, pack.dist2[size] = dist2;
  return size;
}

void Simulation::WallQueue::add(std::size_t i, WallSlot& s, const WallTouch& t) {
  pack.i[size] = i, pack.history[size] = &s.history, slot[size] = &s;
  frame_id[size] = t.frame_id, point[size] = t.point;
  put(pack.n, size, t.n), put(pack.wall_velocity, size, t.velocity);
  pack.overlap[size] = t.overlap;
  ++size;
}

// The queued wall contacts through dry_hertz_wall_pack, their results into their slots and their
// particles' sums (power: the wall power per particle of the batch), in queue order; empties the
// queue. Lanes past its size repeat its first contact.
template <class E>
[[gnu::flatten]] void Simulation::wall_contact_pack(WallQueue& queue,
                                                    std::array<double, WallQueue::batch>& power) {
  WallPack& pack = queue.pack;
  constexpr bool rolling = E::rolling != RollingModel::none;
  for (std::size_t l = queue.size; l < pack_width; ++l) {
    pack.i[l] = pack.i[0], pack.history[l] = pack.history[0];
    put(pack.n, l, get(pack.n, 0)), put(pack.wall_velocity, l, get(pack.wall_velocity, 0));
    pack.overlap[l] = pack.overlap[0];
  }
  dry_hertz_wall_pack(E::rolling, pack, wall_params_, spring_dt_);
  for (std::size_t l = 0; l < queue.size; ++l) {
    const std::size_t i = pack.i[l];
    WallSlot& slot = *queue.slot[l];
    slot.history.tangential = get(pack.tangential, l);
    if (rolling) slot.history.rolling = get(pack.rolling, l);
    ContactLosses& losses = losses_[i];
    losses.normal_damping += pack.normal_damping[l];
    losses.tangential += pack.tangential_loss[l];
    losses.rolling += pack.rolling_loss[l];
    slot.frame_id = queue.frame_id[l];
    slot.point = queue.point[l];
    slot.force_normal = get(pack.force_normal, l);
    slot.force_tangential = get(pack.force_tangential, l);
    slot.capillary = 0.0;
    slot.elastic_energy = pack.elastic_energy[l];
    slot.bridge_energy = 0.0;
    slot.interacting = true;
    const Vec3 on_particle = slot.force_normal + slot.force_tangential;
    p_.force[i] += on_particle;
    p_.torque[i] += get(pack.torque_i, l);
    power[i - queue.first] += on_particle.dot(get(pack.wall_velocity, l));
    const double ratio = std::max(pack.overlap[l], 0.0) / p_.radius[i];
    particle_overlap_ratio_[i] = std::max(particle_overlap_ratio_[i], ratio);
  }
  queue.size = 0;
}

// The particle rows [begin, end): particle_row's, or packed_particle_rows' with packed_walls_.
template <class E>
void Simulation::particle_rows(std::size_t begin, std::size_t end, const WallFrame& wf, bool finish,
                               double& worst, int& bad) {
  if constexpr (E::normal == NormalModel::hertz)
    if (packed_walls_) return packed_particle_rows<E>(begin, end, wf, finish, worst, bad);
  for (std::size_t i = begin; i < end; ++i)
    if (!p_.is_ghost(i)) particle_row<E>(i, wf, finish, worst, bad);
}

// The pair rows, then (after the barrier that makes the buffer complete) the particle rows; run by
// every thread of the enclosing parallel region. Each pair and each particle is computed by exactly
// one thread, whatever the schedule, and every sum runs in list order: the result does not depend
// on the thread count.
// Block b of each loop's partition goes to thread b (schedule(static, 1) over as many blocks as
// threads), and each thread books the time it spends in its rows. The particle loop ends without
// a barrier of its own: every caller ends its parallel region right after it, and the region's
// closing barrier completes the reduction.
template <class E>
void Simulation::force_loops(const WallFrame& wf, bool finish, double& worst, int& bad,
                             Clock::time_point& t_pairs) {
  const RowPartition& pairs = pair_blocks_;
#pragma omp for schedule(static, 1)
  for (int b = 0; b < pairs.blocks(); ++b) {
    const auto t0 = Clock::now();
    pair_rows<E>(pairs.begin(b), pairs.end(b));
    pair_blocks_.add_busy(b, seconds_since(t0));
  }
#pragma omp master
  t_pairs = Clock::now();
  const RowPartition& particles = particle_blocks_;
#pragma omp for schedule(static, 1) reduction(max : worst, bad) nowait
  for (int b = 0; b < particles.blocks(); ++b) {
    const auto t0 = Clock::now();
    particle_rows<E>(particles.begin(b), particles.end(b), wf, finish, worst, bad);
    particle_blocks_.add_busy(b, seconds_since(t0));
  }
}

// The first half kick and the drift of the owned particles, block b by thread b; `moved` is set
// once one has gone further than half the skin since the list was built.
void Simulation::drift(bool built, int& moved) {
  const double half = 0.5 * dt_;
  const RowPartition& rows = particle_blocks_;  // the rows whose second half kick this thread does
#pragma omp for schedule(static, 1) reduction(max : moved)
  for (int b = 0; b < rows.blocks(); ++b)
    for (std::size_t i = rows.begin(b); i < rows.end(b); ++i) {
      if (p_.is_ghost(i)) continue;  // its owner moves it
      p_.velocity[i] += half * p_.inverse_mass[i] * p_.force[i];
      p_.angular_velocity[i] += half * p_.inverse_inertia[i] * p_.torque[i];
      p_.position[i] += dt_ * p_.velocity[i];
      if (built && list_.moved_too_far(i, p_.position[i])) moved = 1;
    }
}

// Rough weights: in the pair loop a row costs the pairs it lists, in the per-particle loop its
// integration and walls (one unit) and the pairs it sums; the measured thread speeds of each loop
// absorb what they miss.
double Simulation::pair_row_cost(std::size_t i) const {
  constexpr double per_row = 0.25;
  if (!list_.built_for(p_)) return per_row;
  return per_row + static_cast<double>(list_.end(i) - list_.begin(i));
}

double Simulation::particle_row_cost(std::size_t i) const {
  constexpr double per_particle = 1.0, listed_by = 0.25;
  if (!list_.built_for(p_)) return per_particle;
  return per_particle + listed_by * static_cast<double>(list_.reverse_end(i) - list_.reverse_begin(i));
}

void Simulation::cut_rows(int team, bool pairs, bool particles) {
  if (pairs) pair_blocks_.cut(p_.owned, team, [this](std::size_t i) { return pair_row_cost(i); });
  if (particles) particle_blocks_.cut(p_.owned, team, [this](std::size_t i) { return particle_row_cost(i); });
}

// With `whole_step`, one velocity-Verlet step: first half kick and drift, the rebuild test, forces,
// second half kick and the stability test. Without a rebuild all of it is one parallel region
// (three barriers: the drift's, the pair loop's and the region's end); a rebuild ends the region
// after the drift, as the build runs its own.
template <class E>
void Simulation::compute_forces(bool whole_step) {
  auto t0 = Clock::now();
  // The evaluation of the initial state measures its forces without advancing the tangential and
  // rolling springs, as LIGGGHTS' setup does; step 1 advances them by its own dt (bench/cross_code).
  spring_dt_ = whole_step ? dt_ : 0.0;
  if (whole_step) {
    clock_.time = static_cast<double>(clock_.step + 1) * dt_;
    ++clock_.step;
    clock_.drum_angle += drum_omega_at(clock_.time) * dt_;
  }
  if (wall_used_stale_) mark_used_wall_slots();
  fit_scratch();
  const WallFrame wf = walls_.frame(wall_state());
  const auto owned = static_cast<std::int64_t>(p_.owned);
  const bool parallel = owned > parallel_threshold;
  const int team = parallel ? omp_get_max_threads() : 1;
  const bool built = list_.built_for(p_);
  if (!pair_blocks_.fits(p_.owned, team)) cut_rows(team);
  int team_ran = 1;  // threads of the last parallel region
  int moved = whole_step && !built ? 1 : 0;
  double worst = 0.0;
  int bad = 0;
  Clock::time_point t_drift = t0, t_pairs = t0;
  // One domain of several must hear from the others between the drift and the forces.
  const bool fused = domain_ == nullptr;
#pragma omp parallel if (parallel)
  {
#pragma omp master
    team_ran = omp_get_num_threads();
    if (whole_step) drift(built, moved);
    if (fused && !moved) {  // the same for every thread: the reduction is complete after the loop's barrier
#pragma omp master
      t_drift = Clock::now();
      force_loops<E>(wf, whole_step, worst, bad, t_pairs);
    }
  }
  if (!fused) {
    moved = domain_->any(moved != 0) ? 1 : 0;
    if (!moved) {
      domain_->refresh_ghosts();
      t_drift = Clock::now();
#pragma omp parallel if (parallel)
      force_loops<E>(wf, whole_step, worst, bad, t_pairs);
    }
  }
  if (moved) {
    t_drift = Clock::now();
    if (domain_) {
      domain_->redistribute();
    } else {
      if (scene_.spatial_sort) sort_particles();
      list_.build(p_, neighbour_settings());
    }
    fit_scratch();
    cut_rows(team);  // the pairs per particle have changed
    const auto t_built = Clock::now();
    timing_.neighbours += std::chrono::duration<double>(t_built - t_drift).count();
#pragma omp parallel if (parallel)
    force_loops<E>(wf, whole_step, worst, bad, t_pairs);
    timing_.integration += std::chrono::duration<double>(t_drift - t0).count();
    timing_.pairs += std::chrono::duration<double>(t_pairs - t_built).count();
  } else {
    timing_.integration += std::chrono::duration<double>(t_drift - t0).count();
    timing_.pairs += std::chrono::duration<double>(t_pairs - t_drift).count();
  }
  timing_.walls += seconds_since(t_pairs);
  if (team_ran == pair_blocks_.blocks()) {  // each loop measured its threads: cut again where uneven
    const bool pairs_uneven = pair_blocks_.count_step();
    const bool particles_uneven = particle_blocks_.count_step();
    cut_rows(team, pairs_uneven, particles_uneven);
  }
  if (!whole_step) return;
  t0 = Clock::now();
  if (domain_) {
    worst = domain_->max(worst);
    bad = domain_->any(bad != 0) ? 1 : 0;
  }
  clock_.max_overlap_ratio = std::max(clock_.max_overlap_ratio, worst);
  if (bad || worst > scene_.max_overlap_ratio) report_instability();
  timing_.integration += seconds_since(t0);
}

// Renumbers the particles in slab order (SlabOrder) over cells one cut-off wide, ties by id,
// so that a particle's partners sit near it in memory. A function of the positions and ids alone:
// the order, and with it every sum, is the same whatever the thread count, and a restart from a
// checkpoint (which keeps the order) continues it exactly.
void Simulation::sort_particles() {
  const std::size_t n = p_.size();
  if (n < 2) return;
  Bounds box;
  for (const Vec3& x : p_.position) box.add(x);
  const SlabOrder slabs = SlabOrder::of(box, sort_cell());
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = slabs.key(p_.position[i]);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return key[a] != key[b] ? key[a] < key[b] : p_.id[a] < p_.id[b];
  });
  bool identity = true;
  for (std::size_t k = 0; k < n && identity; ++k) identity = order[k] == k;
  if (identity) return;
  std::vector<std::uint32_t> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
  p_.permute(order);
  move_wall_slots(order);
  reorder_rows(wall_used_, order), reorder_rows(wall_work_, order), reorder_rows(losses_, order);
  reorder_rows(particle_overlap_ratio_, order);
  list_.renumber(new_index);
  ++sorts_;
}

// The wall slots follow a renumbering (particle k's slots become old particle order[k]'s), but
// only the slots in use are copied: most particles touch no wall, and a free slot is always a
// default one. Leaves wall_used_ in the old order, for the caller to move.
void Simulation::move_wall_slots(const std::vector<std::size_t>& order) {
  if (wall_used_stale_) mark_used_wall_slots();
  const auto per = static_cast<std::size_t>(slots_per_particle_);
  const auto each_held = [&](std::size_t row, std::uint32_t used, auto&& f) {
    for (std::uint32_t m = used; m != 0; m &= m - 1) f(wall_slots_[row * per + std::countr_zero(m)]);
  };
  std::vector<WallSlot> held;
  for (std::size_t k = 0; k < order.size(); ++k)
    each_held(order[k], wall_used_[order[k]], [&](WallSlot& slot) { held.push_back(slot); });
  for (std::size_t i = 0; i < order.size(); ++i)
    each_held(i, wall_used_[i], [](WallSlot& slot) { slot = WallSlot{}; });
  std::size_t next = 0;
  for (std::size_t k = 0; k < order.size(); ++k)
    each_held(k, wall_used_[order[k]], [&](WallSlot& slot) { slot = held[next++]; });
}

void Simulation::step() { (this->*kernel_)(true); }

std::int64_t Simulation::advance(std::int64_t n) {
  std::int64_t done = 0;
  while (done < n && !instability_) {
    step();
    ++done;
  }
  return done;
}

std::vector<double> Simulation::full_overlap_ratios() const {
  std::vector<double> ratio(particle_overlap_ratio_.begin(),
                            particle_overlap_ratio_.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  for (std::size_t i = 0; i < p_.owned; ++i)
    for (std::size_t k = list_.begin(i); k < list_.end(i); ++k) {
      const std::size_t j = list_.partner(k);
      if (j < p_.owned) ratio[j] = std::max(ratio[j], pair_overlap_ratio(p_, i, j));
    }
  return ratio;
}

// The step found a bad particle or too large an overlap: name the first particle (by index) and why.
void Simulation::report_instability() {
  const WallState ws = wall_state();
  const std::vector<double> overlap_ratio = full_overlap_ratios();
  const std::optional<std::string> capped = capped_overlap_guard(scene_);  // the overlaps may be physics
  std::optional<Instability> found;
  std::size_t i = 0;
  for (; i < p_.owned && !found; ++i) {
    if (p_.is_ghost(i)) continue;
    std::string reason;
    if (!p_.position[i].allFinite() || !p_.velocity[i].allFinite() || !p_.angular_velocity[i].allFinite())
      reason = "non-finite position or velocity";
    else if (walls_.outside(p_.position[i], ws))
      reason = "left the domain";
    else if (overlap_ratio[i] > scene_.max_overlap_ratio)
      reason = "overlap " + std::to_string(overlap_ratio[i]) + " of the radius exceeds max_overlap_ratio " +
               std::to_string(scene_.max_overlap_ratio) + " (" +
               capped.value_or("time step too large, or particles too fast or inserted overlapping") + ")";
    if (reason.empty()) continue;
    std::ostringstream what;
    what.precision(9);
    what << "particle " << p_.id[i] << " " << reason << " at step " << clock_.step << ", t = " << clock_.time
         << " s";
    found = Instability{what.str(), p_.id[i], clock_.step, clock_.time};
  }
  instability_ = domain_ ? domain_->first_instability(found, found ? i - 1 : p_.size()) : found;
}

}  // namespace grainbridge::dem
