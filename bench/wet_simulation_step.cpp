// Cost of a full DEM step, dry against wet (capillary + lubrication), on one thread, for the same
// contact network: 512 beads of 1 mm radius in a simple-cubic block squeezed by six walls, so
// every neighbour (and the walls) touches in both runs and the wet run adds a bridge to each.
// The spec allows the wet step 1.5x the dry one. A second case (`near`) leaves 0.5-20 um gaps:
// the wet block bridges every neighbour while the dry one has few contacts, an upper bound.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>
#include <sstream>

#include "dem/scene/scene.hpp"
#include "dem/simulation/simulation.hpp"

namespace grainbridge::dem {
namespace {

constexpr int per_side = 8;

std::string walls(double lo, double hi) {
  std::ostringstream s;
  s.precision(17);
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      double point[3] = {0, 0, 0}, normal[3] = {0, 0, 0};
      point[axis] = side < 0 ? lo : hi;
      normal[axis] = -side;
      s << "[[walls]]\ntype = \"plane\"\npoint = [" << point[0] << ", " << point[1] << ", " << point[2]
        << "]\nnormal = [" << normal[0] << ", " << normal[1] << ", " << normal[2] << "]\n";
    }
  return s.str();
}

std::string block_scene(bool wet, bool squeezed) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> spread(-1.0, 1.0);
  const double spacing = squeezed ? 1.9995e-3 : 2.0005e-3;
  std::ostringstream s;
  s.precision(17);
  s << "[particles]\n";
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k)
        s << "[[particles.list]]\nposition = [" << i * spacing << ", " << j * spacing << ", " << k * spacing
          << "]\nradius = " << (squeezed ? 1e-3 : 1e-3 * (0.995 + 0.005 * spread(rng))) << "\n";
  const double inset = squeezed ? 0.25e-6 : -1e-5;
  s << walls(-(1e-3 - inset), (per_side - 1) * spacing + 1e-3 - inset);
  if (wet) s << "[liquid]\nsurface_tension = 0.073\nviscosity = 8.9e-4\n";
  return s.str();
}

void BM_SimulationStep(benchmark::State& state) {
  omp_set_num_threads(1);
  const bool wet = state.range(0) != 0, squeezed = state.range(1) != 0;
  const Scene scene = parse_scene_text(block_scene(wet, squeezed), "block");
  Simulation sim(scene, scene_particles(scene));
  sim.advance(100);  // bridges formed, neighbour list settled
  for (auto _ : state) sim.advance(10);
  state.SetItemsProcessed(state.iterations() * 10 * static_cast<std::int64_t>(sim.particles().owned));
  state.SetLabel(std::string(wet ? "wet" : "dry") + (squeezed ? " squeezed" : " near"));
}

BENCHMARK(BM_SimulationStep)
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace grainbridge::dem

BENCHMARK_MAIN();
