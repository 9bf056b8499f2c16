#pragma once
// Keeps two pipelines from writing into one output directory at once: a sweep, its report job
// (--gather) and a study hold DIR/.lock alone; the --only-case tasks of a sweep share it, each
// holding its own case's lock, so that a scheduler can run them side by side. The locks are
// flock(2) locks, released when the process ends, however it ends.
#include <filesystem>
#include <string>

namespace grainbridge::pipeline {

class OutputLock {
 public:
  // Locks `out` (created if missing) for a whole pipeline, or with `only_case` for that case's
  // task; an InputError naming the directory and the lock file when another pipeline holds it.
  explicit OutputLock(const std::filesystem::path& out, const std::string& only_case = "");
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int directory_fd_ = -1, case_fd_ = -1;
};

}  // namespace grainbridge::pipeline
