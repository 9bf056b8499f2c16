#include "dem/io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/toml_input.hpp"
#include "dem/scene/packing.hpp"

namespace grainbridge::dem {

namespace {

constexpr const char* format_name = "grainbridge-checkpoint";
constexpr std::int64_t format_version = 1;

void write_vectors(const h5::Location& g, const std::string& name, const std::vector<Vec3>& v) {
  g.write(name, v.empty() ? nullptr : v.front().data(), h5::Dims{v.size(), 3});
}

std::vector<Vec3> read_vectors(const h5::Location& g, const std::string& name, std::size_t rows) {
  const h5::Array<double> a = g.read<double>(name);
  if (a.dims.size() != 2 || a.dims[0] != rows || a.dims[1] != 3)
    g.fail("dataset '" + name + "' should have shape [" + std::to_string(rows) + "][3]");
  std::vector<Vec3> out(rows);
  for (std::size_t i = 0; i < rows; ++i) out[i] = Vec3(a.data[3 * i], a.data[3 * i + 1], a.data[3 * i + 2]);
  return out;
}

template <class T>
std::vector<T> read_column(const h5::Location& g, const std::string& name, std::size_t rows) {
  h5::Array<T> a = g.read<T>(name);
  if (a.dims.empty() || a.dims[0] != rows)
    g.fail("dataset '" + name + "' should have " + std::to_string(rows) + " rows");
  return std::move(a.data);
}

// One history per row: the springs, the bridge flag and the bridge constants.
struct HistoryColumns {
  std::vector<Vec3> tangential, rolling;
  std::vector<std::uint8_t> bridged;
  std::vector<double> bridge;  // [rows][5]
  void add(const PairHistory& h) {
    tangential.push_back(h.tangential);
    rolling.push_back(h.rolling);
    bridged.push_back(h.bridged ? 1 : 0);
    const CapillaryBridge& b = h.bridge;
    bridge.insert(bridge.end(), {b.prefactor, b.gap_scale, b.exp_b, b.c, b.rupture_distance});
  }
  void write(const h5::Location& g) const {
    write_vectors(g, "tangential", tangential);
    write_vectors(g, "rolling", rolling);
    g.write("bridged", bridged);
    g.write("bridge", bridge.data(), h5::Dims{bridged.size(), 5});
  }
  static HistoryColumns read(const h5::Location& g, std::size_t rows) {
    HistoryColumns c;
    c.tangential = read_vectors(g, "tangential", rows);
    c.rolling = read_vectors(g, "rolling", rows);
    c.bridged = read_column<std::uint8_t>(g, "bridged", rows);
    c.bridge = read_column<double>(g, "bridge", rows);
    return c;
  }
  PairHistory at(std::size_t k) const {
    PairHistory h;
    h.tangential = tangential[k];
    h.rolling = rolling[k];
    h.bridged = bridged[k] != 0;
    const double* b = bridge.data() + 5 * k;
    h.bridge = CapillaryBridge{b[0], b[1], b[2], b[3], b[4]};
    return h;
  }
};

void write_particles(const h5::Location& g, const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  g.write("id", p.id);
  write_vectors(g, "position", p.position);
  write_vectors(g, "velocity", p.velocity);
  write_vectors(g, "angular_velocity", p.angular_velocity);
  write_vectors(g, "force", p.force);
  write_vectors(g, "torque", p.torque);
  g.write("radius", p.radius);
  g.write("mass", p.mass);
  g.write("fixed", p.fixed);
  write_vectors(g, "build_position", sim.neighbours().build_positions());
  std::vector<double> losses;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const ContactLosses& l = sim.losses()[i];
    losses.insert(losses.end(),
                  {l.normal_damping, l.tangential, l.rolling, l.lubrication, l.bridge_formation});
  }
  g.write("losses", losses.data(), h5::Dims{p.size(), 5});
  g.write("wall_work", sim.wall_work());
}

void write_pairs(const h5::Location& g, const Simulation& sim) {
  const NeighbourList& list = sim.neighbours();
  const ParticleStore& p = sim.particles();
  std::vector<std::int64_t> ids;
  HistoryColumns h;
  for (std::size_t i = 0; i < p.owned; ++i)
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      if (!list.history(k).holds_state()) continue;
      ids.insert(ids.end(), {p.id[i], p.id[list.partner(k)]});
      h.add(list.history(k));
    }
  g.write("ids", ids.data(), h5::Dims{ids.size() / 2, 2});
  h.write(g);
}

void write_walls(const h5::Location& g, const Simulation& sim) {
  std::vector<std::int64_t> particle, slot, key, frame_id;
  HistoryColumns h;
  const auto per = static_cast<std::size_t>(sim.wall_slots_per_particle());
  const auto& slots = sim.wall_slots();
  for (std::size_t s = 0; s < slots.size(); ++s) {
    if (slots[s].key == 0) continue;
    particle.push_back(sim.particles().id[s / per]);
    slot.push_back(static_cast<std::int64_t>(s % per));
    key.push_back(slots[s].key);
    frame_id.push_back(slots[s].frame_id);
    h.add(slots[s].history);
  }
  g.write("particle", particle);
  g.write("slot", slot);
  g.write("key", key);
  g.write("frame_id", frame_id);
  h.write(g);
}

