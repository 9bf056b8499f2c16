#include "coupling/pipeline/output_lock.hpp"

#include "common/error.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;

OutputLock::OutputLock(const fs::path& out, const std::string& only_case) {
  fs::create_directories(out);
  const bool task = !only_case.empty();
  directory_ =
      lock_output_directory(out, !task, task ? "run, sweep or study" : "run, sweep, study or case task",
                            task ? "" : " (the --only-case tasks of one sweep run side by side)");
  if (!task) return;
  const fs::path case_lock = out / "cases" / only_case / ".lock";
  fs::create_directories(case_lock.parent_path());
  case_ = FileLock::try_acquire(case_lock, true);
  if (!case_)
    throw InputError("option --only-case: " + only_case + ": another task of this case is running in " +
                     out.string() + " (it holds " + case_lock.string() + ")");
}

}  // namespace grainbridge::pipeline
