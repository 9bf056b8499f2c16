#pragma once
// Deposits one frame on the grid: particles with the kernel phi, contacts with the kernel
// averaged along their branch (full branch between two selected particles, half branch to the
// contact point for walls and for partners outside the selection) and boundary forces at the
// contact points (docs/coarse-graining.md, "Fields"). Parallel over grid rows; every grid point sums its
// sources in frame order, so the result does not depend on the number of threads.
#include <cstdint>
#include <memory>

#include "coarse_grain/accumulation/sums.hpp"
#include "coarse_grain/coordinates/coordinates.hpp"
#include "coarse_grain/grid.hpp"
#include "coarse_grain/kernels/kernel.hpp"
#include "common/frame.hpp"

namespace grainbridge::coarse_grain {

class Deposition {
 public:
  Deposition(const Kernel& kernel, const Coordinates& coordinates, const Grid& grid, int threads);
  ~Deposition();
  Deposition(Deposition&&) noexcept;

  void add(const Frame& frame, Sums& sums);
  std::uint64_t line_integrals() const { return line_integrals_; }
  bool saw_contacts() const { return saw_contacts_; }
  bool saw_capillary() const { return saw_capillary_; }

 private:
  void add_particles(const Frame& frame, Sums& sums) const;
  void add_contacts(const Frame& frame, Sums& sums);

  Kernel kernel_;
  Coordinates coordinates_;
  Grid grid_;
  int threads_;
  std::uint64_t line_integrals_ = 0;
  bool saw_contacts_ = false;
  bool saw_capillary_ = false;
  // Per-frame source lists, kept from frame to frame so that large frames do not page-fault.
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
};

}  // namespace grainbridge::coarse_grain
