#include "dem/simulation/simulation.hpp"

// What a simulation reports about its state without advancing it: the energy breakdown and the
// frame with its contacts, recomputed from positions and histories by the kernel's own functions.

namespace grainbridge::dem {

// The terms of listed pair k (owner i) that depend on positions and history only, as the last force
// evaluation computed them (the same functions on the same numbers).
Simulation::PairState Simulation::pair_state(std::size_t i, std::size_t k) const {
  PairState s;
  const std::size_t j = list_.partner(k);
  const Body bi{p_.position[i], p_.velocity[i], p_.angular_velocity[i], p_.radius[i], p_.mass[i]};
  const Body bj{p_.position[j], p_.velocity[j], p_.angular_velocity[j], p_.radius[j], p_.mass[j]};
  ContactKinematics kin;
  if (!pair_kinematics(bi, bj, kin)) return s;
  const PairHistory& h = list_.history(k);
  if (cohesion_ != CohesionModel::none && h.bridged) {
    s.capillary = capillary_force(h.bridge, cohesion_, kin.gap());
    s.bridge_energy = -capillary_energy(h.bridge, cohesion_, kin.gap());
  }
  if (kin.overlap > 0.0) {
    const NormalContact normal = normal_contact(pair_params_.normal, kin, pair_params_, 0.0);
    s.elastic_energy = contact_elastic_energy(pair_params_.normal, normal, kin.overlap, h.tangential);
  }
  return s;
}

EnergyBreakdown Simulation::energy() const {
  EnergyBreakdown e;
  for (std::size_t i = 0; i < p_.owned; ++i) {
    if (!p_.fixed[i]) {
      e.kinetic_translational += 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm();
      e.kinetic_rotational +=
          0.5 * (0.4 * p_.mass[i] * p_.radius[i] * p_.radius[i]) * p_.angular_velocity[i].squaredNorm();
    }
    e.gravity -= p_.mass[i] * gravity_.dot(p_.position[i]);
    const WallSlot* slots = wall_slots_.data() + i * static_cast<std::size_t>(slots_per_particle_);
    for (int s = 0; s < slots_per_particle_; ++s) {
      e.elastic += slots[s].elastic_energy;
      e.bridge += slots[s].bridge_energy;
    }
  }
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::size_t k = list_.begin(i); k < list_.end(i); ++k) {
      if (k >= buffer_.interacting.size() || !buffer_.interacting[k]) continue;
      const PairState ps = pair_state(i, k);
      e.elastic += ps.elastic_energy;
      e.bridge += ps.bridge_energy;
    }
  for (std::size_t i = 0; i < p_.owned; ++i) e.losses += losses_[i];
  e.wall_work = total_wall_work();
  e.dissipated = clock_.initial_energy + e.wall_work - mechanical_energy(e);
  e.residual = e.dissipated - e.losses.total();
  return e;
}

double Simulation::total_wall_work() const {
  double w = clock_.wall_work;
  for (std::size_t i = 0; i < p_.owned; ++i)
    if (!p_.is_ghost(i)) w += wall_work_[i];
  return w;
}

double Simulation::mechanical_energy(const EnergyBreakdown& e) const {
  return e.kinetic_translational + e.kinetic_rotational + e.elastic + e.bridge + e.gravity;
}

namespace {

// The capillary part of a contact's force on i (pull > 0 along -n): an exact +0 where no bridge
// pulls, never -0, so that a frame without bridges holds only zeros (the snapshot writer then
// stores none of them).
Vec3 capillary_vector(double pull, const Vec3& n) { return pull == 0.0 ? Vec3::Zero() : Vec3(-pull * n); }

}  // namespace

// A sorted run ([neighbour] sort) holds its particles in memory order; frames list them by id, as
// every reader (and ParaView matching points between VTK frames) expects.
Frame Simulation::frame(bool with_contacts) const {
  Frame f;
  f.time = clock_.time;
  f.step = clock_.step;
  f.id.assign(p_.id.begin(), p_.id.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.position.assign(p_.position.begin(), p_.position.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.velocity.assign(p_.velocity.begin(), p_.velocity.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.angular_velocity.assign(p_.angular_velocity.begin(),
                            p_.angular_velocity.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.force.assign(p_.force.begin(), p_.force.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.radius.assign(p_.radius.begin(), p_.radius.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.mass.assign(p_.mass.begin(), p_.mass.begin() + static_cast<std::ptrdiff_t>(p_.owned));
  f.contacts_recorded = with_contacts;
  if (!with_contacts) return in_id_order(std::move(f));
  FrameContacts& c = f.contacts;
  auto add = [&](std::int64_t a, std::int64_t b, const Vec3& branch, const Vec3& fn, const Vec3& ft,
                 const Vec3& fc, bool bridged) {
    c.pairs.push_back({a, b});
    c.branch.push_back(branch);
    c.force_normal.push_back(fn);
    c.force_tangential.push_back(ft);
    c.force_capillary.push_back(fc);
    c.bridge.push_back(bridged ? 1 : 0);
  };
  for (std::size_t i = 0; i < p_.owned; ++i) {
    for (std::size_t k = list_.begin(i); k < list_.end(i); ++k) {
      if (k >= buffer_.interacting.size() || !buffer_.interacting[k]) continue;
      const std::size_t j = list_.partner(k);
      const Vec3 branch = p_.position[i] - p_.position[j];
      const Vec3 n = branch.normalized();
      const Vec3 fn = buffer_.normal[k] * n;
      const Vec3 on_i = buffer_.entry[k].force;
      add(p_.id[i], p_.id[j], branch, fn, on_i - fn, capillary_vector(pair_state(i, k).capillary, n),
          list_.history(k).bridged);
    }
    const WallSlot* slots = wall_slots_.data() + i * static_cast<std::size_t>(slots_per_particle_);
    for (int s = 0; s < slots_per_particle_; ++s) {
      const WallSlot& w = slots[s];
      if (!w.interacting) continue;
      add(p_.id[i], w.frame_id, p_.position[i] - w.point, w.force_normal, w.force_tangential,
          capillary_vector(w.capillary, (p_.position[i] - w.point).normalized()), w.history.bridged);
    }
  }
  return in_id_order(std::move(f));
}

}  // namespace grainbridge::dem
