#include "common/frame.hpp"

#include <algorithm>
#include <numeric>

#include "common/reorder.hpp"

namespace grainbridge {

Frame in_id_order(Frame f) {
  if (std::is_sorted(f.id.begin(), f.id.end())) return f;
  std::vector<std::size_t> order(f.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f.id[a] < f.id[b]; });
  const auto reorder = [&](auto& values) { reorder_rows(values, order); };
  reorder(f.id), reorder(f.position), reorder(f.velocity), reorder(f.angular_velocity), reorder(f.force);
  reorder(f.radius), reorder(f.mass);
  return f;
}

}  // namespace grainbridge
