#include "coarse_grain/readers/dump_block.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace grainbridge::coarse_grain {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

double parse_number(TextLines& lines, std::string_view word, const std::string& what) {
  double v = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size())
    lines.fail(what + ": expected a number, found '" + std::string(word) + "'");
  return v;
}

std::string expect_line(TextLines& lines, const std::string& after) {
  std::string line;
  if (!lines.next(line)) lines.fail("the file ends after '" + after + "' (truncated dump?)");
  return line;
}

std::int64_t parse_count(TextLines& lines, const std::string& item) {
  const std::string line = expect_line(lines, item);
  const auto words = split_words(line);
  if (words.size() == 1) {
    std::int64_t n = 0;
    const char* begin = words[0].data();
    const char* end = begin + words[0].size();
    const auto [stop, ec] = std::from_chars(begin, end, n);
    if (ec == std::errc() && stop == end && n >= 0) return n;
    if (ec == std::errc::result_out_of_range)
      lines.fail(item + ": expected one non-negative integer, found '" + std::string(words[0]) +
                 "', which is too large");
  }
  // Also "1e3" and the like; the bounds come before the cast, which is undefined outside int64.
  const double v = words.size() == 1 ? parse_number(lines, words[0], item) : -1;
  if (!(v >= 0 && v <= 0x1p53 && v == std::floor(v)))
    lines.fail(item + ": expected one non-negative integer");
  return static_cast<std::int64_t>(v);
}

// `item` is the ITEM: BOX BOUNDS line, whose last words may be the boundary flags (pp, ff, fs, mm
// ...; triclinic boxes put "xy xz yz" before them).
void read_box(TextLines& lines, const std::string& item, DumpBlock& block) {
  block.has_box = true;
  block.box_line = lines.line_number();
  std::vector<std::string_view> flags;
  for (auto w : split_words(std::string_view(item).substr(16))) {
    if (w == "xy") block.triclinic = true;
    if (w.size() == 2 && std::string_view("pfsm").find(w[0]) != std::string_view::npos) flags.push_back(w);
  }
  double* tilt[] = {&block.xy, &block.xz, &block.yz};
  for (int d = 0; d < 3; ++d) block.periodic[d] = flags.size() != 3 || flags[d][0] == 'p';
  for (int d = 0; d < 3; ++d) {
    const std::string line = expect_line(lines, "ITEM: BOX BOUNDS");
    const auto words = split_words(line);
    if (words.size() < (block.triclinic ? 3u : 2u))
      lines.fail(block.triclinic ? "ITEM: BOX BOUNDS xy xz yz: expected 'lo hi tilt' on each of three lines"
                                 : "ITEM: BOX BOUNDS: expected 'lo hi' on each of three lines");
    block.box_lo[d] = parse_number(lines, words[0], "box lower bound");
    block.box_hi[d] = parse_number(lines, words[1], "box upper bound");
    if (block.triclinic) {
      *tilt[d] = parse_number(lines, words[2], "box tilt factor");
      if (!std::isfinite(*tilt[d])) lines.fail("ITEM: BOX BOUNDS xy xz yz: expected a finite tilt factor");
    }
    if (!std::isfinite(block.box_lo[d]) || !std::isfinite(block.box_hi[d]) ||
        block.box_lo[d] > block.box_hi[d])
      lines.fail("ITEM: BOX BOUNDS: expected finite bounds 'lo hi' with lo <= hi, found '" +
                 line.substr(0, 60) + "'");
  }
}

// The rows are stored as they are read, not reserved from the count in the header: a count the
// file does not hold (99999999999) must end in the error below, not in a failed allocation.
void read_rows(TextLines& lines, DumpBlock& block) {
  const std::size_t n = block.columns.size();
  block.values.clear();
  block.values.reserve(std::min<std::size_t>(block.rows, 1 << 16) * n);
  std::string line;
  const auto too_few = [&](std::size_t r) {
    return "the block has " + std::to_string(r) + " of the " + std::to_string(block.rows) +
           " rows that 'ITEM: NUMBER OF' on line " + std::to_string(block.count_line) + " announces";
  };
  for (std::size_t r = 0; r < block.rows; ++r) {
    if (!lines.next(line)) lines.fail("the file ends: " + too_few(r) + " (truncated dump?)");
    if (r == 0) block.first_row_line = lines.line_number();
    if (line.starts_with("ITEM:")) lines.fail("found '" + line.substr(0, 40) + "': " + too_few(r));
    const auto words = split_words(line);
    if (words.size() != n)
      lines.fail("expected " + std::to_string(n) + " columns as the header names, found " +
                 std::to_string(words.size()));
    for (std::size_t c = 0; c < n; ++c)
      block.values.push_back(parse_number(lines, words[c], "column '" + block.columns[c] + "'"));
  }
}

}  // namespace

