// Wall time of steady drum-layer predictions: one solve at N = 200 and N = 800, and a sweep over
// 1,000 (surface tension, rotation rate) points on one core. Targets: < 10 ms per prediction,
// < 10 s per sweep.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "common/scales.hpp"
#include "continuum/drum_layer_model.hpp"
#include "continuum/rheology_file.hpp"

namespace {

using namespace grainbridge::continuum;

// The paper's drum with the Jop glass-bead rheology and theta from its C_E fit.
LayerProblem paper_drum(double gamma, double omega_rpm, int cells) {
  static const auto file =
      read_rheology_file(std::string(GRAINBRIDGE_SOURCE_DIR) + "/cases/rheology/jop_glass_beads.toml");
  LayerProblem p = file.problem;
  grainbridge::DrumState state;
  state.omega_rpm = omega_rpm;
  state.surface_tension = gamma;
  const double C_E = grainbridge::dimensionless_numbers(state).C_E;
  p.surface_tension = gamma;
  p.omega = grainbridge::rpm_to_rad_per_s(omega_rpm);
  p.theta = file.theta_fit->theta_deg(C_E) * std::numbers::pi / 180.0;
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
          benchmark::DoNotOptimize(
              model.solve(paper_drum(0.146 * i / 24.0, 10.0 + 15.0 * j / 39.0, 200)).h_max);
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
