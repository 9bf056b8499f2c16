#pragma once
// Crash-safe output: a file is written under a temporary name in its own directory, flushed to
// disk and renamed over the target, so a reader (or a crash) only ever sees the old or the new
// complete file.
#include <filesystem>
#include <functional>
#include <string_view>

namespace grainbridge {

// Calls write(tmp) to produce the file at tmp, then fsyncs and renames it to `target`.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write);
void write_text_atomically(const std::filesystem::path& target, std::string_view text);
// fsync of a file or directory by path (no-op if it cannot be opened).
void sync_path(const std::filesystem::path& path);

}  // namespace grainbridge
