#pragma once
// Runs one pipeline step as a child process of this same program, so every step keeps its own
// validation, outputs and exit status. Output goes to a log file; nothing is run through a shell.
#include <filesystem>
#include <string>
#include <vector>

namespace grainbridge::pipeline {

struct StepResult {
  int exit_code = 0;           // the child's status, 128 + signal when killed
  std::string last_error;      // why it failed: the log's last line, above CLI11's "Run with --help" trailer
  double wall_time = 0.0;      // s
  double cpu_time = 0.0;       // s, user + system of the child and its threads
  long peak_memory_bytes = 0;  // the child's maximum resident set size
};

// A step run afresh starts its log anew, so the log describes the product it made; a step that
// continues from a checkpoint appends, so the log keeps the killed segments before it.
enum class LogMode { fresh, append };

// argv[0] is the executable. stdout and stderr go to `log`, headed by the command line.
StepResult run_step(const std::vector<std::string>& argv, const std::filesystem::path& log,
                    LogMode mode = LogMode::fresh);

// The program that runs the steps: $GRAINBRIDGE_PIPELINE_EXE if set, else /proc/self/exe.
std::filesystem::path pipeline_executable();

// The command line as one readable line (for README.txt and the logs).
std::string command_line(const std::vector<std::string>& argv);

}  // namespace grainbridge::pipeline
