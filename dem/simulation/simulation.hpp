#pragma once
// The DEM time loop: velocity Verlet as LIGGGHTS fix nve/sphere (dem-physics.md section 9),
// Verlet neighbour list, pair and wall contacts with the force terms the scene enables.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/frame.hpp"
#include "dem/contact/contact_kernel.hpp"
#include "dem/neighbour/neighbour_list.hpp"
#include "dem/particles/particle_store.hpp"
#include "dem/scene/scene.hpp"
#include "dem/walls/walls.hpp"

namespace grainbridge::dem {

// The per-pair force buffer, filled in parallel and summed per particle in a fixed order (so the
// result does not depend on the number of threads).
struct PairForces {
  std::vector<Vec3> force;     // on i (N)
  std::vector<Vec3> torque_i;  // N m
  std::vector<Vec3> torque_j;
  std::vector<double> normal;     // scalar along n (N)
  std::vector<double> capillary;  // N
  std::vector<double> elastic_energy;
  std::vector<double> bridge_energy;
  std::vector<double> overlap_ratio;  // overlap / smaller radius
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
  double wall_work = 0.0;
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
  std::vector<WallSlot>& wall_slots() { return wall_slots_; }
  const std::vector<WallSlot>& wall_slots() const { return wall_slots_; }
  int wall_slots_per_particle() const { return slots_per_particle_; }
  ClockState& clock() { return clock_; }
  const ClockState& clock() const { return clock_; }
  const Walls& walls() const { return walls_; }
  WallState wall_state() const;
  double time() const { return clock_.time; }
  std::int64_t steps() const { return clock_.step; }
  double time_step() const { return dt_; }
  const std::optional<Instability>& instability() const { return instability_; }
  const Timing& timing() const { return timing_; }
  std::vector<EffectReport> effects() const;

  EnergyBreakdown energy() const;
  Frame frame() const;
  // Rebuilds the neighbour list as it was built at `build_positions` (restart).
  void rebuild_neighbours_at(const std::vector<Vec3>& build_positions);
  NeighbourSettings neighbour_settings() const;

 private:
  template <class E> void compute_forces();
  template <class E> void pair_forces();
  template <class E> void particle_forces(std::size_t i, const WallFrame& wf, double& overlap_ratio);
  using ForceKernel = void (Simulation::*)();
  static ForceKernel select_kernel(RollingModel rolling, bool capillary, bool lubrication);
  void kick();
  void drift();
  void check_stability();
  double drum_omega_at(double t) const;
  double mechanical_energy(const EnergyBreakdown& e) const;

  Scene scene_;
  ParticleStore p_;
  SimulationOptions options_;
  Walls walls_;
  ContactParameters pair_params_, wall_params_;
  LiquidContext liquid_;
  double bridge_reach_ = 0.0;       // longest bridge a pair can hold (m)
  double wall_bridge_reach_ = 0.0;  // longest wall bridge (m)
  double dt_ = 0.0;
  Vec3 gravity_ = Vec3::Zero();
  bool capillary_ = false, lubrication_ = false;
  RollingModel rolling_ = RollingModel::none;
  ForceKernel kernel_ = nullptr;
  NeighbourList list_;
  PairForces buffer_;
  std::vector<WallSlot> wall_slots_;
  int slots_per_particle_ = 0;
  std::vector<double> wall_power_;
  std::vector<double> particle_overlap_ratio_;
  ClockState clock_;
  std::optional<Instability> instability_;
  Timing timing_;
};

// The particles of a scene: its explicit list, or its generated packing (ids 0..N-1, lowest first).
ParticleStore scene_particles(const Scene& scene);

}  // namespace grainbridge::dem
