#include "dem/simulation/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/file_lock.hpp"
#include "common/snapshot_layout.hpp"
#include "common/thread_limit.hpp"
#include "common/toml_input.hpp"
#include "dem/io/checkpoint.hpp"
#include "dem/io/snapshot_writer.hpp"
#include "dem/io/vtk_writer.hpp"
#include "dem/parallel/domain.hpp"
#include "dem/simulation/simulation.hpp"

namespace grainbridge::dem {

namespace {

using Clock = std::chrono::steady_clock;

const char* const energy_header =
    "time,kinetic_translational,kinetic_rotational,elastic,bridge,gravity_potential,wall_work,dissipated,"
    "loss_normal_damping,loss_tangential,loss_rolling,loss_lubrication,loss_bridge_formation,residual\n";

std::string energy_row(double t, const EnergyBreakdown& e) {
  std::ostringstream row;
  row.precision(10);
  row << t << ',' << e.kinetic_translational << ',' << e.kinetic_rotational << ',' << e.elastic << ','
      << e.bridge << ',' << e.gravity << ',' << e.wall_work << ',' << e.dissipated << ','
      << e.losses.normal_damping << ',' << e.losses.tangential << ',' << e.losses.rolling << ','
      << e.losses.lubrication << ',' << e.losses.bridge_formation << ',' << e.residual << '\n';
  return row.str();
}

// energy.csv rows up to `until` from an earlier run (a restart continues the file). A last line
// without its newline was torn by a crash and is dropped. The times are printed to 10 digits, so
// `until` must lie between rows, not on one: the caller passes half a step past the checkpoint.
std::string previous_energy_rows(const std::filesystem::path& path, double until) {
  std::ifstream in(path);
  std::string line, rows;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: torn
    const double t = std::strtod(line.c_str(), nullptr);
    if (t <= until) rows += line + '\n';
  }
  return rows;
}

// energy.csv, one row appended per snapshot: the file starts (or, on a restart, is cut back to the
// checkpoint's time) atomically, then grows by appends, so a crash can tear only the last line
// and rewriting never grows with the number of rows. sync() at checkpoints puts the rows on disk.
class EnergyLog {
 public:
  EnergyLog(std::filesystem::path path, bool resumed, double until) : path_(std::move(path)) {
    write_text_atomically(path_,
                          energy_header + (resumed ? previous_energy_rows(path_, until) : std::string()));
    file_.open(path_, std::ios::app);
    if (!file_) throw RunError(path_.string() + ": cannot open for appending");
  }
  void append(double time, const EnergyBreakdown& e) {
    file_ << energy_row(time, e) << std::flush;
    if (!file_) throw RunError(path_.string() + ": write failed");
  }
  void sync() { sync_path(path_); }

