#pragma once
// Line-by-line reading of a text file that may be gzip-compressed (zlib reads plain files too),
// keeping the line number for error messages.
#include <zlib.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace grainbridge::coarse_grain {

class TextLines {
 public:
  explicit TextLines(const std::filesystem::path& path);
  ~TextLines();
  TextLines(const TextLines&) = delete;
  TextLines& operator=(const TextLines&) = delete;

  bool next(std::string& line);  // false at the end of the file
  std::size_t line_number() const { return line_; }
  const std::string& file() const { return file_; }
  // "file:line: what", at the current line or at an earlier one
  [[noreturn]] void fail(const std::string& what) const;
  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const;

 private:
  gzFile gz_ = nullptr;
  std::string file_;
  std::size_t line_ = 0;
  std::vector<char> buffer_;
};

std::vector<std::string_view> split_words(std::string_view line);

}  // namespace grainbridge::coarse_grain
