#pragma once
// Reading particle frames from our snapshots and from other codes' dumps (LIGGGHTS, LAMMPS).
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "common/frame.hpp"

namespace grainbridge::coarse_grain {

using grainbridge::Frame;

enum class DumpFormat { automatic, grainbridge, liggghts, lammps };

struct ReadOptions {
  DumpFormat format = DumpFormat::automatic;
  std::optional<double> density;                                // kg/m^3, for dumps without a mass column
  double time_from = -std::numeric_limits<double>::infinity();  // s, inclusive
  double time_to = std::numeric_limits<double>::infinity();     // s, inclusive
  std::optional<double> time_step;                   // s per dump timestep, for dumps that store steps only
  std::vector<std::filesystem::path> contact_dumps;  // pair-local dumps matched by timestep
  // Names for the unnamed c_ID[k] columns of the contact dumps (pair_dump.hpp,
  // contact_column_names), one for every dump or one per dump; empty: the dumps' own column names.
  std::vector<std::string> contact_columns;
};

// Calls visit(frame) for every frame of every input inside the time window, in order, without
// holding more than one frame in memory. InputError for unreadable or malformed input.
void for_each_frame(const std::vector<std::filesystem::path>& inputs, const ReadOptions& options,
                    const std::function<void(const Frame&)>& visit);

// Convenience: all frames at once.
std::vector<Frame> read_frames(const std::vector<std::filesystem::path>& inputs, const ReadOptions& options);

DumpFormat parse_dump_format(const std::string& name);  // "auto" | "grainbridge" | "liggghts" | "lammps"

}  // namespace grainbridge::coarse_grain
