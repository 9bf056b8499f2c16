#include "coupling/pipeline/child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <mutex>

#include "common/error.hpp"

extern char** environ;

namespace grainbridge::pipeline {

namespace fs = std::filesystem;

std::filesystem::path pipeline_executable() {
  if (const char* exe = std::getenv("GRAINBRIDGE_PIPELINE_EXE"); exe && *exe) return exe;
  return fs::read_symlink("/proc/self/exe");
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) {
    const bool plain = !a.empty() && a.find_first_of(" \t'\"$\\") == std::string::npos;
    line += (line.empty() ? "" : " ") + (plain ? a : "'" + a + "'");
  }
  return line;
}

namespace {

// CLI11 ends an option error with "Run with --help for more information.", below the message.
bool cli_trailer(const std::string& line) {
  return line.starts_with("Run with ") && line.ends_with(" for more information.");
}

std::string message_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos && !cli_trailer(line)) last = line;
  return last;
}

// The steps running now (0: a free slot), for the signal handler below: a pipeline stopped by
// SIGTERM, SIGINT or SIGHUP (kill, a scheduler's time limit, a closed terminal) stops its steps
// too. Without this a DEM step went on running alone, writing into the case that a resumed
// pipeline was then running again.
std::array<std::atomic<pid_t>, 256> running_steps{};
constexpr std::array<int, 3> stopping_signals{SIGTERM, SIGINT, SIGHUP};

extern "C" void stop_steps_and_exit(int signal) {
  for (auto& step : running_steps)
    if (const pid_t pid = step.load(); pid > 0) ::kill(pid, signal);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void stop_steps_with_the_pipeline() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int signal : stopping_signals) {
      struct sigaction old {};
      ::sigaction(signal, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // nohup: the steps ignore it as well
      struct sigaction action {};
      action.sa_handler = stop_steps_and_exit;
      sigemptyset(&action.sa_mask);
      ::sigaction(signal, &action, nullptr);
    }
  });
}

// The slot a started step holds until it has ended (none when all are taken: it is not stopped).
std::atomic<pid_t>* hold_slot(pid_t pid) {
  for (auto& step : running_steps) {
    pid_t free = 0;
    if (step.compare_exchange_strong(free, pid)) return &step;
  }
  return nullptr;
}

int wait_for(pid_t pid, StepResult& result) {
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) return 127;
  }
  result.peak_memory_bytes = usage.ru_maxrss * 1024L;  // Linux reports kilobytes
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  result.cpu_time = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

}  // namespace

StepResult run_step(const std::vector<std::string>& argv, const fs::path& log, LogMode mode) {
  {
    std::ofstream header(log, mode == LogMode::append ? std::ios::app : std::ios::trunc);
    header << "$ " << command_line(argv) << "\n";
  }
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot open log file " + log.string());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  stop_steps_with_the_pipeline();
  pid_t pid = 0;
  const auto start = std::chrono::steady_clock::now();
  const int spawned = posix_spawn(&pid, argv.front().c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fd);
  StepResult result;
  auto* slot = spawned == 0 ? hold_slot(pid) : nullptr;
  result.exit_code = spawned == 0 ? wait_for(pid, result) : 127;
  if (slot) slot->store(0);
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (spawned != 0)
    result.last_error = "cannot start " + argv.front();
  else if (result.exit_code != 0)
    result.last_error = message_line(log);
  return result;
}

}  // namespace grainbridge::pipeline
