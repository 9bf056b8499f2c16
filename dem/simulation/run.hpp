#pragma once
// A complete run of a scene with its outputs (docs/dem.md, "Output directory
// directory"): snapshots, VTK, energy.csv, resolved.toml, checkpoint.h5, summary.json.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>

#include "dem/scene/scene.hpp"

namespace grainbridge::dem {

struct RunOptions {
  std::filesystem::path output_directory;
  int threads = 0;                    // 0: all cores
  std::optional<std::int64_t> steps;  // run exactly this many steps
  std::optional<std::filesystem::path> restart;
  bool explain = false;
};

// Returns normally when the run completed or stopped after --steps; throws RunError (after writing
// summary.json) when it became unstable.
void run_scene(const Scene& scene, const RunOptions& options, std::ostream& log);

// For `grainbridge check`: listed particles ([[particles.list]]) placed overlapping beyond the guard
// are the InputError a fresh run gives at t = 0. A generated packing is not built here.
void check_listed_particles(const Scene& scene);

// Derived numbers printed by `grainbridge check`.
void print_derived_numbers(const Scene& scene, std::ostream& out);

}  // namespace grainbridge::dem
