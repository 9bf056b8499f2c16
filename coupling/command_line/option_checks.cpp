#include "coupling/command_line/option_checks.hpp"

#include <string>

#include "common/error.hpp"
#include "common/input_path.hpp"
#include "common/scales.hpp"

namespace grainbridge::cli {

namespace {

std::string whole_range(std::int64_t lo, std::int64_t hi) {
  return "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

CLI::Validator whole_number_check(std::int64_t lo, std::int64_t hi, const std::string& expected) {
  return CLI::Validator(
      [lo, hi, expected](std::string& input) {
        std::int64_t value = 0;
        if (CLI::detail::lexical_cast(input, value) && value >= lo && value <= hi) return std::string();
        return "expected " + expected + ", got " + input;
      },
      expected);
}

}  // namespace

CLI::Validator number_in(const Bounds& bounds) {
  const std::string expected = bounds.describe();
  return CLI::Validator(
      [bounds, expected](std::string& input) {
        double value = 0.0;
        // Bounds::contains refuses nan and inf whatever the interval.
        if (CLI::detail::lexical_cast(input, value) && bounds.contains(value)) return std::string();
        return "expected " + expected + ", got " + input;
      },
      expected);
}

CLI::Validator contact_angle_degrees() { return number_in(contact_angle_deg_bounds); }

CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi) {
  return whole_number_check(lo, hi, whole_range(lo, hi));
}

CLI::Validator input_file(const std::string& expected) {
  return CLI::Validator(
      [expected](std::string& input) {
        try {
          check_input_file(input, expected);
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "FILE");
}

CLI::Validator thread_count() {
  return whole_number_check(1, max_threads, "a thread count, " + whole_range(1, max_threads));
}

}  // namespace grainbridge::cli
