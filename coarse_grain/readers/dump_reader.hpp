#pragma once
// LIGGGHTS and LAMMPS text dumps: `dump custom` particle files and `dump local` pair files
// (compute pair/gran/local), plain or gzip-compressed.
#include <filesystem>
#include <functional>

#include "coarse_grain/readers/read_frames.hpp"

namespace grainbridge::coarse_grain {

// Calls visit for every timestep of a `dump custom` file inside the time window, with the contacts
// of the same timestep from options.contact_dumps attached.
void for_each_dump_frame(const std::filesystem::path& path, const ReadOptions& options,
                         const std::function<void(const Frame&)>& visit);

// True if the file (plain or gzip) starts with "ITEM: TIMESTEP".
bool looks_like_dump(const std::filesystem::path& path);

}  // namespace grainbridge::coarse_grain
