#pragma once
// Checks of the paths a command will write, before it does any work: a file already there where a
// directory must be, or a directory where the file must be, is bad input naming the option
// ("--out out/run: exists and is not a directory", exit 2), not a filesystem error at the end.
#include <filesystem>
#include <string>

namespace grainbridge {

// `dir` can be created as a directory, or is one: neither it nor any parent that exists is another
// kind of file. `what` names where the path came from ("--out"). Writes nothing.
void check_directory_path(const std::filesystem::path& dir, const std::string& what);

// `file` can be written: it is not a directory, and its parent can be a directory.
void check_file_path(const std::filesystem::path& file, const std::string& what);

}  // namespace grainbridge
