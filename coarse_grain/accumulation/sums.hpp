#pragma once
// The primitive sums of coarse-graining (docs/coarse-graining.md, "Fields"): kernel-weighted sums per grid
// point, before division by the averaged measure and by the number of frames. Only the sums that the
// requested fields need are allocated and filled.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace grainbridge::coarse_grain {

namespace need {
inline constexpr unsigned mass = 1u << 0;           // sum m phi
inline constexpr unsigned volume = 1u << 1;         // sum V phi
inline constexpr unsigned momentum = 1u << 2;       // sum m v phi
inline constexpr unsigned momentum_flux = 1u << 3;  // sum m v v phi
inline constexpr unsigned contact = 1u << 4;        // sum f (x) branch psi, particle and wall contacts
inline constexpr unsigned capillary = 1u << 5;      // the same for the capillary part of f
inline constexpr unsigned boundary = 1u << 6;       // sum f phi(r - contact point), by boundary
}  // namespace need

// Where a boundary force comes from: the drum mantle and its lifters, the front (z = 0) and back
// end plates, user planes, or particles outside the selected slab or strip.
enum class Boundary { mantle, front, back, planes, outside };
inline constexpr int boundary_count = 5;

// The particle sums count every frame deposited; the contact sums (contact, capillary, boundary)
// only the frames whose contacts were recorded, so each is averaged over its own frames.
struct Sums {
  unsigned needs = 0;
  std::size_t points = 0;
  std::vector<double> mass, volume, momentum, momentum_flux, contact, capillary;
  std::array<std::vector<double>, boundary_count> boundary;
  std::size_t frames = 0, contact_frames = 0;

  Sums() = default;
  Sums(unsigned needs, std::size_t points);
  void add(const Sums& other);
  // Sums over frames into means per frame: each group divided by its own frame count (a group with
  // no frames stays zero). The counts become 1, or 0 for a group with none.
  void to_mean();
  void clear();
  // The first sum holding inf or nan, as the inputs it is made of ("velocity", ...), and the grid
  // point; nothing when every sum is finite.
  std::optional<std::pair<std::string, std::size_t>> first_non_finite() const;
  double* boundary_at(Boundary b, std::size_t point) { return &boundary[static_cast<int>(b)][3 * point]; }
};

}  // namespace grainbridge::coarse_grain
