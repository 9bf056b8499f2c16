#pragma once
// Object names of snapshots.h5, shared by the writer (dem/io) and the reader (coarse_grain/readers)
// so that the two cannot drift apart. docs/snapshot-format.md describes the layout for users.
#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/frame.hpp"
#include "common/hdf5.hpp"

namespace grainbridge::snapshot_layout {

inline const std::string h5md = "/h5md";
inline const std::string particles = "/particles/all";
inline const std::string contacts = "/contacts";
inline const std::string parameters = "/parameters";
inline const std::string scene_attribute = "scene_toml";
// The scene of the fresh run the file's frames began with, kept through restarts: a restart into
// the directory must continue that run, not another one of a scene that differs only in what a
// restart may change.
inline const std::string origin_scene_attribute = "origin_scene_toml";
inline const std::string format_version = "1.1";
inline const std::string creator = "grainbridge";

// Per-particle time series: particles/<name>/{value, step, time}.
inline const std::array<std::string, 4> vector_fields{"position", "velocity", "angular_velocity", "force"};
inline const std::array<std::string, 3> scalar_fields{"radius", "mass", "id"};

inline std::string value(const std::string& field) { return particles + "/" + field + "/value"; }
inline std::string step(const std::string& field) { return particles + "/" + field + "/step"; }
inline std::string time(const std::string& field) { return particles + "/" + field + "/time"; }

// The frame is committed by the append to this dataset, written after everything else of the
// frame is on disk; a frame whose commit step is -1 (the fill value) was interrupted.
inline const std::string commit_step = particles + "/position/step";

// Contacts of all frames, one row per contact, frames one after another: frame f holds rows
// [frame_start[f], frame_start[f] + frame_count[f]). A flat table instead of one group per frame
// because HDF5 1.10 cannot create objects in SWMR mode, the mode that keeps the file valid
// through a crash.
inline const std::array<std::string, 4> contact_vectors{"branch", "force_normal", "force_tangential",
                                                        "force_capillary"};
inline const std::string contact_pairs = contacts + "/pairs";
inline const std::string contact_bridge = contacts + "/bridge";
inline const std::string contact_frame_start = contacts + "/frame_start";
inline const std::string contact_frame_count = contacts + "/frame_count";
// 1 where the frame's contacts were recorded, 0 where the run skipped them (frame_count 0 then);
// files without it recorded every frame.
inline const std::string contact_recorded = contacts + "/recorded";
inline std::string contact_vector(const std::string& name) { return contacts + "/" + name; }

// Every dataset indexed by frame, in the order the writer appends them (the commit step last).
inline std::vector<std::string> frame_series() {
  std::vector<std::string> names;
  auto add_field = [&](const std::string& field) {
    names.push_back(value(field));
    names.push_back(time(field));
    if (step(field) != commit_step) names.push_back(step(field));
  };
  for (const auto& f : vector_fields) add_field(f);
  for (const auto& f : scalar_fields) add_field(f);
  names.push_back(contact_frame_start);
  names.push_back(contact_frame_count);
  names.push_back(contact_recorded);
  names.push_back(commit_step);
  return names;
}

// Every dataset indexed by contact row.
inline std::vector<std::string> contact_series() {
  std::vector<std::string> names{contact_pairs, contact_bridge};
  for (const auto& v : contact_vectors) names.push_back(contact_vector(v));
  return names;
}

// Opens snapshots.h5 for reading, also while a run writes it or after a run was killed (h5::File
// falls back to SWMR read mode, which ignores the "open for writing" mark a killed writer leaves).
inline h5::Location open_snapshots(const std::filesystem::path& path) { return h5::File::open(path); }

// Frames whose commit step was written: all their data is complete. Trailing rows of the commit
// dataset that still hold the fill value -1 belong to an interrupted write.
inline std::size_t committed_frames(const h5::Location& file) {
  if (!file.exists(commit_step)) return 0;
  const auto steps = file.read<std::int64_t>(commit_step).data;
  std::size_t frames = steps.size();
  while (frames > 0 && steps[frames - 1] < 0) --frames;
  for (const auto& name : frame_series())
    if (file.exists(name)) frames = std::min<std::size_t>(frames, file.shape(name).at(0));
  return frames;
}

// Reading, shared by the coarse-graining reader and the writer's tests.

inline std::vector<Vec3> as_vectors(const h5::Array<double>& a) {
  std::vector<Vec3> out(a.data.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Vec3(a.data[3 * i], a.data[3 * i + 1], a.data[3 * i + 2]);
  return out;
}

inline void check_particles(const h5::Location& file, const std::string& name, std::size_t expected) {
  if (file.shape(name).at(1) != expected)
    file.fail("'" + name + "' has " + std::to_string(file.shape(name).at(1)) + " particles, '" + value("id") +
              "' " + std::to_string(expected));
}

inline FrameContacts read_contacts(const h5::Location& file, std::size_t frame) {
  FrameContacts c;
  if (!file.exists(contact_frame_start)) return c;
  const auto first = file.read_rows<std::int64_t>(contact_frame_start, frame, 1).data.at(0);
  const auto count = file.read_rows<std::int64_t>(contact_frame_count, frame, 1).data.at(0);
  if (first < 0 || count < 0) file.fail("contact index of frame " + std::to_string(frame) + " is negative");
  const auto rows = [&](const std::string& name) {
    return file.read_rows<double>(name, static_cast<hsize_t>(first), static_cast<hsize_t>(count));
  };
  const auto pairs =
      file.read_rows<std::int64_t>(contact_pairs, static_cast<hsize_t>(first), static_cast<hsize_t>(count));
  for (std::size_t k = 0; k + 1 < pairs.data.size(); k += 2)
    c.pairs.push_back({pairs.data[k], pairs.data[k + 1]});
  c.branch = as_vectors(rows(contact_vector("branch")));
  c.force_normal = as_vectors(rows(contact_vector("force_normal")));
  c.force_tangential = as_vectors(rows(contact_vector("force_tangential")));
  c.force_capillary = as_vectors(rows(contact_vector("force_capillary")));
  c.bridge =
      file.read_rows<std::uint8_t>(contact_bridge, static_cast<hsize_t>(first), static_cast<hsize_t>(count))
          .data;
  return c;
}

// Frame f (0-based) of the file, particles in id order, with its contacts.
inline Frame read_frame(const h5::Location& file, std::size_t f) {
  Frame frame;
  frame.time = file.read_rows<double>(time("position"), f, 1).data.at(0);
  frame.step = file.read_rows<std::int64_t>(commit_step, f, 1).data.at(0);
  frame.id = file.read_rows<std::int64_t>(value("id"), f, 1).data;
  const std::size_t n = frame.id.size();
  std::vector<Vec3>* vector_targets[] = {&frame.position, &frame.velocity, &frame.angular_velocity,
                                         &frame.force};
  for (std::size_t k = 0; k < vector_fields.size(); ++k) {
    const std::string name = value(vector_fields[k]);
    check_particles(file, name, n);
    *vector_targets[k] = as_vectors(file.read_rows<double>(name, f, 1));
  }
  check_particles(file, value("radius"), n);
  frame.radius = file.read_rows<double>(value("radius"), f, 1).data;
  if (file.exists(value("mass"))) {
    check_particles(file, value("mass"), n);
    frame.mass = file.read_rows<double>(value("mass"), f, 1).data;
  }
  frame.contacts = read_contacts(file, f);
  frame.contacts_recorded = file.exists(contact_frame_start) &&
                            (!file.exists(contact_recorded) ||
                             file.read_rows<std::uint8_t>(contact_recorded, f, 1).data.at(0) != 0);
  return frame;
}

}  // namespace grainbridge::snapshot_layout
