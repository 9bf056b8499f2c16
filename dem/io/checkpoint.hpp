#pragma once
// checkpoint.h5: the complete state of a run, so that a restart continues bit for bit
// (docs/dem.md "Checkpoint and restart" describes the layout).
#include <filesystem>
#include <string>

#include "dem/simulation/simulation.hpp"

namespace grainbridge::dem {

// Written atomically: a crash while writing leaves the previous checkpoint intact.
// `origin_scene` is the scene of the fresh run this one continues (empty: the simulation's own).
void write_checkpoint(const std::filesystem::path& path, const Simulation& sim,
                      const std::string& origin_scene = {});

// A simulation of `scene` continuing from the checkpoint; the particles, histories, clock and
// drum angle come from the checkpoint. `run --restart` allows the scene only the changes that
// restart_changes (dem/scene/scene.hpp) lets through.
Simulation read_checkpoint(const std::filesystem::path& path, const Scene& scene);

// The resolved scene the checkpoint was written under (its attribute `scene`).
std::string checkpoint_scene(const std::filesystem::path& path);
// The scene of the fresh run the checkpoint's run began as (attribute `origin_scene`; a checkpoint
// from before it was kept gives its own scene).
std::string checkpoint_origin_scene(const std::filesystem::path& path);

}  // namespace grainbridge::dem
