#pragma once
// Running the real grainbridge program from a test, and reading what it wrote.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace program {

// `grainbridge ARGS` with its output in `log`; the exit status, -1 if it did not exit.
inline int run(const std::string& args, const std::filesystem::path& log) {
  const int status = std::system(
      ("'" + std::string(GRAINBRIDGE_BINARY) + "' " + args + " > '" + log.string() + "' 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace program
