#include "coarse_grain/readers/read_frames.hpp"

#include "coarse_grain/readers/dump_reader.hpp"
#include "coarse_grain/readers/snapshot_reader.hpp"
#include "common/error.hpp"
#include "common/hdf5.hpp"
#include "common/input_path.hpp"

namespace grainbridge::coarse_grain {

namespace {

DumpFormat detect(const std::filesystem::path& path) {
  check_input_file(path, "snapshots.h5 or a LIGGGHTS/LAMMPS dump");
  if (h5::is_hdf5(path)) return DumpFormat::grainbridge;
  if (looks_like_dump(path)) return DumpFormat::liggghts;
  throw InputError(
      path.string() +
      ": unknown format: expected a grainbridge snapshots.h5 (HDF5) or a LIGGGHTS/LAMMPS text dump "
      "starting with 'ITEM: TIMESTEP'");
}

}  // namespace

DumpFormat parse_dump_format(const std::string& name) {
  if (name == "auto") return DumpFormat::automatic;
  if (name == "grainbridge") return DumpFormat::grainbridge;
  if (name == "liggghts") return DumpFormat::liggghts;
  if (name == "lammps") return DumpFormat::lammps;
  throw InputError("format '" + name + "': expected one of auto, grainbridge, liggghts, lammps");
}

void for_each_frame(const std::vector<std::filesystem::path>& inputs, const ReadOptions& options,
                    const std::function<void(const Frame&)>& visit) {
  for (const auto& path : inputs) {
    const DumpFormat format = options.format == DumpFormat::automatic ? detect(path) : options.format;
    if (format == DumpFormat::grainbridge) {
      for_each_snapshot_frame(path, options, visit);
    } else {
      // LIGGGHTS and LAMMPS share the dump syntax; only column names differ, and both are accepted.
      for_each_dump_frame(path, options, visit);
    }
  }
}

std::vector<Frame> read_frames(const std::vector<std::filesystem::path>& inputs, const ReadOptions& options) {
  std::vector<Frame> frames;
  for_each_frame(inputs, options, [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

}  // namespace grainbridge::coarse_grain