 private:
  std::filesystem::path path_;
  std::ofstream file_;
};

std::string listed(const std::vector<std::string>& changes) {
  std::string text;
  for (const auto& c : changes) text += "\n  " + c;
  return text;
}

// A restart continues the run that wrote its checkpoint: its scene may change only what
// restart_changes allows. Checked before the checkpoint is read, so that a changed material is
// named as such, not as the time step it changes.
void check_restart_scene(const std::filesystem::path& checkpoint, const std::string& written_under,
                         const std::string& resolved) {
  if (const auto changes = restart_changes(written_under, resolved); !changes.empty())
    throw InputError(checkpoint.string() + ": a restart may change only " + restart_may_change_text() +
                     "; the scene changes" + listed(changes) +
                     "\nStart a new run for these, or restore them in the scene.");
}

// An output directory that already holds snapshots must hold the checkpoint's run's frames up to
// within one snapshot interval of the checkpoint: else the continued files would splice the frames
// of two runs.
// `written_under` and `origin` are the checkpoint's scene and the scene of the run it continues.
void check_restart_directory(const std::filesystem::path& checkpoint, const std::string& written_under,
                             const std::string& origin, const std::filesystem::path& out, std::int64_t step,
                             double dt) {
  const std::filesystem::path snapshots = out / "snapshots.h5";
  if (!std::filesystem::exists(snapshots)) return;
  const h5::Location file = snapshot_layout::open_snapshots(snapshots);
  const auto other_run = [&](const std::string& why) {
    return InputError(out.string() + " holds the output of another run than " + checkpoint.string() + " (" +
                      why + "); restart into the checkpoint's own directory or an empty one");
  };
  const auto parameters = file.group(snapshot_layout::parameters);
  if (parameters.has_attribute(snapshot_layout::scene_attribute)) {
    const auto changes =
        restart_changes(written_under, parameters.string_attribute(snapshot_layout::scene_attribute));
    if (!changes.empty()) throw other_run("its snapshots.h5 has another scene:" + listed(changes));
  }
  if (parameters.has_attribute(snapshot_layout::origin_scene_attribute)) {
    const auto changes =
        trajectory_changes(origin, parameters.string_attribute(snapshot_layout::origin_scene_attribute));
    if (!changes.empty())
      throw other_run("its snapshots.h5 began as a run of another scene than the checkpoint's run:" +
                      listed(changes));
  }
  const std::size_t frames = snapshot_layout::committed_frames(file);
  const std::int64_t last =
      frames == 0 ? -1 : file.read_rows<std::int64_t>(snapshot_layout::commit_step, frames - 1, 1).data.at(0);
  const double interval = parse_scene_text(written_under, checkpoint.string()).output.snapshot_interval;
  if (static_cast<double>(step - last - 1) * dt > interval)  // a step of slack for the schedule's rounding
    throw other_run("its snapshots.h5 ends at step " + std::to_string(last) +
                    ", more than one snapshot interval before the checkpoint's step " + std::to_string(step));
}

// A fresh run into a directory that holds an earlier run replaces it whole: the files it would
// not overwrite at once go first, so that no frame, checkpoint or summary of the earlier run is
// left to be read as this run's (a VTK frame of the earlier run would join ParaView's series).
void clear_earlier_run(const std::filesystem::path& out, std::ostream& log) {
  namespace fs = std::filesystem;
  std::vector<fs::path> earlier;
  for (const char* name : {"checkpoint.h5", "summary.json", "particles.pvd", "drum.pvd"})
    if (fs::exists(out / name)) earlier.push_back(out / name);
  if (fs::is_directory(out / "vtk"))
    for (const auto& e : fs::directory_iterator(out / "vtk")) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() == ".vtp" && (name.starts_with("particles_") || name.starts_with("drum_")))
        earlier.push_back(e.path());
    }
  if (earlier.empty()) return;
  log << "replacing the earlier run in " << out.string() << " (" << earlier.size() << " of its files removed)"
      << std::endl;
  for (const auto& f : earlier) fs::remove(f);
}

std::optional<DrumGeometry> drum_geometry(const Simulation& sim) {
  if (!sim.scene().drum) return std::nullopt;
  const DrumWalls& w = sim.scene().drum->walls;
  return DrumGeometry{w.radius, w.depth, w.lifters, w.lifter_diameter, sim.clock().drum_angle, w.end_plates};
}

class Progress {
 public:
  Progress(std::ostream& log, double end_time)
      : log_(log), end_(end_time), tty_(::isatty(STDERR_FILENO) != 0) {}
  void update(const Simulation& sim, std::int64_t steps_done, Clock::time_point start) {
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.5 : 10.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double rate = steps_done / std::max(elapsed, 1e-9);
    const double eta = (end_ - sim.time()) / sim.time_step() / std::max(rate, 1e-9);
    std::ostringstream line;
    line << std::fixed << std::setprecision(4) << "t = " << sim.time() << " s of " << end_ << " s, "
         << std::setprecision(0) << rate << " steps/s, ETA " << eta << " s";
    if (tty_)
      log_ << '\r' << line.str() << "   " << std::flush;
    else
      log_ << line.str() << std::endl;
  }
  void finish() {
    if (tty_) log_ << std::endl;
  }

 private:
  std::ostream& log_;
  double end_;
  bool tty_;
  Clock::time_point last_ = Clock::now();
};