bool read_dump_block(TextLines& lines, const std::string& rows_item, DumpBlock& block) {
  std::string line;
  block = DumpBlock{};
  while (true) {
    if (!lines.next(line)) return false;
    if (line == "ITEM: TIME") {  // LAMMPS `dump_modify time yes`
      const std::string value = expect_line(lines, line);
      const auto words = split_words(value);
      if (words.size() != 1) lines.fail("ITEM: TIME: expected one number");
      block.time = parse_number(lines, words[0], "ITEM: TIME");
    } else if (line == "ITEM: UNITS") {
      expect_line(lines, line);
    } else if (!split_words(line).empty()) {
      break;
    }
  }
  if (!line.starts_with("ITEM: TIMESTEP"))
    lines.fail("expected 'ITEM: TIMESTEP', found '" + line.substr(0, 40) + "'");
  block.step = parse_count(lines, "ITEM: TIMESTEP");
  bool have_count = false;
  while (true) {
    line = expect_line(lines, "ITEM: TIMESTEP");
    if (line.starts_with("ITEM: NUMBER OF")) {
      block.count_line = lines.line_number() + 1;
      block.rows = static_cast<std::size_t>(parse_count(lines, line));
      have_count = true;
    } else if (line.starts_with("ITEM: BOX BOUNDS")) {
      read_box(lines, line, block);
    } else if (line.starts_with("ITEM: " + rows_item)) {
      break;
    } else {
      lines.fail("expected 'ITEM: NUMBER OF ...', 'ITEM: BOX BOUNDS' or 'ITEM: " + rows_item +
                 " ...', found '" + line.substr(0, 40) + "'");
    }
  }
  if (!have_count) lines.fail("'ITEM: " + rows_item + "' before 'ITEM: NUMBER OF ...'");
  block.header_line = lines.line_number();
  const auto words = split_words(std::string_view(line).substr(6 + rows_item.size()));
  for (auto w : words) block.columns.emplace_back(w);
  if (block.columns.empty()) lines.fail("'ITEM: " + rows_item + "' names no columns");
  // Columns are looked up by name, case-insensitively: of two with one name only the first would
  // be read, whichever of them the dump meant.
  for (std::size_t c = 1; c < block.columns.size(); ++c)
    for (std::size_t e = 0; e < c; ++e)
      if (lower(block.columns[e]) == lower(block.columns[c]))
        lines.fail("'ITEM: " + rows_item + "' names the column '" + block.columns[c] + "' twice (columns " +
                   std::to_string(e + 1) + " and " + std::to_string(c + 1) + ")");
  read_rows(lines, block);
  return true;
}

void require_finite(const DumpBlock& block, const TextLines& lines, const std::vector<std::size_t>& columns) {
  for (std::size_t r = 0; r < block.rows; ++r)
    for (std::size_t c : columns) {
      const double v = block.at(r, c);
      if (!std::isfinite(v))
        lines.fail_at(block.first_row_line + r, "column '" + block.columns[c] +
                                                    "': expected a finite number, found " +
                                                    (std::isnan(v) ? "nan"
                                                     : v > 0       ? "inf"
                                                                   : "-inf"));
    }
}

std::array<double, 3> from_scaled(const DumpBlock& b, const std::array<double, 3>& s) {
  double xlo = b.box_lo[0], xhi = b.box_hi[0], ylo = b.box_lo[1], yhi = b.box_hi[1];
  if (b.triclinic) {
    xlo -= std::min({0.0, b.xy, b.xz, b.xy + b.xz});
    xhi -= std::max({0.0, b.xy, b.xz, b.xy + b.xz});
    ylo -= std::min(0.0, b.yz);
    yhi -= std::max(0.0, b.yz);
  }
  const double zlo = b.box_lo[2], lz = b.box_hi[2] - zlo;
  return {xlo + s[0] * (xhi - xlo) + s[1] * b.xy + s[2] * b.xz, ylo + s[1] * (yhi - ylo) + s[2] * b.yz,
          zlo + s[2] * lz};
}

std::int64_t integer_at(const DumpBlock& block, const TextLines& lines, std::size_t row, std::size_t column) {
  const double v = block.at(row, column);
  const std::string name = "column '" + block.columns[column] + "': ";
  if (v != std::floor(v)) lines.fail_at(block.first_row_line + row, name + "not an integer");
  if (std::abs(v) > 0x1p53)
    lines.fail_at(block.first_row_line + row, name + "expected an integer of magnitude at most 2^53");
  return static_cast<std::int64_t>(v);
}

std::optional<std::size_t> find_column(const DumpBlock& block, const std::vector<std::string>& names) {
  for (const auto& name : names)
    for (std::size_t c = 0; c < block.columns.size(); ++c)
      if (lower(block.columns[c]) == name) return c;
  return std::nullopt;
}

}  // namespace grainbridge::coarse_grain
