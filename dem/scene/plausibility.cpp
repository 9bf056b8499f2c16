#include "dem/scene/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "dem/scene/scene.hpp"

namespace grainbridge::dem {

namespace {

struct Range {
  const char* table;  // dotted; an array of tables ("particles.list", "walls") checks every entry
  const char* key;
  double lo, hi;
  const char* unit;
  bool magnitude = false;  // a vector key: the range bounds its length
};

// A bullet's speed, the fastest a scene may give (velocities) or ask for (a Hooke spring's
// characteristic_velocity), m/s.
constexpr double max_speed = 1e3;
constexpr double min_diameter = 1e-6;  // m

// Wide enough for any granular material, liquid and drum in the field; narrow enough to catch
// a slip of units or exponent.
constexpr Range ranges[] = {
    {"material", "density", 100.0, 25000.0, "kg/m^3"},
    {"material", "youngs_modulus", 1e3, 1e12, "Pa"},
    {"walls_material", "density", 100.0, 25000.0, "kg/m^3"},
    {"walls_material", "youngs_modulus", 1e3, 1e12, "Pa"},
    {"particles", "diameter", min_diameter, 1.0, "m"},
    // EPSD's eta_r, a fraction of critical damping; an explicit step is unstable far beyond 1.
    {"material", "rolling_damping", 0.0, 1.0, "of the critical rolling damping"},
    {"walls_material", "rolling_damping", 0.0, 1.0, "of the critical rolling damping"},
    {"liquid", "surface_tension", 0.0, 2.0, "N/m"},
    {"liquid", "viscosity", 0.0, 100.0, "Pa s"},
    {"liquid", "volume_fraction", 0.0, 1.0, "liquid volume per grain volume"},
    {"drum", "radius", 1e-4, 100.0, "m"},
    {"drum", "depth", 1e-5, 100.0, "m"},
    // From creep (0.1 mm/s) to a bullet; 1e-300 m/s gave a Hooke spring of 0 N/m.
    {"contact", "characteristic_velocity", 1e-4, max_speed, "m/s"},
    // |g| up to 100 g, past the centrifuges granular drums have been spun in; 1e300 m/s^2
    // overflowed to a nan impact speed.
    {"gravity", "acceleration", 0.0, 1e3, "m/s^2 in magnitude", true},
    // Given speeds up to a bullet's; 1e300 m/s gave an infinite impact speed. A spin up to that
    // speed at the surface of the smallest grain.
    {"particles.list", "velocity", 0.0, max_speed, "m/s in magnitude", true},
    {"particles.list", "angular_velocity", 0.0, max_speed / (0.5 * min_diameter), "rad/s in magnitude", true},
    {"walls", "velocity", 0.0, max_speed, "m/s in magnitude", true},
};

// The tables at a dotted path, every entry of an array of tables on the way.
std::vector<TomlTable> tables_at(const TomlTable& root, std::string_view path) {
  std::vector<TomlTable> at{root};
  while (!path.empty()) {
    const auto dot = path.find('.');
    const std::string_view name = path.substr(0, dot);
    std::vector<TomlTable> next;
    for (const TomlTable& t : at) {
      if (t.is_array(name)) {
        const auto entries = t.array_of_tables(name);
        next.insert(next.end(), entries.begin(), entries.end());
      } else if (const auto sub = t.table(name)) {
        next.push_back(*sub);
      }
    }
    at = std::move(next);
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
  }
  return at;
}

// What follows where(key) in the warning for an implausible value that [checks] allows.
constexpr std::string_view allowed_marker = "': implausible, allowed by [checks]";

std::string range_text(double lo, double hi, const char* unit) {
  std::ostringstream s;
  s << "a plausible value in [" << lo << ", " << hi << "] " << unit;
  return s.str();
}

}  // namespace

std::vector<std::string> check_plausible(const TomlTable& root, const Scene& scene, bool allow_implausible) {
  std::vector<std::string> warnings;
  const auto refuse = [&](const TomlTable& t, const char* key, const std::string& expected, double got) {
    std::ostringstream what;
    what << expected << ", got " << got;
    if (!allow_implausible)
      t.fail(key, what.str() + " (set [checks] allow_implausible = true to run it anyway)");
    warnings.push_back(t.where(key) + std::string(allowed_marker.substr(1)) + ": expected " + what.str());
  };
  for (const Range& r : ranges)
    for (const TomlTable& t : tables_at(root, r.table)) {
      if (!t.has(r.key)) continue;
      // stableNorm: norm() overflows to inf beyond 1e154
      const double v = r.magnitude ? t.vector3(r.key, Vec3::Zero()).stableNorm() : t.number(r.key, 0.0);
      if (v < r.lo || v > r.hi) refuse(t, r.key, range_text(r.lo, r.hi, r.unit), v);
    }
  if (const auto particles = root.table("particles")) {
    const Range& diameter =
        *std::ranges::find_if(ranges, [](const Range& r) { return r.key == std::string_view("diameter"); });
    for (const TomlTable& p : particles->array_of_tables("list")) {
      const double radius = p.number("radius", 0.0);
      if (radius < 0.5 * diameter.lo || radius > 0.5 * diameter.hi)
        refuse(p, "radius", range_text(0.5 * diameter.lo, 0.5 * diameter.hi, "m"), radius);
    }
  }
  if (scene.drum && scene.gravity.norm() > 0.0) {
    const double omega = scene.drum_omega();
    // omega^2 R / g, the square of the Fr that check prints and C_E takes (common/scales.hpp).
    const double centripetal_ratio = omega * omega * scene.drum->walls.radius / scene.gravity.norm();
    const auto drum = root.table("drum");
    if (drum && drum->has("speed_rpm")) {
      std::ostringstream ratio;
      ratio << "omega^2 R / g = " << centripetal_ratio << " (Fr = " << std::sqrt(centripetal_ratio) << ")";
      if (centripetal_ratio > max_froude)
        refuse(*drum, "speed_rpm", "a speed with omega^2 R / g <= 10 (Fr = sqrt(omega^2 R / g) <= 3.16)",
               centripetal_ratio);
      else if (centripetal_ratio > 1.0)
        warnings.push_back(drum->where("speed_rpm") + ": " + ratio.str() + " > 1: the drum centrifuges");
    }
  }
  if (const auto liquid = root.table("liquid"); liquid && liquid->has("volume_fraction") && scene.liquid &&
                                                scene.liquid->properties.volume_fraction > 0.1)
    warnings.push_back(
        liquid->where("volume_fraction") +
        ": above 0.1 the liquid is no longer pendular; the bridge law assumes isolated bridges");
  return warnings;
}

std::optional<std::string> allowed_implausible_at(const std::vector<std::string>& warnings,
                                                  std::string_view key) {
  const auto brackets = key.find("[]");
  for (const std::string& w : warnings) {
    const auto end = w.find(allowed_marker);
    const auto at = end == std::string::npos ? end : w.rfind("key '", end);
    if (at == std::string::npos) continue;
    const std::string_view given = std::string_view(w).substr(at + 5, end - at - 5);
    const bool match = brackets == std::string_view::npos
                           ? given == key
                           : given.size() > key.size() && given.starts_with(key.substr(0, brackets + 1)) &&
                                 given.ends_with(key.substr(brackets + 1));
    if (match) return w.substr(0, end + 1);
  }
  return std::nullopt;
}

}  // namespace grainbridge::dem