nlohmann::json decomposition_json(const DomainStats& d) {
  return {{"ranks", d.ranks},
          {"most_owned", d.most_owned},
          {"imbalance", d.imbalance},
          {"ghosts", d.ghosts},
          {"most_ghosts", d.most_ghosts},
          {"pairs", d.pairs},
          {"most_pairs", d.most_pairs},
          {"ghost_bytes_per_step", d.bytes_per_step},
          {"migrations", d.migrations},
          {"rebalances", d.rebalances},
          {"exchange_seconds_rank_0", d.exchange_seconds},
          {"gather_seconds_rank_0", d.gather_seconds}};
}

// `sim` is the whole system; `stepper` the simulation that ran (rank 0's domain under MPI).
nlohmann::json summary_json(const Simulation& sim, const Simulation& stepper, const std::string& status,
                            std::int64_t steps_done, double wall_time, double output_time, int threads,
                            const std::optional<DomainStats>& decomposition) {
  nlohmann::json j;
  j["scene"] = sim.scene().name;
  j["status"] = status;
  j["particles"] = sim.particles().owned;
  j["steps"] = sim.steps();
  j["steps_this_run"] = steps_done;
  j["time_step"] = sim.time_step();
  j["rayleigh_time"] = sim.scene().rayleigh_time();
  j["simulated_time"] = sim.time();
  j["wall_time"] = wall_time;
  j["threads"] = threads;
  j["particle_steps_per_second"] =
      wall_time > 0 ? static_cast<double>(steps_done) * sim.particles().owned / wall_time : 0.0;
  nlohmann::json effects = nlohmann::json::array();
  for (const EffectReport& e : sim.effects())
    if (e.on) effects.push_back(e.name);
  j["effects"] = effects;
  nlohmann::json models;
  for (const SubModel* m : chosen_sub_models(sim.models())) models[std::string(m->kind)] = m->name;
  j["contact_models"] = models;
  j["max_overlap_ratio"] = sim.clock().max_overlap_ratio;
  j["neighbour_builds"] = stepper.neighbours().builds();
  j["spatial_sorts"] = stepper.sorts();  // in this run ([neighbour] sort)
  j["ranks"] = decomposition ? decomposition->ranks : 1;
  if (decomposition) j["decomposition"] = decomposition_json(*decomposition);
  const Timing& t = stepper.timing();
  j["timing"] = {{"neighbours", t.neighbours},
                 {"pairs", t.pairs},
                 {"walls_and_sums", t.walls},
                 {"integration", t.integration},
                 {"output", output_time}};
  // Relative, as each loop's thread partition measured them.
  j["thread_speeds"] = stepper.thread_speeds();
  j["thread_speeds_particles"] = stepper.particle_thread_speeds();
  j["pair_kernel"] = stepper.packed_pairs() ? "avx" : "scalar";
  j["wall_kernel"] = stepper.packed_walls() ? "avx" : "scalar";
  return j;
}

// Runs `open` on rank 0 only. If it fails, every rank throws, so that none waits for rank 0 in
// an exchange: rank 0 its own error (as an AgreedError under MPI), the others an AgreedError.
template <class F>
void on_rank_0_for_all(const Communicator& comm, F&& open) {
  std::exception_ptr error;
  std::string what;
  double code = 0.0;
  if (comm.rank() == 0) {
    try {
      open();
    } catch (const InputError& e) {
      error = std::current_exception(), what = e.what(), code = 2.0;
    } catch (const std::exception& e) {
      error = std::current_exception(), what = e.what(), code = 1.0;
    }
  }
  code = comm.max(code);
  if (code == 0.0) return;
  if (!comm.parallel()) std::rethrow_exception(error);
  throw AgreedError(comm.rank() == 0 ? what : "rank 0 could not open its outputs", static_cast<int>(code));
}

// The steps from t = 0 to `end_time`, the last one reaching it (1e-9 of a step short counts as there).
std::int64_t steps_to(double end_time, double dt) {
  return static_cast<std::int64_t>(std::ceil(end_time / dt - 1e-9));
}

