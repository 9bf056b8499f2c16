#pragma once
// Checks of the paths a command will write, before it does any work: a file already there where a
// directory must be, or a directory where the file must be, is bad input naming the option
// ("--out out/run: exists and is not a directory", exit 2), not a filesystem error at the end.
#include <filesystem>
#include <string>
#include <vector>

namespace grainbridge {

// `dir` can be created as a directory, or is one: neither it nor any parent that exists is another
// kind of file. `what` names where the path came from ("--out"). Writes nothing.
void check_directory_path(const std::filesystem::path& dir, const std::string& what);

// `file` can be written: it is not a directory, and its parent can be a directory.
void check_file_path(const std::filesystem::path& file, const std::string& what);

// `dir` and its missing parents created, and a file can be made in it: a directory that cannot be
// created or written is bad input naming `what` and the path as given, before any work (it had been
// a filesystem error, or named a temporary file, once the work was done).
void prepare_directory(const std::filesystem::path& dir, const std::string& what);

// As prepare_directory, making nothing: a probe made and removed in the nearest part of `dir` that
// exists, for a command that must write nothing before its other checks (a run's scene).
void check_directory_can_be_made(const std::filesystem::path& dir, const std::string& what);

// check_file_path, then `file`'s directory as prepare_directory.
void prepare_file_path(const std::filesystem::path& file, const std::string& what);

// A path the command reads, or another it writes, with how the message names it ("the input").
struct NamedPath {
  std::filesystem::path path;
  std::string name;
};
// `file` is none of `others` (after links and "..", or a hard link to one): writing it would
// destroy an input the command reads, or the other output. `what` names where it came from.
void check_writes_apart(const std::filesystem::path& file, const std::string& what,
                        const std::vector<NamedPath>& others);

}  // namespace grainbridge