void write_clock(const h5::Location& f, const Simulation& sim, const std::string& origin_scene) {
  const ClockState& c = sim.clock();
  f.set_attribute("format", std::string(format_name));
  f.set_attribute("version", format_version);
  f.set_attribute("step", c.step);
  f.set_attribute("time", c.time);
  f.set_attribute("drum_angle", c.drum_angle);
  f.set_attribute("wall_work", sim.total_wall_work());  // J, for readers
  f.set_attribute("wall_work_base", c.wall_work);       // the part not in /particles/wall_work
  f.set_attribute("initial_energy", c.initial_energy);
  f.set_attribute("max_overlap_ratio", c.max_overlap_ratio);
  f.set_attribute("time_step", sim.time_step());
  f.set_attribute("scene", resolved_toml(sim.scene()));
  f.set_attribute("origin_scene", origin_scene.empty() ? resolved_toml(sim.scene()) : origin_scene);
  if (sim.scene().packing) {
    // The generator's state after inserting the packing (nothing draws from it later).
    PortableRng rng(sim.scene().packing->seed);
    generate_packing(*sim.scene().packing, *sim.scene().drum, rng);
    f.set_attribute("rng_state", rng.state());
  }
}

// A clock no run writes (a nan angle, a negative step, a time that is not the step's) is a file
// that was damaged or edited, not a state to continue.
void check_clock(const h5::Location& f, const ClockState& c, double dt) {
  if (c.step < 0) f.fail("attribute 'step': expected a step >= 0, got " + std::to_string(c.step));
  const std::pair<const char*, double> values[] = {{"time", c.time},
                                                   {"drum_angle", c.drum_angle},
                                                   {"wall_work_base", c.wall_work},
                                                   {"initial_energy", c.initial_energy},
                                                   {"max_overlap_ratio", c.max_overlap_ratio}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v))
      f.fail(std::string("attribute '") + name + "': expected a finite number, got " + format_number(v));
  const double expected = static_cast<double>(c.step) * dt;
  if (std::abs(c.time - expected) > 1e-9 * std::max(1.0, std::abs(expected)))
    f.fail("attribute 'time': expected step x time_step = " + format_number(expected) + " s, got " +
           format_number(c.time));
}

ParticleStore read_particles(const h5::Location& g) {
  ParticleStore p;
  p.id = g.read<std::int64_t>("id").data;
  const std::size_t n = p.id.size();
  p.position = read_vectors(g, "position", n);
  p.velocity = read_vectors(g, "velocity", n);
  p.angular_velocity = read_vectors(g, "angular_velocity", n);
  p.force = read_vectors(g, "force", n);
  p.torque = read_vectors(g, "torque", n);
  p.radius = read_column<double>(g, "radius", n);
  p.mass = read_column<double>(g, "mass", n);
  p.fixed = read_column<std::uint8_t>(g, "fixed", n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.mass[i] > 0.0 && std::isfinite(p.mass[i]) && p.radius[i] > 0.0 && std::isfinite(p.radius[i])))
      g.fail("particle " + std::to_string(i) + ": expected a positive, finite mass and radius");
    if (!(p.position[i].allFinite() && p.velocity[i].allFinite() && p.angular_velocity[i].allFinite() &&
          p.force[i].allFinite() && p.torque[i].allFinite()))
      g.fail("particle " + std::to_string(i) +
             ": expected a finite position, velocity, spin, force and torque");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool fixed = p.fixed[i] != 0;
    p.inverse_mass.push_back(fixed ? 0.0 : 1.0 / p.mass[i]);
    p.inverse_inertia.push_back(fixed ? 0.0 : 1.0 / (0.4 * p.mass[i] * p.radius[i] * p.radius[i]));
  }
  p.owned = n;
  return p;
}

void restore_pairs(const h5::Location& g, Simulation& sim,
                   const std::unordered_map<std::int64_t, std::size_t>& index) {
  const h5::Array<std::int64_t> ids = g.read<std::int64_t>("ids");
  const std::size_t rows = ids.dims.empty() ? 0 : ids.dims[0];
  const HistoryColumns h = HistoryColumns::read(g, rows);
  NeighbourList& list = sim.neighbours();
  for (std::size_t k = 0; k < rows; ++k) {
    const auto a = index.find(ids.data[2 * k]), b = index.find(ids.data[2 * k + 1]);
    if (a == index.end() || b == index.end()) g.fail("pair history names an unknown particle id");
    const std::size_t entry = list.find(a->second, b->second);
    if (entry == NeighbourList::npos) {
      // Beyond this scene's list: a wet checkpoint continued dry, whose bridges reached further
      // than the dry list does. Only a bridge holds a pair that far apart, and without the
      // liquid it breaks; a pair with springs there does not come from a valid run.
      if (h.tangential[k] == Vec3::Zero() && h.rolling[k] == Vec3::Zero()) continue;
      g.fail("pair history for a touching pair the neighbour list does not hold");
    }
    list.history(entry) = h.at(k);
  }
}

