#include "coarse_grain/readers/text_lines.hpp"

#include "common/error.hpp"

namespace grainbridge::coarse_grain {

TextLines::TextLines(const std::filesystem::path& path) : file_(path.string()), buffer_(1 << 16) {
  gz_ = gzopen(path.c_str(), "rb");
  if (!gz_) throw InputError(file_ + ": cannot open the file");
}

TextLines::~TextLines() {
  if (gz_) gzclose(gz_);
}

bool TextLines::next(std::string& line) {
  line.clear();
  while (gzgets(gz_, buffer_.data(), static_cast<int>(buffer_.size()))) {
    line += buffer_.data();
    if (!line.empty() && line.back() == '\n') break;
  }
  if (line.empty()) {
    int err = Z_OK;
    const char* message = gzerror(gz_, &err);
    if (err != Z_OK && err != Z_STREAM_END) fail(std::string("read error: ") + message + " (truncated .gz?)");
    return false;
  }
  ++line_;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return true;
}

void TextLines::fail(const std::string& what) const { fail_at(line_, what); }

void TextLines::fail_at(std::size_t line, const std::string& what) const {
  throw InputError(file_ + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

}  // namespace grainbridge::coarse_grain
