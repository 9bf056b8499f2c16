#include "coupling/pipeline/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace grainbridge::pipeline {

namespace fs = std::filesystem;

namespace {

// The lock file's descriptor, locked; -1 when another process holds it in the way.
int lock_file(const fs::path& file, bool exclusive) {
  // Close-on-exec: a step started meanwhile must not hold the lock after the pipeline has ended.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot open the lock file " + file.string() + ": " + std::strerror(errno));
  if (::flock(fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) == 0) return fd;
  const int error = errno;
  ::close(fd);
  if (error == EWOULDBLOCK) return -1;
  throw RunError("cannot lock " + file.string() + ": " + std::strerror(error));
}

}  // namespace

OutputLock::OutputLock(const fs::path& out, const std::string& only_case) {
  fs::create_directories(out);
  const bool task = !only_case.empty();
  directory_fd_ = lock_file(out / ".lock", !task);
  if (directory_fd_ < 0)
    throw InputError("option --out: " + out.string() + ": another grainbridge " +
                     (task ? std::string("sweep or study") : "sweep, study or case task") +
                     " is writing into it (it holds " + (out / ".lock").string() +
                     "); wait until it has ended, or give another --out" +
                     (task ? "" : " (the --only-case tasks of one sweep run side by side)"));
  if (!task) return;
  const fs::path case_lock = out / "cases" / only_case / ".lock";
  fs::create_directories(case_lock.parent_path());
  case_fd_ = lock_file(case_lock, true);
  if (case_fd_ < 0) {
    ::close(directory_fd_);
    throw InputError("option --only-case: " + only_case + ": another task of this case is running in " +
                     out.string() + " (it holds " + case_lock.string() + ")");
  }
}

OutputLock::~OutputLock() {
  for (const int fd : {case_fd_, directory_fd_})
    if (fd >= 0) ::close(fd);
}

}  // namespace grainbridge::pipeline
