#pragma once
// Frames from our snapshots.h5 (docs/snapshot-format.md), including an interrupted run's file.
#include <cstddef>
#include <filesystem>
#include <functional>

#include "coarse_grain/readers/read_frames.hpp"

namespace grainbridge::coarse_grain {

// Calls visit for each committed frame with time_from <= time <= time_to; returns the number of
// committed frames in the file.
std::size_t for_each_snapshot_frame(const std::filesystem::path& path, const ReadOptions& options,
                                    const std::function<void(const Frame&)>& visit);

}  // namespace grainbridge::coarse_grain
