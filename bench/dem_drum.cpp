// Particle-timesteps per second of the dry DEM (dense box and the drum cases), 1 and 2 threads, 1e3 to 1e5 particles, with
// the time split (pairs, neighbour list, walls + sums, integration) as counters.
// Run once: build-NAME/bench/dem_drum   (or --benchmark_filter=DenseBox)
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <numbers>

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

Scene case_file(const char* name) { return parse_scene(std::string(GRAINBRIDGE_SOURCE_DIR) + "/cases/" + name); }

void run(benchmark::State& state, const Scene& scene) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  Simulation sim(scene, scene_particles(scene));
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
  const double total = (t.pairs - before.pairs) + (t.neighbours - before.neighbours) + (t.walls - before.walls) +
                       (t.integration - before.integration);
  state.counters["particles"] = n;
  state.counters["share_pairs"] = (t.pairs - before.pairs) / total;
  state.counters["share_neighbours"] = (t.neighbours - before.neighbours) / total;
  state.counters["share_walls_sums"] = (t.walls - before.walls) / total;
  state.counters["share_integration"] = (t.integration - before.integration) / total;
  state.counters["contacts_per_particle"] = static_cast<double>(sim.frame().contacts.size()) / n;
  if (sim.instability()) state.SkipWithError(sim.instability()->reason.c_str());
}

void DenseBox(benchmark::State& state) { run(state, dense_box(state.range(0), 6e10)); }
// The drum cases as generated: the packing is still loose and falling (few contacts).
void QuickDrumCase(benchmark::State& state) { run(state, case_file("drum_quick_dry.toml")); }
void PaperDrumCase(benchmark::State& state) { run(state, case_file("drum_paper_dry.toml")); }

void sizes(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (std::int64_t n : {1000, 10000, 37500, 100000}) b->Args({n, threads});
}

}  // namespace

BENCHMARK(DenseBox)->Apply(sizes)->MinTime(1.0)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(QuickDrumCase)->Args({0, 1})->Args({0, 2})->MinTime(1.0)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(PaperDrumCase)->Args({0, 1})->Args({0, 2})->MinTime(1.0)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
