#include "common/file_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "common/error.hpp"

namespace grainbridge {

std::optional<FileLock> FileLock::try_acquire(const std::filesystem::path& file, bool exclusive) {
  // Close-on-exec: a step or child started meanwhile must not hold the lock after its parent ended.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot open the lock file " + file.string() + ": " + std::strerror(errno));
  if (::flock(fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) == 0) return FileLock(fd);
  const int error = errno;
  ::close(fd);
  if (error == EWOULDBLOCK) return std::nullopt;
  throw RunError("cannot lock " + file.string() + ": " + std::strerror(error));
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);
}

FileLock lock_output_directory(const std::filesystem::path& out, bool exclusive, const std::string& holders,
                               const std::string& hint) {
  const std::filesystem::path file = out / ".lock";
  if (auto lock = FileLock::try_acquire(file, exclusive)) return std::move(*lock);
  throw InputError("option --out: " + out.string() + ": another grainbridge " + holders +
                   " is writing into it (it holds " + file.string() +
                   "); wait until it has ended, or give another --out" + hint);
}

}  // namespace grainbridge
