#include "dem/neighbour/neighbour_list.hpp"

#include <omp.h>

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
  while ((std::floor(extent.x() / bin) + 1) * (std::floor(extent.y() / bin) + 1) *
             (std::floor(extent.z() / bin) + 1) >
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
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>((positions[i][a] - origin_[a]) / bin), 0,
                                      dims_[a] - 1);
    cell_of_[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particles_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_particles_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighbourList::build(const ParticleStore& p, const std::vector<Vec3>& positions,
                          const NeighbourSettings& s) {
  const std::size_t n = p.size();
  const double r_max = p.max_radius();
  const double cutoff_max = 2.0 * r_max + s.reach + s.skin;
  // Cells as wide as the longest cut-off: the 27 cells around a particle hold all its partners (the
  // list does not depend on the cell size, only the work does).
  bin_particles(positions, s.bin_size > 0.0 ? s.bin_size : std::max(cutoff_max, 1e-12));
  const std::int64_t span = static_cast<std::int64_t>(std::ceil(cutoff_max / bin_));

  // Row i's partners (j > i within the cut-off) written to `out` from `size` on, in cell order;
  // returns the new end. Every candidate is written and only a partner moves the end: whether a
  // candidate is one is a coin toss that a branch would mispredict (half of them have j < i, most
  // of the rest lie beyond the cut-off). `out` only grows, so that no candidate slot is zeroed first.
  auto append_partners = [&](std::size_t i, std::vector<std::uint32_t>& out, std::size_t size) {
    const std::int64_t c = cell_of_[i];
    const std::int64_t cx = c % dims_[0], cy = (c / dims_[0]) % dims_[1], cz = c / (dims_[0] * dims_[1]);
    const Vec3 xi = positions[i];
    const double r_i = p.radius[i];
    const bool ghost_i = p.is_ghost(i);
    for (std::int64_t z = std::max<std::int64_t>(cz - span, 0); z <= std::min(cz + span, dims_[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - span, 0); y <= std::min(cy + span, dims_[1] - 1);
           ++y) {
        // The cells of one row are consecutive: one run of cell_particles_.
        const std::int64_t row = (z * dims_[1] + y) * dims_[0];
        const std::uint32_t first = cell_start_[row + std::max<std::int64_t>(cx - span, 0)];
        const std::uint32_t last = cell_start_[row + std::min(cx + span, dims_[0] - 1) + 1];
        if (out.size() < size + (last - first)) out.resize(2 * (size + (last - first)));
        for (std::uint32_t q = first; q < last; ++q) {
          const std::uint32_t j = cell_particles_[q];
          const double cut = r_i + p.radius[j] + s.reach + s.skin;
          const bool partner = (j > i) & !(ghost_i & p.is_ghost(j)) &  // a ghost pair is its owners' work
                               ((xi - positions[j]).squaredNorm() < cut * cut);
          out[size] = j;
          size += partner;
        }
      }
    return size;
  };

  const auto owned = static_cast<std::int64_t>(p.owned);
  std::vector<std::size_t> new_offset(n + 1, 0);
  const bool carry = offset_.size() == n + 1;
#pragma omp parallel if (owned > parallel_threshold)
  {
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    const std::int64_t lo = owned * thread / threads, hi = owned * (thread + 1) / threads;
    std::vector<std::uint32_t> mine;  // this thread's partners, for its block of particles: [0, found)
    std::size_t found = 0;
    for (std::int64_t i = lo; i < hi; ++i) {
      const std::size_t before = found;
      found = append_partners(static_cast<std::size_t>(i), mine, found);
      std::sort(mine.begin() + static_cast<std::ptrdiff_t>(before),
                mine.begin() + static_cast<std::ptrdiff_t>(found));
      new_offset[static_cast<std::size_t>(i) + 1] = found - before;
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) new_offset[i + 1] += new_offset[i];
      partner_.swap(spare_partner_);
      springs_.swap(spare_springs_);
      bridges_.swap(spare_bridges_);
      partner_.resize(new_offset[n]);
      owner_.resize(new_offset[n]);
      springs_.resize(new_offset[n]);
      bridges_.resize(new_offset[n]);
    }
    // Old entries of i and new ones are both sorted by partner index, and indices are stable
    // between builds (a renumbering renumbers the old list too): the partner index identifies the pair.
    std::size_t k = new_offset[static_cast<std::size_t>(lo)];
    std::size_t m = 0;
    for (std::int64_t i = lo; i < hi; ++i) {
      const std::size_t end = new_offset[static_cast<std::size_t>(i) + 1];
      std::size_t q = carry ? offset_[static_cast<std::size_t>(i)] : 0;
      const std::size_t q_end = carry ? offset_[static_cast<std::size_t>(i) + 1] : 0;
      for (; k < end; ++k, ++m) {
        const std::uint32_t j = mine[m];
        partner_[k] = j;
        owner_[k] = static_cast<std::uint32_t>(i);
        while (q < q_end && (!holds_state(spare_springs_[q].tangential, spare_springs_[q].rolling,
                                          spare_bridges_[q].bridged) ||
                             spare_partner_[q] < j))
          ++q;
        const bool kept = q < q_end && spare_partner_[q] == j;
        springs_[k] = kept ? spare_springs_[q] : PairSprings{};
        bridges_[k] = kept ? spare_bridges_[q] : BridgeState{};
      }
    }
  }
  offset_ = std::move(new_offset);
  build_reverse(n);
  build_position_ = positions;
  skin_ = s.skin;
  ++builds_;
}

void NeighbourList::renumber(const std::vector<std::uint32_t>& new_index) {
  std::vector<HeldPair> kept;
  for (std::size_t i = 0; i + 1 < offset_.size(); ++i)
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k)
      if (history(k).holds_state()) kept.push_back({new_index[i], new_index[partner_[k]], history(k)});
  std::vector<Vec3> moved(build_position_.size());
  for (std::size_t i = 0; i < build_position_.size(); ++i) moved[new_index[i]] = build_position_[i];
  hold(new_index.size(), std::move(kept));
  build_position_ = std::move(moved);
}