bool state_is_finite(const Simulation& sim) {
  for (const Vec3& x : sim.particles().position)
    if (!x.allFinite()) return false;
  return true;
}

// The evaluation of the placed particles advances nothing, so an overlap beyond the guard there is
// how they were placed, not a step's doing: bad input, named before any output (it had stopped at
// step 1 as "time step too large, or particles too fast or inserted overlapping").
void check_placed_overlaps(const Simulation& placed, const Scene& scene) {
  const std::vector<double> ratio = placed.full_overlap_ratios();
  const auto worst = std::max_element(ratio.begin(), ratio.end());
  if (worst == ratio.end() || !(*worst > scene.max_overlap_ratio)) return;
  const std::size_t i = static_cast<std::size_t>(worst - ratio.begin());
  const ParticleStore& p = placed.particles();
  std::ostringstream what;
  what.precision(6);
  what << (scene.source.empty() ? std::string("scene") : scene.source) << ": key 'particles': particle "
       << p.id[i] << " at (" << p.position[i].x() << ", " << p.position[i].y() << ", " << p.position[i].z()
       << ") m overlaps " << *worst
       << " of the smaller radius as placed (t = 0), the most of any, beyond [guard] max_overlap_ratio "
       << scene.max_overlap_ratio << (scene.max_overlap_ratio_given ? " (given)" : " (derived)")
       << "; expected particles placed apart from each other and from the walls";
  throw InputError(what.str());
}

}  // namespace

