// Particle-timesteps per second of the dry DEM (dense box and the drum cases), 1 and 2 threads, 1e3 to 1e5
// particles, with the time split (pairs, neighbour list, walls + sums + second kick, integration) and the
// contacts per particle as counters. The drum cases are timed on a settled bed with the drum turning: the
// first run settles each drum (softened modulus, then the case's own, about 15 minutes for the paper drum)
// and keeps the state as a checkpoint beside this program; later runs read it back. The drum cases also run
// with their particles numbered at random, without and with [neighbour] sort. Run once:
// build-NAME/bench/dem_drum   (or --benchmark_filter=DenseBox)
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/io/checkpoint.hpp"
#include "dem/scene/scene.hpp"
#include "dem/simulation/simulation.hpp"

namespace {

using namespace grainbridge;
using namespace grainbridge::dem;

// A simple cubic lattice compressed by 1e-4 d inside a box of six planes: every particle keeps
// touching its 6 lattice neighbours, so each step does the contact work of a dense bed.
Scene dense_box(std::int64_t count, double youngs_modulus) {
  const double d = 2e-3, r = 0.5 * d, a = d * (1.0 - 1e-4);
  const auto side = static_cast<int>(std::lround(std::cbrt(static_cast<double>(count))));
  Scene s;
  s.name = "bench";
  s.material.youngs_modulus = youngs_modulus;
  s.time.settle = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    PlaneWall low, high;
    low.normal = high.normal = Vec3::Zero();
    low.normal[axis] = 1.0;
    high.normal[axis] = -1.0;
    low.point = Vec3::Constant(-0.5 * a);
    high.point = Vec3::Constant((side - 0.5) * a);
    s.planes.push_back(low);
    s.planes.push_back(high);
  }
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        ExplicitParticle p;
        p.position = Vec3(i * a, j * a, k * a);
        p.radius = r;
        s.particles.push_back(p);
      }
  return s;
}

Scene case_file(const char* name) {
  return parse_scene(std::string(GRAINBRIDGE_SOURCE_DIR) + "/cases/" + name);
}

// The case's scene with the drum turning from t = 0 (a timed step then sees moving walls).
Scene turning(Scene s) {
  s.time.settle = 0.0;
  return s;
}

// `scene` with another Young's modulus (walls alike), its automatic step following it.
Scene with_modulus(Scene s, double youngs_modulus, double rayleigh_fraction) {
  s.material.youngs_modulus = youngs_modulus;
  if (s.walls_material) s.walls_material->youngs_modulus = youngs_modulus;
  s.time.rayleigh_fraction = rayleigh_fraction;
  s.max_overlap_ratio = 0.3;  // soft beads landing
  return s;
}

void advance_or_throw(Simulation& sim, std::int64_t steps) {
  sim.advance(steps);
  if (sim.instability()) throw std::runtime_error("settling: " + sim.instability()->reason);
}

// Removes the kinetic energy every `every` steps: the bed creeps into the static packing of this modulus.
void quench(Simulation& sim, std::int64_t steps, std::int64_t every) {
  for (std::int64_t done = 0; done < steps; done += every) {
    advance_or_throw(sim, every);
    ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.owned; ++i) {
      p.velocity[i].setZero();
      p.angular_velocity[i].setZero();
    }
  }
}

double mean_speed(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  double sum = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) sum += p.velocity[i].norm();
  return p.owned > 0 ? sum / static_cast<double>(p.owned) : 0.0;
}

// Quick-min relaxation (as LAMMPS' min_style quickmin): a particle moving against its force stops.
// Unlike a periodic quench it lets the bed move as far as its overlaps need, so that a stiffened
// bed sheds the elastic energy it was given instead of keeping it for the timed run to release.
void quick_min(Simulation& sim, std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) {
    advance_or_throw(sim, 1);
    ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.owned; ++i) {
      if (p.force[i].dot(p.velocity[i]) < 0.0) p.velocity[i].setZero();
      if (p.torque[i].dot(p.angular_velocity[i]) < 0.0) p.angular_velocity[i].setZero();
    }
  }
}

// Lets the generated packing fall and settle in the still drum with a softened modulus, then stiffens it in
// steps of about 100x, relaxing at each, so that the case's own modulus finds overlaps it can relax without
// popping. At the case's modulus the bed is relaxed until 1,000 free steps leave it slower than 1 mm/s on
// average (it would otherwise fly apart under the stored elastic energy). The last stage runs `target`
// itself (drum turning).
Simulation settle(const Scene& target) {
  constexpr double soft = 1e7, fall_time = 0.25;  // Pa, s: the lattice collapses and the bed comes to rest
  constexpr double at_rest = 1e-3;                // m/s, mean speed after free steps
  Scene still = target;
  still.time.settle = 1e9;  // every stage restarts the clock: the lifters must not move
  Scene s = with_modulus(still, std::min(soft, target.material.youngs_modulus), 0.2);
  auto sim = std::make_unique<Simulation>(s, scene_particles(s));
  advance_or_throw(*sim, static_cast<std::int64_t>(std::ceil(fall_time / sim->time_step())));
  quench(*sim, 2000, 20);
  for (double e = 100.0 * s.material.youngs_modulus;; e *= 100.0) {
    const bool last = e >= target.material.youngs_modulus;
    s = with_modulus(still, last ? target.material.youngs_modulus : e,
                     last ? target.time.rayleigh_fraction : 0.1);
    if (last) s.time.step = target.time.step;
    ParticleStore carried = sim->particles();
    sim = std::make_unique<Simulation>(s, std::move(carried));
    quick_min(*sim, 2000);
    if (last) break;
  }
  for (int round = 0;; ++round) {  // at the case's modulus, still drum
    quench(*sim, 20, 20);
    advance_or_throw(*sim, 1000);
    const double v = mean_speed(*sim);
    std::fprintf(stderr, "settling at %.3g Pa: mean speed %.3g m/s after 1000 free steps\n",
                 target.material.youngs_modulus, v);
    if (v < at_rest) break;
    if (round == 40) throw std::runtime_error("settling: the bed does not come to rest");
    quick_min(*sim, 5000);
  }
  ParticleStore carried = sim->particles();
  carried.velocity.assign(carried.size(), Vec3::Zero());
  carried.angular_velocity.assign(carried.size(), Vec3::Zero());
  return Simulation(target, std::move(carried));
}

