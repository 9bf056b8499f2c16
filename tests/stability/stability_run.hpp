#pragma once
// Runs a small scene written as TOML text and reports what a stability test needs: whether it
// completed or stopped with the instability diagnostic, the largest overlap ratio, and how much
// energy the integration created (it must never create energy: everything that leaves the
// mechanical energy is dissipation by damping, friction, lubrication or bridge hysteresis).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "dem/scene/scene.hpp"
#include "dem/simulation/simulation.hpp"
#include "tests/stability/single_thread.hpp"

namespace grainbridge::stability {

using dem::Simulation;

struct RunReport {
  bool completed = false;
  std::string diagnostic;  // the instability reason when stopped
  std::int64_t steps = 0;
  double max_overlap_ratio = 0.0;
  double energy_created = 0.0;  // max over samples of E(t) - E(0) - wall work (J), <= 0 ideally
  double energy_scale = 0.0;    // largest kinetic + elastic + |bridge| + |wall work| seen (J)
  bool finite = true;           // every position and velocity finite at the end

  double drift() const { return energy_scale > 0.0 ? energy_created / energy_scale : 0.0; }
};

// One folder per test process: ctest runs the instances of a parametrised test at once, and they
// write scenes of the same name.
inline std::filesystem::path scratch_directory() {
  const auto dir =
      std::filesystem::temp_directory_path() / ("grainbridge-stability-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_scene(const std::string& name, const std::string& toml) {
  const auto dir = scratch_directory();
  const auto path = dir / (name + ".toml");
  std::ofstream(path) << toml;
  return path;
}

inline dem::Scene load_scene(const std::string& name, const std::string& toml) {
  return dem::parse_scene(write_scene(name, toml));
}

inline double kinetic_elastic_bridge(const dem::EnergyBreakdown& e) {
  return e.kinetic_translational + e.kinetic_rotational + e.elastic + std::abs(e.bridge);
}

inline bool all_finite(const Simulation& sim) {
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.owned; ++i)
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !p.angular_velocity[i].allFinite())
      return false;
  return true;
}

// Advances `sim` by `steps`, sampling the energy every `sample_every` steps.
inline RunReport run(Simulation& sim, std::int64_t steps, std::int64_t sample_every = 100) {
  RunReport r;
  auto sample = [&] {
    const auto e = sim.energy();
    r.energy_created = std::max(r.energy_created, -e.dissipated);
    r.energy_scale = std::max(r.energy_scale, kinetic_elastic_bridge(e) + std::abs(e.wall_work));
  };
  sample();
  while (r.steps < steps && !sim.instability()) {
    r.steps += sim.advance(std::min(sample_every, steps - r.steps));
    sample();
  }
  r.completed = !sim.instability();
  if (sim.instability()) r.diagnostic = sim.instability()->reason;
  r.max_overlap_ratio = sim.clock().max_overlap_ratio;
  r.finite = all_finite(sim);
  return r;
}

inline void print(const std::string& name, const RunReport& r) {
  std::cout << "[stability] " << name << ": " << (r.completed ? "completed" : "stopped: " + r.diagnostic)
            << ", steps " << r.steps << ", max overlap ratio " << r.max_overlap_ratio << ", energy drift "
            << r.drift() << " (created " << r.energy_created << " J of scale " << r.energy_scale << " J)\n";
}

// The contract of every hard case: finish with bounded energy, or stop with the diagnostic;
// never carry NaN on silently.
inline void expect_completed_or_diagnosed(const RunReport& r, double max_drift) {
  if (r.completed) {
    EXPECT_TRUE(r.finite) << "non-finite state without an instability diagnostic";
    EXPECT_LE(r.drift(), max_drift) << "the integration created energy";
  } else {
    EXPECT_FALSE(r.diagnostic.empty());
  }
}

}  // namespace grainbridge::stability
