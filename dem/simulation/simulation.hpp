#pragma once
// The DEM time loop: velocity Verlet as LIGGGHTS fix nve/sphere (docs/dem.md, "Model choices"),
// Verlet neighbour list, pair and wall contacts with the force terms the scene enables.
// simulation.cpp holds the time loop, the force kernels and the guard; observables.cpp the energy
// and the frames; effects.cpp what run --explain says. The force terms are dem/contact/.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/frame.hpp"
#include "dem/contact/contact_kernel.hpp"
#include "dem/contact/contact_lanes.hpp"
#include "dem/neighbour/neighbour_list.hpp"
#include "dem/particles/particle_store.hpp"
#include "dem/scene/scene.hpp"
#include "dem/simulation/row_partition.hpp"
#include "dem/walls/walls.hpp"

namespace grainbridge::dem {

// What the pair loop leaves for the per-particle sums: the force on i and the torque on j of
// each listed pair (i receives its share inside the pair loop). Filled in parallel and summed per
// particle in a fixed order (so the result does not depend on the number of threads). Energies
// and capillary forces are not kept: energy() and frame() recompute them from the positions and
// the pair histories, which the velocity kick does not change.
struct PairForces {
  struct Entry {
    Vec3 force;     // on i (N)
    Vec3 torque_j;  // N m
  };
  std::vector<Entry> entry;
  std::vector<double> normal;  // scalar along n (N), for frames
  std::vector<std::uint8_t> interacting;
  void resize(std::size_t n);
};

// History and last forces of one particle-wall contact; key 0 = free slot.
struct WallSlot {
  std::int64_t key = 0;
  std::int64_t frame_id = 0;
  PairHistory history;
  Vec3 force_normal = Vec3::Zero();
  Vec3 force_tangential = Vec3::Zero();
  Vec3 point = Vec3::Zero();
  double capillary = 0.0;
  double elastic_energy = 0.0;
  double bridge_energy = 0.0;
  bool interacting = false;
};

struct EnergyBreakdown {
  double kinetic_translational = 0.0;
  double kinetic_rotational = 0.0;
  double elastic = 0.0;     // Hertz 2/5 k_n delta^2 + tangential springs 1/2 k_t xi^2
  double bridge = 0.0;      // capillary potential (<= 0)
  double gravity = 0.0;     // -sum m g.x
  double wall_work = 0.0;   // work done on the particles by the moving walls since t = 0
  double dissipated = 0.0;  // E(0) + wall_work - E(t)
  ContactLosses losses;     // accumulated where they happen, since t = 0
  double residual = 0.0;    // dissipated - losses.total(): what the accounting misses
};

struct Instability {
  std::string reason;
  std::int64_t particle_id = -1;
  std::int64_t step = 0;
  double time = 0.0;
};

struct Timing {  // wall-clock seconds
  double neighbours = 0.0, pairs = 0.0, walls = 0.0, integration = 0.0;
};

// Effect switches for tests: run the wet kernel even if the liquid terms are zero.
struct SimulationOptions {
  bool force_bridge_kernel = false;
  bool initial_forces = true;  // false when a checkpoint supplies forces and histories
  // The largest radius of the whole system (m), which sets the bridge reach; 0: the store's own.
  // A domain holds only part of the particles, and its reach must still be the system's.
  double system_max_radius = 0.0;
  // Dry Hertz pairs through the AVX kernel (dem/contact/contact_lanes.hpp) where the processor
  // has AVX; the same numbers as without, only faster.
  bool packed_pairs = true;
};

// What a step asks of the other domains when the particles are spread over processes
// (dem/parallel/domain.hpp); a simulation without one is the whole system.
class DomainHooks {
 public:
  virtual ~DomainHooks() = default;
  virtual bool any(bool mine) = 0;      // true on some domain
  virtual double max(double mine) = 0;  // over the domains
  virtual void refresh_ghosts() = 0;    // after the drift: the ghosts' positions and velocities
  virtual void redistribute() = 0;      // at a list rebuild: migration, new ghosts, the build
  // The instability the whole system reports: the one of the particle first in the canonical order.
  virtual std::optional<Instability> first_instability(const std::optional<Instability>& mine,
                                                       std::size_t index) = 0;
};

struct EffectReport {
  std::string name;
  bool on = false;
  std::string reason;
};

// The scalars of the state (everything else lives in the particle store and the histories).
struct ClockState {
  double time = 0.0;
  std::int64_t step = 0;
  double drum_angle = 0.0;
  double wall_work = 0.0;  // the drum's work not held per particle (a checkpoint from before they held it)
  double initial_energy = 0.0;
  double max_overlap_ratio = 0.0;
};

class Simulation {
 public:
  Simulation(const Scene& scene, ParticleStore particles, SimulationOptions options = {});

