#include "coarse_grain/readers/snapshot_reader.hpp"

#include "common/error.hpp"
#include "common/snapshot_layout.hpp"

namespace grainbridge::coarse_grain {

namespace layout = snapshot_layout;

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
    if (times[f] >= options.time_from && times[f] <= options.time_to) visit(layout::read_frame(file, f));
  return frames;
}

}  // namespace grainbridge::coarse_grain