// Names the settled state after the scene and the settling recipe: an edited case settles again.
std::string cache_key(const Scene& scene) {
  constexpr int recipe = 2;  // raise when settle() changes
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : resolved_toml(scene) + std::to_string(recipe))
    h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// The settled bed of a drum case, settled once and then read from a checkpoint beside the benchmark.
Simulation settled_drum(const char* name) {
  const Scene scene = turning(case_file(name));
  const std::filesystem::path cache =
      std::filesystem::path(GRAINBRIDGE_BENCH_DIR) /
      (std::filesystem::path(name).stem().string() + "_settled_" + cache_key(scene) + ".h5");
  if (std::filesystem::exists(cache)) {
    try {
      return read_checkpoint(cache, scene);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s; settling again\n", cache.c_str(), e.what());
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim = settle(scene);
  write_checkpoint(cache, sim);
  std::fprintf(stderr, "settled %s in %.0f s, kept in %s\n", name,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), cache.c_str());
  return sim;
}

void run(benchmark::State& state, Simulation sim) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  sim.advance(10);
  const Timing before = sim.timing();
  std::int64_t steps = 0;
  for (auto _ : state) {
    sim.step();
    ++steps;
  }
  const double n = static_cast<double>(sim.particles().size());
  state.SetItemsProcessed(static_cast<std::int64_t>(steps * n));
  const Timing& t = sim.timing();
  const double total = (t.pairs - before.pairs) + (t.neighbours - before.neighbours) +
                       (t.walls - before.walls) + (t.integration - before.integration);
  state.counters["particles"] = n;
  state.counters["share_pairs"] = (t.pairs - before.pairs) / total;
  state.counters["share_neighbours"] = (t.neighbours - before.neighbours) / total;
  state.counters["share_walls_sums"] = (t.walls - before.walls) / total;
  state.counters["share_integration"] = (t.integration - before.integration) / total;
  const FrameContacts contacts = sim.frame().contacts;
  std::size_t with_walls = 0;
  for (const auto& [a, b] : contacts.pairs) with_walls += wall_id::is_wall(b) ? 1 : 0;
  state.counters["contacts_per_particle"] = static_cast<double>(contacts.size()) / n;
  state.counters["wall_contacts_per_particle"] = static_cast<double>(with_walls) / n;
  state.counters["listed_pairs_per_particle"] =
      static_cast<double>(std::as_const(sim).neighbours().pairs()) / n;
  if (sim.instability()) state.SkipWithError(sim.instability()->reason.c_str());
}

void run(benchmark::State& state, const Scene& scene) {
  run(state, Simulation(scene, scene_particles(scene)));
}

// The settled bed with its particles numbered in a random order, as memory order drifts from space
// over many revolutions (the contact springs start afresh), with [neighbour] sort on or off.
Simulation shuffled(const Simulation& settled, bool sort) {
  ParticleStore p = settled.particles();
  std::vector<std::size_t> order(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::uint64_t state = 12345;  // a fixed LCG: the same order on every machine
  for (std::size_t k = order.size(); k > 1; --k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(order[k - 1], order[(state >> 33) % k]);
  }
  p.permute(order);
  Scene scene = settled.scene();
  scene.spatial_sort = sort;
  return Simulation(scene, std::move(p));
}

void DenseBox(benchmark::State& state) { run(state, dense_box(state.range(0), 6e10)); }
// The drum cases settled (a bed at rest, drum turning): the contacts of a dense flow. Argument 0:
// 0 the settled numbering, 1 shuffled, 2 shuffled with [neighbour] sort.
void drum_case(benchmark::State& state, const char* name) {
  Simulation settled = settled_drum(name);
  if (state.range(0) == 0) return run(state, std::move(settled));
  run(state, shuffled(settled, state.range(0) == 2));
}
void QuickDrumCase(benchmark::State& state) { drum_case(state, "drum_quick_dry.toml"); }
void PaperDrumCase(benchmark::State& state) { drum_case(state, "drum_paper_dry.toml"); }

void sizes(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (std::int64_t n : {1000, 10000, 37500, 100000}) b->Args({n, threads});
}

}  // namespace

BENCHMARK(DenseBox)->Apply(sizes)->MinTime(1.0)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(QuickDrumCase)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->MinTime(1.0)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(PaperDrumCase)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->MinTime(1.0)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
