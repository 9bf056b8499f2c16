#include "common/input_path.hpp"

#include <system_error>

#include "common/error.hpp"

namespace grainbridge {

namespace fs = std::filesystem;

namespace {

std::string what_is_there(const fs::file_status& status, const std::error_code& error) {
  switch (status.type()) {
    case fs::file_type::not_found:
      return "no such file";
    case fs::file_type::directory:
      return "a directory, not a regular file";
    case fs::file_type::fifo:
      return "a named pipe, not a regular file";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device, not a regular file";
    case fs::file_type::socket:
      return "a socket, not a regular file";
    default:
      break;
  }
  if (error == std::errc::too_many_symbolic_link_levels) return "a symbolic link loop, not a regular file";
  if (error) return "cannot be read: " + error.message();
  return "not a regular file";
}

}  // namespace

void check_input_file(const fs::path& path, const std::string& expected) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (fs::is_regular_file(status)) return;
  throw InputError(path.string() + ": " + what_is_there(status, error) + " (" + expected + " was expected)");
}

void check_distinct_inputs(const std::vector<fs::path>& paths, const std::string& item) {
  for (std::size_t k = 1; k < paths.size(); ++k)
    for (std::size_t e = 0; e < k; ++e)
      if (fs::weakly_canonical(paths[k]) == fs::weakly_canonical(paths[e]))
        throw InputError(paths[k].string() + ": given twice (" + item + "s " + std::to_string(e + 1) +
                         " and " + std::to_string(k + 1) + "); expected each " + item + " once");
}

}  // namespace grainbridge