  void step();
  // Runs n steps or until unstable; returns the number done.
  std::int64_t advance(std::int64_t n);

  const Scene& scene() const { return scene_; }
  const ParticleStore& particles() const { return p_; }
  ParticleStore& particles() { return p_; }
  NeighbourList& neighbours() { return list_; }
  const NeighbourList& neighbours() const { return list_; }
  // Slots changed through this reference (a restart) are taken up at the next force evaluation.
  std::vector<WallSlot>& wall_slots() {
    wall_used_stale_ = true;
    return wall_slots_;
  }
  const std::vector<WallSlot>& wall_slots() const { return wall_slots_; }
  int wall_slots_per_particle() const { return slots_per_particle_; }
  std::vector<ContactLosses>& losses() { return losses_; }  // per particle (checkpoint)
  const std::vector<ContactLosses>& losses() const { return losses_; }
  std::vector<double>& wall_work() { return wall_work_; }  // per particle (checkpoint)
  const std::vector<double>& wall_work() const { return wall_work_; }
  double total_wall_work() const;
  ClockState& clock() { return clock_; }
  const ClockState& clock() const { return clock_; }
  const Walls& walls() const { return walls_; }
  WallState wall_state() const;
  double time() const { return clock_.time; }
  std::int64_t steps() const { return clock_.step; }
  double time_step() const { return dt_; }
  const std::optional<Instability>& instability() const { return instability_; }
  const Timing& timing() const { return timing_; }
  // Each OpenMP thread's speed relative to the mean, as the row partition measured it.
  const std::vector<double>& thread_speeds() const { return pair_blocks_.speeds(); }  // in the pair loop
  const std::vector<double>& particle_thread_speeds() const { return particle_blocks_.speeds(); }
  std::int64_t sorts() const { return sorts_; }  // spatial renumberings so far ([neighbour] sort)
  // The pairs go through the AVX kernel (dry Hertz, a processor with AVX, SimulationOptions).
  bool packed_pairs() const { return packed_pairs_; }
  // The wall contacts go through the AVX wall lanes too: packed pairs, and walls without bridges.
  bool packed_walls() const { return packed_walls_; }
  std::vector<EffectReport> effects() const;
  ModelChoice models() const { return {pair_params_.normal, rolling_, cohesion_, lubrication_}; }

  EnergyBreakdown energy() const;
  // Each owned particle's largest overlap / smaller radius over its walls and pairs, as the last
  // force evaluation saw them.
  std::vector<double> full_overlap_ratios() const;
  // The particles and, with `with_contacts`, their contacts (else contacts_recorded is false).
  Frame frame(bool with_contacts = true) const;
  // Rebuilds the neighbour list as it was built at `build_positions` (restart).
  void rebuild_neighbours_at(const std::vector<Vec3>& build_positions);
  NeighbourSettings neighbour_settings() const;
  // The largest cut-off of any pair (m): the cells of the spatial sort, the ghost layer's width.
  double sort_cell() const;
  double system_max_radius() const { return system_max_radius_; }
  // Makes this simulation one domain of a decomposed system (nullptr: the whole system again).
  void attach(DomainHooks* domain) { domain_ = domain; }

