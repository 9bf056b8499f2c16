#pragma once
// The checks of every command's numeric options. A number must be finite and inside its option's
// interval, in the words scene and spec files get for their keys (Bounds, common/toml_input.hpp);
// a count must be a whole number in its range. CLI11's own PositiveNumber and Range let nan through
// (every comparison with nan is false) and print their limits with hundreds of digits. No option
// takes inf: where an option means "no limit", leaving it out says so.
#include <CLI/CLI.hpp>
#include <cstdint>

#include "common/thread_limit.hpp"
#include "common/toml_input.hpp"

namespace grainbridge::cli {

// A finite number within `bounds`: "--rpm: expected a number > 0, got nan".
CLI::Validator number_in(const Bounds& bounds);
inline CLI::Validator positive() { return number_in(Bounds::positive()); }
inline CLI::Validator non_negative() { return number_in(Bounds::non_negative()); }
inline CLI::Validator finite() { return number_in(Bounds::any()); }

// --contact-angle-deg of every command: [0, 90) degrees, as the scenes' contact_angle_deg.
CLI::Validator contact_angle_degrees();

// A whole number in [lo, hi]: "--cells: expected a whole number in [4, 1000000], got 2.5".
CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi);

// An input file an option names: what check_input_file accepts (common/input_path.hpp), its
// message naming what is there ("a symbolic link loop, not a regular file") rather than CLI11's
// "File does not exist" for a path that is there. `expected` says what the option reads.
CLI::Validator input_file(const std::string& expected);

// --threads of every command: a whole number in [1, max_threads] (common/thread_limit.hpp). 0 and
// negative counts are refused rather than read as "all cores": leaving the option out says that.
CLI::Validator thread_count();

}  // namespace grainbridge::cli
