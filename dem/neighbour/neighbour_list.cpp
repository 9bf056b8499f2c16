#include "dem/neighbour/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace grainbridge::dem {

namespace {
// Keeps the cell grid bounded when particles spread out (an unbounded domain follows them).
constexpr double max_cells_per_particle = 8.0;
}  // namespace

void NeighbourList::bin_particles(const std::vector<Vec3>& positions, double bin) {
  const std::size_t n = positions.size();
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (n > 0) {
    lo = hi = positions[0];
    for (const Vec3& x : positions) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  }
  const Vec3 extent = hi - lo;
  const double cells_wanted = max_cells_per_particle * static_cast<double>(n) + 64.0;
  while ((std::floor(extent.x() / bin) + 1) * (std::floor(extent.y() / bin) + 1) * (std::floor(extent.z() / bin) + 1) >
         cells_wanted)
    bin *= 1.5;
  bin_ = bin;
  origin_ = lo;
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<std::int64_t>(std::floor(extent[a] / bin)) + 1;
  const std::size_t cells = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  cell_start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>((positions[i][a] - origin_[a]) / bin), 0, dims_[a] - 1);
    cell_of_[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particles_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_particles_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighbourList::build(const ParticleStore& p, const std::vector<Vec3>& positions, const NeighbourSettings& s) {
  const std::size_t n = p.size();
  const double r_max = p.max_radius();
  const double cutoff_max = 2.0 * r_max + s.reach + s.skin;
  bin_particles(positions, s.bin_size > 0.0 ? s.bin_size : std::max(0.5 * cutoff_max, 1e-12));
  const std::int64_t span = static_cast<std::int64_t>(std::ceil(cutoff_max / bin_));

  auto for_each_candidate = [&](std::size_t i, auto&& take) {
    const std::int64_t c = cell_of_[i];
    const std::int64_t cx = c % dims_[0], cy = (c / dims_[0]) % dims_[1], cz = c / (dims_[0] * dims_[1]);
    for (std::int64_t z = std::max<std::int64_t>(cz - span, 0); z <= std::min(cz + span, dims_[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - span, 0); y <= std::min(cy + span, dims_[1] - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(cx - span, 0); x <= std::min(cx + span, dims_[0] - 1); ++x) {
          const std::int64_t cell = (z * dims_[1] + y) * dims_[0] + x;
          for (std::uint32_t q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) {
            const std::uint32_t j = cell_particles_[q];
            if (j <= i) continue;
            const double cut = p.radius[i] + p.radius[j] + s.reach + s.skin;
            if ((positions[i] - positions[j]).squaredNorm() < cut * cut) take(j);
          }
        }
  };

  std::vector<std::size_t> count(n + 1, 0);
  const auto owned = static_cast<std::int64_t>(p.owned);
#pragma omp parallel for schedule(static) if (owned > parallel_threshold)
  for (std::int64_t i = 0; i < owned; ++i) {
    std::size_t c = 0;
    for_each_candidate(static_cast<std::size_t>(i), [&](std::uint32_t) { ++c; });
    count[i + 1] = c;
  }
  std::vector<std::size_t> new_offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) new_offset[i + 1] = new_offset[i] + count[i + 1];

  std::vector<std::size_t> old_offset = std::move(offset_);
  std::vector<std::uint32_t> old_partner = std::move(partner_);
  std::vector<PairHistory> old_history = std::move(history_);
  offset_ = std::move(new_offset);
  partner_.assign(offset_[n], 0);
  owner_.assign(offset_[n], 0);
  history_.assign(offset_[n], PairHistory{});
#pragma omp parallel for schedule(static) if (owned > parallel_threshold)
  for (std::int64_t i = 0; i < owned; ++i) {
    std::size_t k = offset_[i];
    for_each_candidate(static_cast<std::size_t>(i), [&](std::uint32_t j) {
      owner_[k] = static_cast<std::uint32_t>(i);
      partner_[k++] = j;
    });
    std::sort(partner_.begin() + static_cast<std::ptrdiff_t>(offset_[i]), partner_.begin() + static_cast<std::ptrdiff_t>(k));
  }
  if (old_offset.size() == n + 1) carry_history(p, old_offset, old_partner, old_history);
  build_reverse(n);
  build_position_ = positions;
  skin_ = s.skin;
  ++builds_;
}

// Old and new entries of i are both sorted by partner index; indices are stable between builds,
// and the partner's id identifies the pair.
void NeighbourList::carry_history(const ParticleStore& p, const std::vector<std::size_t>& old_offset,
                                  const std::vector<std::uint32_t>& old_partner,
                                  const std::vector<PairHistory>& old_history) {
  const auto owned = static_cast<std::int64_t>(p.owned);
#pragma omp parallel for schedule(static) if (owned > parallel_threshold)
  for (std::int64_t i = 0; i < owned; ++i) {
    std::size_t k = offset_[i];
    for (std::size_t q = old_offset[i]; q < old_offset[i + 1]; ++q) {
      if (!old_history[q].holds_state()) continue;
      const std::int64_t partner_id = p.id[old_partner[q]];
      while (k < offset_[i + 1] && p.id[partner_[k]] < partner_id) ++k;
      if (k < offset_[i + 1] && p.id[partner_[k]] == partner_id) history_[k] = old_history[q];
    }
  }
}

void NeighbourList::build_reverse(std::size_t n) {
  reverse_offset_.assign(n + 1, 0);
  for (std::uint32_t j : partner_) ++reverse_offset_[j + 1];
  for (std::size_t j = 0; j < n; ++j) reverse_offset_[j + 1] += reverse_offset_[j];
  reverse_entry_.resize(partner_.size());
  std::vector<std::size_t> fill(reverse_offset_.begin(), reverse_offset_.end() - 1);
  for (std::size_t k = 0; k < partner_.size(); ++k) reverse_entry_[fill[partner_[k]]++] = k;
}

bool NeighbourList::needs_rebuild(const ParticleStore& p) const {
  if (!built_for(p)) return true;
  const auto owned = static_cast<std::int64_t>(p.owned);
  int moved = 0;
#pragma omp parallel for schedule(static) if (owned > parallel_threshold) reduction(max : moved)
  for (std::int64_t i = 0; i < owned; ++i)
    if (moved_too_far(static_cast<std::size_t>(i), p.position[i])) moved = 1;
  return moved != 0;
}

std::size_t NeighbourList::find(std::size_t i, std::size_t j) const {
  if (i > j) std::swap(i, j);
  if (i + 1 >= offset_.size()) return npos;
  const auto first = partner_.begin() + static_cast<std::ptrdiff_t>(offset_[i]);
  const auto last = partner_.begin() + static_cast<std::ptrdiff_t>(offset_[i + 1]);
  const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(j));
  return (it != last && *it == j) ? static_cast<std::size_t>(it - partner_.begin()) : npos;
}

}  // namespace grainbridge::dem
