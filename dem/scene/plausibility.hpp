#pragma once
// Plausible ranges for the physical keys of a scene (docs/scenes.md, "[checks]"). A value outside
// its range is almost always a typo or a unit slip (2.46e33 kg/m^3, 1e308 N/m): parse_scene refuses
// it, naming file, line, key and range, unless [checks] allow_implausible = true. Values near an
// edge of validity (Fr > 1: the drum centrifuges) give warnings.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/toml_input.hpp"

namespace grainbridge::dem {

struct Scene;

// The plausible drum speeds: omega^2 R / g up to this, far into centrifuging. `numbers --rpm`
// takes the same limit.
inline constexpr double max_froude = 10.0;

// Checks the keys the file gives (defaults are plausible by construction). Returns the warnings;
// throws InputError for an implausible value unless `allow_implausible`, which turns it into a warning.
std::vector<std::string> check_plausible(const TomlTable& root, const Scene& scene, bool allow_implausible);

// Where check_plausible let an implausible value of `key` through with [checks] ("file:line: key
// 'gravity.acceleration'"), found among its `warnings`; a key in an array of tables is written with
// [] ("particles.list[].velocity") and matches any entry. nullopt when it did not.
std::optional<std::string> allowed_implausible_at(const std::vector<std::string>& warnings,
                                                  std::string_view key);

}  // namespace grainbridge::dem
