#pragma once
// The default overlap guard, derived from the scene's own physics (docs/scenes.md, "[guard]").
// A soft grain landing from the height of the drum, or squeezed by a strong bridge, overlaps its
// neighbour by a Hertz overlap that is physics, not instability; the guard allows twice what the
// scene can produce that way, and never less than the former fixed 5 % of the radius. An
// unstable step grows overlaps without bound, so it is still caught.
#include <optional>
#include <string>

namespace grainbridge::dem {

struct Scene;

struct OverlapEstimate {
  double impact_speed = 0.0;  // m/s: a fall over the drum's diameter (or the particles' extent) plus the wall
                              // speed, or twice the fastest given particle
  double impact_ratio =
      0.0;  // delta / r of a Hertz impact at that speed, the smallest grain on a wall or a grain
  double bridge_ratio =
      0.0;  // delta / r of two grains held in contact by one bridge's pull F0 = 2 pi gamma r cos(theta_C)
  double limit = 0.0;  // max(floor, factor x (impact + bridge)), at most cap

  static constexpr double floor = 0.05, factor = 2.0, cap = 0.5;

  double expected() const { return impact_ratio + bridge_ratio; }  // the scene's own overlap, / r
  bool capped() const { return factor * expected() > cap; }        // the limit is held at the cap
};

OverlapEstimate expected_overlap(const Scene& scene);

// When the scene's guard is the derived limit held at the cap, the cause of the overlaps it
// stops on: the grains are too soft for the small-strain contact law at the scene's impact speed
// (or under the bridges' pull), and what to do. nullopt for a limit given in [guard] (or set by
// hand), or one below the cap.
std::optional<std::string> capped_overlap_guard(const Scene& scene);

// One line for `check`: the limit and where it came from.
std::string describe_overlap_guard(const Scene& scene, bool derived);

}  // namespace grainbridge::dem
