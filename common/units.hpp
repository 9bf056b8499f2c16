#pragma once
// Conversions to SI that more than one module needs.
#include <numbers>

namespace grainbridge {

inline constexpr double rpm_to_rad_per_s(double omega_rpm) { return omega_rpm * 2.0 * std::numbers::pi / 60.0; }

}  // namespace grainbridge
