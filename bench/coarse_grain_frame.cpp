// Time to coarse-grain one paper-size frame: 37,500 particles of d = 2 mm in the lower part of a
// drum of radius 48 d and depth 15 d, about 6 contacts per particle (3 pairs each, with a
// capillary share), all fields, xy coordinates, Gaussian w = 0.5 d on a 2 d and a 0.5 d grid,
// 1 and 2 threads. Run: build/bench/coarse_grain_frame --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "coarse_grain/coarse_grainer.hpp"
#include "coarse_grain/settings.hpp"

namespace cg = grainbridge::coarse_grain;
using grainbridge::Frame;
using grainbridge::Vec3;

namespace {

constexpr double d = 2e-3;

Frame drum_frame() {
  Frame f;
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> jitter(-0.02 * d, 0.02 * d);
  const double R = 48 * d;
  std::vector<std::array<int, 3>> cells;
  for (int j = -47; j < 47 && f.size() < 37500; ++j)
    for (int k = 0; k < 15; ++k)
      for (int i = -47; i < 47; ++i) {
        const Vec3 x((i + 0.5) * d + jitter(gen), (j + 0.5) * d + jitter(gen), (k + 0.5) * d + jitter(gen));
        if (std::hypot(x.x(), x.y()) > R - d / 2) continue;
        f.id.push_back(static_cast<std::int64_t>(f.size()));
        f.position.push_back(x);
        f.velocity.push_back(Vec3(0.1 * x.y() / R, -0.1 * x.x() / R, 0.0));
        f.angular_velocity.push_back(Vec3::Zero());
        f.force.push_back(Vec3::Zero());
        f.radius.push_back(d / 2);
        f.mass.push_back(2500.0 * std::numbers::pi / 6 * d * d * d);
        cells.push_back({i, j, k});
      }
  // Contacts with the +x, +y, +z lattice neighbours.
  std::map<std::array<int, 3>, std::int64_t> at;
  for (std::size_t p = 0; p < cells.size(); ++p) at[cells[p]] = static_cast<std::int64_t>(p);
  auto& c = f.contacts;
  for (std::size_t p = 0; p < cells.size(); ++p)
    for (const auto& step : {std::array<int, 3>{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) {
      const auto it = at.find({cells[p][0] + step[0], cells[p][1] + step[1], cells[p][2] + step[2]});
      if (it == at.end()) continue;
      const Vec3 branch = f.position[p] - f.position[it->second];
      c.pairs.push_back({static_cast<std::int64_t>(p), it->second});
      c.branch.push_back(branch);
      c.force_normal.push_back(0.01 * branch.normalized());
      c.force_tangential.push_back(Vec3(0.001, 0.0, 0.0));
      c.force_capillary.push_back(-0.001 * branch.normalized());
      c.bridge.push_back(1);
    }
  return f;
}

const Frame& frame() {
  static const Frame f = drum_frame();
  return f;
}

void coarse_grain_frame(benchmark::State& state, double spacing_d, std::vector<std::string> fields) {
  cg::CoarseGrainSettings s;
  s.spacing_d = spacing_d;
  s.threads = static_cast<int>(state.range(0));
  s.fields = std::move(fields);
  cg::FrameSummary summary;
  summary.add(frame());
  auto config = cg::resolve(s, summary);
  config.block_frames = 1000;  // as from the command line: block fields are derived once per many frames
  cg::CoarseGrainer grainer(std::move(config));
  for (auto _ : state) grainer.add(frame());
  state.counters["particles"] = static_cast<double>(frame().size());
  state.counters["contacts"] = static_cast<double>(frame().contacts.size());
  state.counters["grid_points"] = static_cast<double>(grainer.config().grid.size());
}

void AllFields_Grid2d(benchmark::State& state) { coarse_grain_frame(state, 2.0, {}); }
void AllFields_Grid05d(benchmark::State& state) { coarse_grain_frame(state, 0.5, {}); }
void VelocityOnly_Grid05d(benchmark::State& state) { coarse_grain_frame(state, 0.5, {"velocity"}); }

}  // namespace

BENCHMARK(AllFields_Grid2d)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(AllFields_Grid05d)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(VelocityOnly_Grid05d)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