 private:
  friend class Domain;  // migration rewrites the particles and everything kept per particle
  // Forces on every particle; with `whole_step` the whole step around them (the kicks and the
  // drift fused into the passes over the particles).
  template <class E>
  void compute_forces(bool whole_step);
  template <class E>
  void force_loops(const WallFrame& wf, bool finish, double& worst, int& bad,
                   std::chrono::steady_clock::time_point& t_pairs);
  template <class E>
  void pair_row(std::size_t i);
  template <class E>
  void pair_rows(std::size_t begin, std::size_t end);
  // Touching pairs waiting for the lanes, in the pack: their rows, partners, list entries and
  // squared distances.
  struct PackQueue {
    WetPairPack pack;                            // a dry scene uses its PairPack part
    std::array<double, pack_width> formation{};  // wet: the potential of a bridge born this step (J)
    std::size_t size = 0;
    // Pair (i, j) of list entry k into the lane after the queued ones; returns that lane (the caller
    // advances `size`).
    std::size_t stage(std::size_t i, std::size_t j, std::size_t k, double dist2);
  };
  template <class E>
  void queue_wet_pairs(std::size_t i, PackQueue& queue);
  template <class E>
  void packed_pair_rows(std::size_t begin, std::size_t end);
  template <class E>
  void contact_pack(PackQueue& queue);
  template <class E>
  void particle_row(std::size_t i, const WallFrame& wf, bool finish, double& worst, int& bad);
  template <class E>
  void particle_rows(std::size_t begin, std::size_t end, const WallFrame& wf, bool finish, double& worst,
                     int& bad);
  void reverse_sums(std::size_t i, Vec3& force, Vec3& torque) const;
  int wall_slot(WallSlot* slots, std::uint32_t& used, std::int64_t key) const;
  void release_wall_slots(std::size_t i, WallSlot* slots, std::uint32_t used, std::uint32_t seen);
  void finish_particle(std::size_t i, const WallFrame& wf, bool finish, double power, bool near_wall,
                       double& worst, int& bad);
  // Touching wall contacts waiting for dry_hertz_wall_pack, of a batch of particles from `first`.
  struct WallQueue {
    static constexpr std::size_t batch = 32;
    WallPack pack;
    std::array<WallSlot*, pack_width> slot{};
    std::array<std::int64_t, pack_width> frame_id{};
    std::array<Vec3, pack_width> point;
    std::size_t size = 0, first = 0;
    void add(std::size_t i, WallSlot& s, const WallTouch& t);
  };
  template <class E>
  void packed_particle_rows(std::size_t begin, std::size_t end, const WallFrame& wf, bool finish,
                            double& worst, int& bad);
  template <class E>
  void wall_contact_pack(WallQueue& queue, std::array<double, WallQueue::batch>& power);
  using ForceKernel = void (Simulation::*)(bool);
  static ForceKernel select_kernel(NormalModel normal, RollingModel rolling, CohesionModel cohesion,
                                   bool lubrication);
  void sort_particles();
  void drift(bool built, int& moved);
  double pair_row_cost(std::size_t i) const;      // a row's work in the pair loop
  double particle_row_cost(std::size_t i) const;  // and in the per-particle loop
  // The partitions (both by default) for the current particles and pairs.
  void cut_rows(int team, bool pairs = true, bool particles = true);
  void mark_used_wall_slots();  // wall_used_ from the slots' keys
  void move_wall_slots(const std::vector<std::size_t>& order);
  void report_instability();
  struct PairState {
    double elastic_energy = 0.0, bridge_energy = 0.0, capillary = 0.0;
  };
  PairState pair_state(std::size_t i, std::size_t k) const;
  double drum_omega_at(double t) const;
  double mechanical_energy(const EnergyBreakdown& e) const;

  Scene scene_;
  ParticleStore p_;
  SimulationOptions options_;
  Walls walls_;
  ContactParameters pair_params_, wall_params_;
  LiquidContext liquid_;
  double system_max_radius_ = 0.0;  // m
  double bridge_reach_ = 0.0;       // longest bridge a pair can hold (m)
  double wall_bridge_reach_ = 0.0;  // longest wall bridge (m)
  double dt_ = 0.0;
  double spring_dt_ = 0.0;  // what the springs advance by in this evaluation: dt_, or 0 for the initial state
  Vec3 gravity_ = Vec3::Zero();
  CohesionModel cohesion_ = CohesionModel::none;
  bool lubrication_ = false;
  RollingModel rolling_ = RollingModel::none;
  ForceKernel kernel_ = nullptr;
  NeighbourList list_;
  // The pair loop and the per-particle loop (and the drift) each cut the rows for themselves: a
  // row's share of the two differs (walls are in the second), and one cut balanced for the sum of
  // both made each loop wait at its barrier for the thread it had overloaded.
  RowPartition pair_blocks_, particle_blocks_;
  PairForces buffer_;
  std::vector<ContactLosses> row_losses_;  // per row, this step's pair losses (packed_pair_rows)
  bool packed_pairs_ = false;
  bool packed_walls_ = false;
  void fit_scratch();  // buffer_ and row_losses_ for the current list and particles
  std::vector<WallSlot> wall_slots_;
  int slots_per_particle_ = 0;
  // Bit s of wall_used_[i]: slot s of particle i holds a surface (key != 0). Lets a particle far
  // from every wall skip its slots, which would otherwise cost a cache line each per step.
  std::vector<std::uint32_t> wall_used_;
  bool wall_used_stale_ = false;
  // The work the moving walls did on each particle since t = 0 (J), summed in the particles' order
  // for energy.csv: the same bits on any number of ranks.
  std::vector<double> wall_work_;
  std::vector<ContactLosses> losses_;  // per particle since t = 0: its pairs (those it owns) and its walls
  std::vector<double> particle_overlap_ratio_;  // largest over the walls and the pairs i owns
  ClockState clock_;
  std::optional<Instability> instability_;
  Timing timing_;
  std::int64_t sorts_ = 0;
  DomainHooks* domain_ = nullptr;
};

// The particles of a scene: its explicit list, or its generated packing (ids 0..N-1, lowest first).
ParticleStore scene_particles(const Scene& scene);

}  // namespace grainbridge::dem
