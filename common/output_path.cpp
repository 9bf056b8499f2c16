#include "common/output_path.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace grainbridge {

namespace fs = std::filesystem;

namespace {

// Throws unless the nearest of `dir` and its parents that exists is a directory; the message starts
// with `what` and `path`, the path as given.
void check_nearest_is_directory(const fs::path& dir, const std::string& what, const fs::path& path) {
  std::error_code ec;
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    const auto status = fs::status(p, ec);
    if (fs::exists(status)) {
      if (fs::is_directory(status)) return;
      throw InputError(what + " " + path.string() + ": " + (p == path ? "" : p.string() + " ") +
                       "exists and is not a directory");
    }
    if (p == p.parent_path()) return;
  }
}

}  // namespace

void check_directory_path(const fs::path& dir, const std::string& what) {
  check_nearest_is_directory(dir, what, dir);
}

void check_file_path(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw InputError(what + " " + file.string() + ": is a directory, expected a file to write");
  if (file.has_parent_path()) check_nearest_is_directory(file.parent_path(), what, file);
}

namespace {

// As prepare_directory, for `dir` that holds or is `path`, the path as given.
void make_writable_directory(const fs::path& dir, const std::string& what, const fs::path& path) {
  const std::string where = what + " " + path.string() + ": ";
  const std::string which = dir == path ? "" : " " + dir.string();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(where + "cannot create the directory" + which + ": " + ec.message());
  const fs::path probe = dir / (".grainbridge-probe." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) throw InputError(where + "cannot write in the directory" + which + ": " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void prepare_directory(const fs::path& dir, const std::string& what) {
  check_directory_path(dir, what);
  make_writable_directory(dir, what, dir);
}

void check_directory_can_be_made(const fs::path& dir, const std::string& what) {
  check_directory_path(dir, what);
  fs::path existing = dir;
  std::error_code ec;
  while (!existing.empty() && !fs::exists(existing, ec)) existing = existing.parent_path();
  const fs::path probe =
      (existing.empty() ? fs::path(".") : existing) / (".grainbridge-probe." + std::to_string(::getpid()));
  if (::mkdir(probe.c_str(), 0700) != 0)
    throw InputError(what + " " + dir.string() + ": cannot create the directory: " + std::strerror(errno));
  ::rmdir(probe.c_str());
}

void prepare_file_path(const fs::path& file, const std::string& what) {
  check_file_path(file, what);
  make_writable_directory(file.has_parent_path() ? file.parent_path() : fs::path("."), what, file);
}

namespace {

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec) && !ec;
}

}  // namespace

void check_writes_apart(const fs::path& file, const std::string& what, const std::vector<NamedPath>& others) {
  for (const auto& other : others)
    if (same_file(file, other.path))
      throw InputError(what + " " + file.string() + ": the same file as " + other.name + " " +
                       other.path.string() + ", which writing it would destroy; expected a path of its own");
}

}  // namespace grainbridge
