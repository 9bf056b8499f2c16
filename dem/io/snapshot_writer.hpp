#pragma once
// Appends particle frames to snapshots.h5 in the H5MD-style layout of docs/snapshot-format.md.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "common/frame.hpp"

namespace grainbridge::dem {

class SnapshotWriter {
 public:
  // Creates `path`, or with `append` continues an existing file, first dropping any frame whose
  // step is greater than `resume_after_step` (frames written after the checkpoint we restart from).
  // `resolved_scene_toml` is stored as the /parameters attribute, and `origin_scene_toml` (the fresh
  // run's scene; empty: this one) beside it.
  SnapshotWriter(const std::filesystem::path& path, const std::string& resolved_scene_toml, bool append,
                 std::int64_t resume_after_step = -1, const std::string& origin_scene_toml = {});
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  // Appends one frame (particles in id order, with its contacts) and makes it durable before
  // returning: a crash afterwards never loses it.
  void write(const Frame& frame);
  std::size_t frames() const;
  // The time of the last frame kept from an existing file (a restart), if any.
  std::optional<double> last_kept_time() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grainbridge::dem