void NeighbourList::hold(std::size_t n, std::vector<HeldPair> pairs) {
  for (HeldPair& e : pairs)
    if (e.owner > e.partner) {
      std::swap(e.owner, e.partner);
      e.history.tangential = -e.history.tangential;
      e.history.rolling = -e.history.rolling;
    }
  std::sort(pairs.begin(), pairs.end(), [](const HeldPair& a, const HeldPair& b) {
    return a.owner != b.owner ? a.owner < b.owner : a.partner < b.partner;
  });
  offset_.assign(n + 1, 0);
  partner_.clear(), owner_.clear(), springs_.clear(), bridges_.clear();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (k > 0 && pairs[k].owner == pairs[k - 1].owner && pairs[k].partner == pairs[k - 1].partner)
      continue;  // the same pair from two sources (two domains) holds the same history
    ++offset_[pairs[k].owner + 1];
    partner_.push_back(pairs[k].partner), owner_.push_back(pairs[k].owner);
    const PairHistory& h = pairs[k].history;
    springs_.push_back(h), bridges_.push_back(h);  // its two parts
  }
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
  build_position_.resize(n);
  build_reverse(n);
}

void NeighbourList::build_reverse(std::size_t n) {
  reverse_offset_.assign(n + 1, 0);
  for (std::uint32_t j : partner_) ++reverse_offset_[j + 1];
  for (std::size_t j = 0; j < n; ++j) reverse_offset_[j + 1] += reverse_offset_[j];
  reverse_entry_.resize(partner_.size());
  std::vector<std::size_t> fill(reverse_offset_.begin(), reverse_offset_.end() - 1);
  for (std::size_t k = 0; k < partner_.size(); ++k) reverse_entry_[fill[partner_[k]]++] = k;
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
