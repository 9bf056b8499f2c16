// Wall time of steady drum-layer predictions: one solve at N = 200 and N = 800, and a sweep over
// 1,000 (surface tension, rotation rate) points on one core. Targets: < 10 ms per prediction,
// < 10 s per sweep.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "continuum/drum_layer_model.hpp"

namespace {

using namespace grainbridge::continuum;

// The paper's drum with the Jop glass-bead rheology (cases/rheology/jop_glass_beads.toml).
LayerProblem paper_drum(double gamma, double omega_rpm, int cells) {
  LayerProblem p;
  p.rheology.dry = {0.382, 0.643, 0.279};
  p.rheology.kappa_c = 0.3;
  p.grains = {2.02e-3, 2460.0};
  p.drum_radius = 0.09696;
  p.drum_depth = 0.0303;
  p.fill_fraction = 0.30;
  p.mu_w = 0.3;
  p.surface_tension = gamma;
  p.omega = omega_rpm * 2.0 * std::numbers::pi / 60.0;
  p.theta = 40.0 * std::numbers::pi / 180.0;
  p.cells = cells;
  return p;
}

void BM_SteadyPrediction(benchmark::State& state) {
  const DrumLayerModel model;
  const LayerProblem problem = paper_drum(0.0365, 15.0, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(model.solve(problem).h_max);
}
BENCHMARK(BM_SteadyPrediction)->Arg(200)->Arg(800)->Unit(benchmark::kMillisecond);

void BM_Sweep1000(benchmark::State& state) {
  const DrumLayerModel model;
  for (auto _ : state) {
    int failed = 0;
    for (int i = 0; i < 25; ++i) {
      for (int j = 0; j < 40; ++j) {
        try {
          benchmark::DoNotOptimize(model.solve(paper_drum(0.146 * i / 24.0, 10.0 + 15.0 * j / 39.0, 200)).h_max);
        } catch (const grainbridge::RunError&) {
          ++failed;
        }
      }
    }
    state.counters["failed"] = failed;
  }
}
BENCHMARK(BM_Sweep1000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
