#pragma once
// An advisory lock (flock(2)) on a file, held while the object lives and released however the
// process ends: what keeps two processes from writing into one output directory at once.
#include <filesystem>
#include <optional>
#include <string>

namespace grainbridge {

class FileLock {
 public:
  // The lock on `file` (created if missing; the directory must exist): exclusive, or shared with
  // other shared holders. nullopt when another process holds it in the way; RunError when the file
  // cannot be opened or locked at all.
  static std::optional<FileLock> try_acquire(const std::filesystem::path& file, bool exclusive);
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// The lock of a process writing into the output directory `out` (which must exist), on
// `out`/.lock: exclusive, or shared with the other shared holders (a sweep's case tasks). An
// InputError naming `out` when `holders` ("run, sweep or study") hold it in the way; `hint` ends
// the message.
FileLock lock_output_directory(const std::filesystem::path& out, bool exclusive, const std::string& holders,
                               const std::string& hint = "");

}  // namespace grainbridge
