#include "coarse_grain/readers/snapshot_reader.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/snapshot_layout.hpp"
#include "common/toml_input.hpp"

namespace grainbridge::coarse_grain {

namespace layout = snapshot_layout;

namespace {

std::string where(std::size_t f, const Frame& frame) {
  return "frame " + std::to_string(f) + " (t = " + format_number(frame.time) + " s)";
}

// A frame the DEM could not have written (a file edited or produced elsewhere, or a stored bit
// flipped) would coarse-grain into nan fields or, worse, plausible ones; it is refused naming the
// file, the frame, the particle or contact and the dataset.
void check_values(const h5::Location& file, std::size_t f, const Frame& frame) {
  const auto particle = [&](std::size_t i) { return "particle id " + std::to_string(frame.id.at(i)); };
  const auto contact = [](std::size_t i) { return "contact " + std::to_string(i) + " of the frame"; };
  const auto check_vectors = [&](const std::vector<Vec3>& values, const std::string& name, const auto& row) {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!values[i].allFinite())
        file.fail(where(f, frame) + ", " + row(i) + ": '" + name +
                  "' is not finite; expected finite numbers");
  };
  const auto check_positive = [&](const std::vector<double>& values, const std::string& name) {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!(values[i] > 0 && std::isfinite(values[i])))
        file.fail(where(f, frame) + ", " + particle(i) + ": '" + name + "' is " + format_number(values[i]) +
                  "; expected a finite positive number");
  };
  const std::vector<Vec3>* vectors[] = {&frame.position, &frame.velocity, &frame.angular_velocity,
                                        &frame.force};
  for (std::size_t k = 0; k < layout::vector_fields.size(); ++k)
    check_vectors(*vectors[k], layout::value(layout::vector_fields[k]), particle);
  check_positive(frame.radius, layout::value("radius"));
  check_positive(frame.mass, layout::value("mass"));
  const auto& c = frame.contacts;
  const std::vector<Vec3>* contact_vectors[] = {&c.branch, &c.force_normal, &c.force_tangential,
                                                &c.force_capillary};
  for (std::size_t k = 0; k < layout::contact_vectors.size(); ++k)
    check_vectors(*contact_vectors[k], layout::contact_vector(layout::contact_vectors[k]), contact);
}

// A contact naming a particle the frame does not hold had been refused only while coarse-graining,
// without the file or the frame. The second id of a wall contact names the wall.
void check_contact_ids(const h5::Location& file, std::size_t f, const Frame& frame) {
  std::vector<std::int64_t> sorted;
  if (!std::is_sorted(frame.id.begin(), frame.id.end())) {
    sorted = frame.id;
    std::sort(sorted.begin(), sorted.end());
  }
  const auto& ids = sorted.empty() ? frame.id : sorted;
  const auto& pairs = frame.contacts.pairs;
  for (std::size_t k = 0; k < pairs.size(); ++k)
    for (int side = 0; side < 2; ++side) {
      const std::int64_t id = pairs[k][side];
      if ((side == 1 && wall_id::is_wall(id)) || std::binary_search(ids.begin(), ids.end(), id)) continue;
      file.fail(where(f, frame) + ", contact " + std::to_string(k) + " of the frame: names particle id " +
                std::to_string(id) + ", which is not in the frame");
    }
}

}  // namespace

std::size_t for_each_snapshot_frame(const std::filesystem::path& path, const ReadOptions& options,
                                    const std::function<void(const Frame&)>& visit) {
  const h5::Location file = layout::open_snapshots(path);
  if (!file.exists(layout::commit_step)) {
    if (file.exists(layout::h5md)) return 0;  // created, no frame written yet
    file.fail("not a grainbridge snapshot file (no '" + layout::commit_step + "')");
  }
  const std::size_t frames = layout::committed_frames(file);
  if (frames == 0) return 0;
  const auto times = file.read_rows<double>(layout::time("position"), 0, frames).data;
  for (std::size_t f = 0; f < frames; ++f)
    if (times[f] >= options.time_from && times[f] <= options.time_to) {
      const Frame frame = layout::read_frame(file, f);
      check_values(file, f, frame);
      check_contact_ids(file, f, frame);
      visit(frame);
    }
  return frames;
}

}  // namespace grainbridge::coarse_grain
