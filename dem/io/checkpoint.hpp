#pragma once
// checkpoint.h5: the complete state of a run, so that a restart continues bit for bit
// (docs/dem.md "Checkpoint and restart" describes the layout).
#include <filesystem>

#include "dem/simulation/simulation.hpp"

namespace grainbridge::dem {

// Written atomically: a crash while writing leaves the previous checkpoint intact.
void write_checkpoint(const std::filesystem::path& path, const Simulation& sim);

// A simulation of `scene` continuing from the checkpoint. The scene may differ from the one that
// wrote it in its [liquid] table (fill dry, then wet), its output settings and duration; the
// particles, histories, clock and drum angle come from the checkpoint.
Simulation read_checkpoint(const std::filesystem::path& path, const Scene& scene);

}  // namespace grainbridge::dem
