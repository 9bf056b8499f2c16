#pragma once
// The check of a file a command reads, before it opens it. A directory read as empty, a device that
// never ends (/dev/zero) or a pipe is no input file; each, a missing path and a symbolic link loop
// is bad input naming the path and what is there ("d: a directory, not a regular file"), not a
// filesystem error (exit 1) nor a "no such file" for a path that is there.
#include <filesystem>
#include <string>
#include <vector>

namespace grainbridge {

// Throws InputError unless `path` is a regular file after its links are followed. `expected` names
// what the command reads there ("a TOML file").
void check_input_file(const std::filesystem::path& path, const std::string& expected);

// Throws InputError when two of `paths` name one file (after links and "..": a run or a fields
// file given twice would count twice in every fit). `item` names what each path is ("run").
void check_distinct_inputs(const std::vector<std::filesystem::path>& paths, const std::string& item);

}  // namespace grainbridge