void run_scene(const Scene& scene, const RunOptions& options, std::ostream& log) {
  const Communicator& comm = Communicator::world();
  const bool root = comm.rank() == 0;  // the rank that writes
  const int threads = team_size(options.threads, omp_get_num_procs(), "run: RunOptions::threads");
  omp_set_num_threads(threads);
  const std::filesystem::path out = options.output_directory;
  const std::string resolved = resolved_toml(scene);
  const std::string origin = options.restart ? checkpoint_origin_scene(*options.restart) : resolved;
  const std::string written_under = options.restart ? checkpoint_scene(*options.restart) : "";
  if (options.restart) check_restart_scene(*options.restart, written_under, resolved);

  // The whole system, on every rank; under MPI the domains step and rank 0's copy is refreshed
  // from them (gather, a collective) for every output.
  Simulation whole =
      options.restart ? read_checkpoint(*options.restart, scene) : Simulation(scene, scene_particles(scene));
  if (options.restart)
    check_restart_directory(*options.restart, written_under, origin, out, whole.steps(), whole.time_step());
  else
    check_placed_overlaps(whole, scene);
  std::unique_ptr<Domain> domain = comm.parallel() ? std::make_unique<Domain>(comm, whole) : nullptr;
  if (domain && !root)  // only rank 0 gathers the whole system again; the others keep their domain
    whole = Simulation(scene, ParticleStore{}, SimulationOptions{false, false, whole.system_max_radius()});
  Simulation& sim = domain ? domain->local() : whole;
  auto gathered = [&]() -> const Simulation& {
    if (domain) domain->gather(whole);
    return whole;
  };
  const bool resumed = options.restart.has_value();
  if (options.explain && root) {
    for (const EffectReport& e : sim.effects())
      log << e.name << ": " << (e.on ? "on" : "off") << ", " << e.reason << "\n";
    for (const SubModel* m : chosen_sub_models(sim.models()))
      log << m->kind << " model " << m->name << ": " << m->explain << "; keeps " << m->history << "\n";
  }

  const double dt = sim.time_step();
  const double end_time = scene.time.settle + scene.time.duration;
  const std::int64_t total_steps = steps_to(end_time, dt);
  // A restart past its scene's end would run nothing and leave a resolved.toml whose duration
  // ends before the frames do.
  if (resumed && !options.steps && total_steps < sim.steps())
    throw InputError(options.restart->string() + ": the checkpoint is at t = " + format_number(sim.time()) +
                     " s, after the scene's end, [time] settle + duration = " + format_number(end_time) +
                     " s; expected a duration that reaches it (or --steps N)");
  const std::int64_t to_run =
      options.steps ? *options.steps : std::max<std::int64_t>(total_steps - sim.steps(), 0);

  std::optional<SnapshotWriter> snapshots;
  std::optional<VtkSeriesWriter> vtk;
  std::optional<EnergyLog> energy;
  std::optional<FileLock> lock;  // held to the end: a second run into `out` would clear this one's files
  on_rank_0_for_all(comm, [&] {
    std::filesystem::create_directories(out);
    lock = lock_output_directory(out, true, "run, sweep or study");
    if (!resumed) clear_earlier_run(out, log);
    write_text_atomically(out / "resolved.toml", resolved);
    snapshots.emplace(out / "snapshots.h5", resolved, resumed, resumed ? sim.steps() : -1, origin);
    if (scene.output.vtk) vtk.emplace(out, resumed, resumed ? sim.steps() : -1);
    energy.emplace(out / "energy.csv", resumed, sim.time() + 0.5 * dt);
  });

  double output_time = 0.0;  // wall seconds in writing frames and checkpoints, gathers included
  auto timed = [&output_time](auto&& write) {
    const auto t0 = Clock::now();
    write();
    output_time += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  auto write_frame = [&](bool snapshot, bool with_vtk, bool with_contacts) {
    timed([&] {
      const Simulation& state = gathered();
      if (!root) return;
      const Frame f = state.frame(with_contacts && snapshot);
      if (snapshot) snapshots->write(f), energy->append(state.time(), state.energy());
      if (vtk && with_vtk) vtk->write(f, drum_geometry(state));
    });
  };
  auto write_checkpoint_and_energy = [&] {
    timed([&] {
      const Simulation& state = gathered();
      if (!root) return;
      energy->sync();
      write_checkpoint(out / "checkpoint.h5", state, origin);
    });
  };
  auto due = [&](double interval, std::int64_t& next) {
    const auto k = static_cast<std::int64_t>(std::floor((sim.time() + 0.5 * dt) / interval));
    if (k < next) return false;
    next = k + 1;
    return true;
  };
  std::int64_t next_snapshot =
      static_cast<std::int64_t>(std::floor((sim.time() + 0.5 * dt) / scene.output.snapshot_interval)) + 1;
  std::int64_t next_checkpoint =
      static_cast<std::int64_t>(std::floor((sim.time() + 0.5 * dt) / scene.output.checkpoint_interval)) + 1;
  const double vtk_interval = scene.output.vtk_interval.value_or(scene.output.snapshot_interval);
  std::int64_t next_vtk = static_cast<std::int64_t>(std::floor((sim.time() + 0.5 * dt) / vtk_interval)) + 1;
  // Contacts go with the first snapshot at or after each contact instant. The schedule stands where
  // the last frame left it: a restart from a checkpoint between a contact instant and the snapshot
  // that records it still records it. Rank 0 reads the file and tells the others.
  const double contact_interval = scene.output.contact_interval.value_or(scene.output.snapshot_interval);
  const double last_kept = comm.max(root ? snapshots->last_kept_time().value_or(sim.time()) : -1e300);
  std::int64_t next_contacts =
      static_cast<std::int64_t>(std::floor((last_kept + 0.5 * dt) / contact_interval)) + 1;
  if (!resumed) write_frame(true, true, true);

  const auto start = Clock::now();
  output_time = 0.0;  // a part of the wall time from here
  Progress progress(log, sim.time() + to_run * dt);
  std::int64_t done = 0;
  while (done < to_run) {
    sim.step();
    ++done;
    if (sim.instability()) break;
    const bool last = done == to_run;
    const bool snapshot_due = due(scene.output.snapshot_interval, next_snapshot) || last;
    const bool vtk_due = due(vtk_interval, next_vtk) || last;
    const bool contacts_due = snapshot_due && (due(contact_interval, next_contacts) || last);
    if (snapshot_due || (scene.output.vtk && vtk_due)) write_frame(snapshot_due, vtk_due, contacts_due);
    if (due(scene.output.checkpoint_interval, next_checkpoint) || last) write_checkpoint_and_energy();
    if (root) progress.update(sim, done, start);
  }
  if (root) progress.finish();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const double output_in_wall = output_time;  // what is written after this is not in `wall`
  const std::optional<DomainStats> decomposition =
      domain ? std::optional<DomainStats>(domain->stats()) : std::nullopt;
  auto write_summary = [&](const std::string& status) {
    if (root)
      write_text_atomically(
          out / "summary.json",
          summary_json(whole, sim, status, done, wall, output_in_wall, threads, decomposition).dump(2) +
              "\n");
  };
  if (sim.instability()) {
    const std::string status = "stopped: " + sim.instability()->reason;
    if (!comm.any(!state_is_finite(sim))) write_frame(true, true, true);
    write_summary(status);
    const std::string what = status + " (summary in " + (out / "summary.json").string() +
                             "; the last good state is the last periodic checkpoint.h5, if one was written)";
    if (comm.parallel()) throw AgreedError(what, 1);  // every rank stops at this step
    throw RunError(what);
  }
  if (to_run == 0) write_checkpoint_and_energy();
  const std::string status =
      sim.steps() >= total_steps ? "completed" : "stopped: --steps " + std::to_string(to_run) + " done";
  write_summary(status);
  if (root)
    log << status << ": " << done << " steps, t = " << sim.time() << " s, " << wall << " s wall clock, "
        << (wall > 0 ? done * static_cast<double>(whole.particles().owned) / wall : 0.0)
        << " particle-steps/s\n";
}

void check_listed_particles(const Scene& scene) {
  if (scene.packing) return;
  check_placed_overlaps(Simulation(scene, scene_particles(scene)), scene);
}

void print_derived_numbers(const Scene& scene, std::ostream& out) {
  const double r_min = scene.min_radius(), r_max = scene.max_radius();
  const Material& m = scene.material;
  const double mass = m.density * 4.0 / 3.0 * M_PI * r_min * r_min * r_min;
  const double y_eff = effective_youngs_modulus(m, m);
  const std::int64_t count =
      scene.packing ? scene.packing->count : static_cast<std::int64_t>(scene.particles.size());
  out << "# derived numbers\n"
      << "particles = " << count << "\n"
      << "radius_range = [" << r_min << ", " << r_max << "]  # m\n"
      << "rayleigh_time = " << scene.rayleigh_time() << "  # s, smallest particle\n"
      << "time_step = " << scene.time_step() << "  # s = " << scene.time_step() / scene.rayleigh_time()
      << " Rayleigh times, " << describe_time_step(scene) << "\n";
  const double wall_speed = scene.drum ? std::abs(scene.drum_omega()) * scene.drum->walls.radius : 0.0;
  if (scene.contact.normal == NormalModel::hooke) {
    const double duration = M_PI * scene.hooke_time_limit();
    out << "hooke_contact_time = " << duration << "  # s, undamped, " << duration / scene.time_step()
        << " steps\n";
  } else {
    for (double v : {0.1, 1.0, 2.0 * wall_speed}) {
      if (v <= 0.0) continue;
      const HertzImpact h = hertz_impact(0.5 * r_min, 0.5 * mass, y_eff, v);
      out << "hertz_contact_time_at_" << v << "_m_per_s = " << h.duration << "  # s, "
          << h.duration / scene.time_step() << " steps\n";
    }
  }
  const std::int64_t steps = steps_to(scene.time.settle + scene.time.duration, scene.time_step());
  out << "steps = " << steps
      << "\nparticle_steps = " << static_cast<double>(steps) * static_cast<double>(count) << "\n";
  if (scene.drum) {
    const DrumWalls& w = scene.drum->walls;
    out << "fill_solid_volume_fraction = " << scene.solid_volume() / (M_PI * w.radius * w.radius * w.depth)
        << "  # particle volume / drum volume (a bed at 0.6 packing fills about this / 0.6)\n"
        << "wall_speed = " << wall_speed << "  # m/s\n";
  }
}

}  // namespace grainbridge::dem
