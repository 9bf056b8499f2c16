#pragma once
// Keeps two pipelines from writing into one output directory at once: a sweep, its report job
// (--gather) and a study hold DIR/.lock alone; the --only-case tasks of a sweep share it, each
// holding its own case's lock, so that a scheduler can run them side by side. The locks are
// flock(2) locks (common/file_lock.hpp), released when the process ends, however it ends; a `run`
// holds its own directory's DIR/.lock the same way.
#include <filesystem>
#include <optional>
#include <string>

#include "common/file_lock.hpp"

namespace grainbridge::pipeline {

class OutputLock {
 public:
  // Locks `out` (created if missing) for a whole pipeline, or with `only_case` for that case's
  // task; an InputError naming the directory and the lock file when another pipeline holds it.
  explicit OutputLock(const std::filesystem::path& out, const std::string& only_case = "");

 private:
  std::optional<FileLock> directory_, case_;
};

}  // namespace grainbridge::pipeline
