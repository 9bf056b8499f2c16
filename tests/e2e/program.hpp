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

// `mpirun -np RANKS grainbridge ARGS` (as root, and with more ranks than cores where asked for);
// `timeout` ends a hang, which then fails the test with status 124.
inline int mpirun(int ranks, const std::string& args, const std::filesystem::path& log) {
  const std::string command = "timeout 300 mpirun --allow-run-as-root --oversubscribe -np " +
                              std::to_string(ranks) + " '" + std::string(GRAINBRIDGE_BINARY) + "' " + args +
                              " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace program