void restore_walls(const h5::Location& g, Simulation& sim,
                   const std::unordered_map<std::int64_t, std::size_t>& index) {
  const auto particle = g.read<std::int64_t>("particle").data;
  const auto rows = particle.size();
  const auto slot = read_column<std::int64_t>(g, "slot", rows);
  const auto key = read_column<std::int64_t>(g, "key", rows);
  const auto frame_id = read_column<std::int64_t>(g, "frame_id", rows);
  const HistoryColumns h = HistoryColumns::read(g, rows);
  const auto per = static_cast<std::size_t>(sim.wall_slots_per_particle());
  for (std::size_t k = 0; k < rows; ++k) {
    const auto it = index.find(particle[k]);
    if (it == index.end() || slot[k] < 0 || static_cast<std::size_t>(slot[k]) >= per)
      g.fail("wall history does not fit this scene's walls");
    WallSlot& s = sim.wall_slots()[it->second * per + static_cast<std::size_t>(slot[k])];
    s.key = key[k];
    s.frame_id = frame_id[k];
    s.history = h.at(k);
  }
}

// The losses each particle has accumulated; a checkpoint from before they were kept starts at zero.
void restore_losses(const h5::Location& g, Simulation& sim) {
  if (!g.exists("losses")) return;
  const auto values = read_column<double>(g, "losses", sim.particles().size());
  if (values.size() != 5 * sim.particles().size()) g.fail("dataset 'losses': expected [particles][5]");
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const double* v = values.data() + 5 * i;
    sim.losses()[i] = ContactLosses{v[0], v[1], v[2], v[3], v[4]};
  }
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Simulation& sim,
                      const std::string& origin_scene) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    const h5::File f = h5::File::create(tmp);
    write_clock(f, sim, origin_scene);
    write_particles(f.create_group("particles"), sim);
    write_pairs(f.create_group("pairs"), sim);
    write_walls(f.create_group("walls"), sim);
    f.flush();
  });
}

namespace {

h5::File open_checkpoint(const std::filesystem::path& path) {
  if (!h5::is_hdf5(path))
    throw InputError(path.string() + ": not an HDF5 checkpoint (missing or wrong file)");
  h5::File f = h5::File::open(path);
  if (!f.has_attribute("format") || f.string_attribute("format") != format_name)
    f.fail("not a grainbridge checkpoint (attribute 'format' missing)");
  if (f.int_attribute("version") != format_version) f.fail("unsupported checkpoint version");
  return f;
}

}  // namespace

Simulation read_checkpoint(const std::filesystem::path& path, const Scene& scene) {
  const h5::File f = open_checkpoint(path);
  Simulation sim(scene, read_particles(f.group("particles")), SimulationOptions{false, false});
  if (sim.time_step() != f.double_attribute("time_step")) {
    std::ostringstream msg;
    msg.precision(17);
    msg << path.string() << ": the checkpoint was written with time step " << f.double_attribute("time_step")
        << " s, the scene now gives " << sim.time_step()
        << " s; a restart must keep the step (set [time] step)";
    throw InputError(msg.str());
  }
  ClockState& c = sim.clock();
  c.step = f.int_attribute("step");
  c.time = f.double_attribute("time");
  c.drum_angle = f.double_attribute("drum_angle");
  // A checkpoint from before the walls' work was kept per particle holds it all in the attribute.
  const bool per_particle = f.group("particles").exists("wall_work");
  c.wall_work = f.double_attribute(per_particle ? "wall_work_base" : "wall_work");
  if (per_particle)
    sim.wall_work() = read_column<double>(f.group("particles"), "wall_work", sim.particles().size());
  c.initial_energy = f.double_attribute("initial_energy");
  c.max_overlap_ratio = f.double_attribute("max_overlap_ratio");
  check_clock(f, c, sim.time_step());
  // At the saved build positions the list is the one the run had, and the run continues bit for
  // bit. Under another [neighbour] skin that list may miss a pair touching now (the particles moved
  // up to half the old skin since): it is built at the particles' positions, holding every such pair.
  const std::vector<Vec3> build =
      neighbour_settings_changed(f.string_attribute("scene"), resolved_toml(scene))
          ? sim.particles().position
          : read_vectors(f.group("particles"), "build_position", sim.particles().size());
  sim.rebuild_neighbours_at(build);
  restore_losses(f.group("particles"), sim);
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (!index.emplace(sim.particles().id[i], i).second)
      f.fail("particle id " + std::to_string(sim.particles().id[i]) + " appears twice");
  restore_pairs(f.group("pairs"), sim, index);
  restore_walls(f.group("walls"), sim, index);
  return sim;
}

std::string checkpoint_scene(const std::filesystem::path& path) {
  return open_checkpoint(path).string_attribute("scene");
}

std::string checkpoint_origin_scene(const std::filesystem::path& path) {
  const h5::File f = open_checkpoint(path);
  return f.string_attribute(f.has_attribute("origin_scene") ? "origin_scene" : "scene");
}

}  // namespace grainbridge::dem
