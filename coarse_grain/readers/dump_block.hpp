#pragma once
// One timestep of a LAMMPS/LIGGGHTS text dump: `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS` (or
// ENTRIES), optional `ITEM: BOX BOUNDS`, then `ITEM: ATOMS col...` (or ENTRIES) and the rows.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coarse_grain/readers/text_lines.hpp"

namespace grainbridge::coarse_grain {

struct DumpBlock {
  std::int64_t step = 0;
  std::optional<double> time;        // s, from `ITEM: TIME` when the dump has it
  std::vector<std::string> columns;  // as named in the header
  std::size_t header_line = 0;       // line of the ITEM: ATOMS / ENTRIES header
  std::size_t count_line = 0;        // line of the row count under ITEM: NUMBER OF ...
  std::size_t first_row_line = 0;
  std::size_t rows = 0;
  std::vector<double> values;  // rows x columns, row-major
  bool has_box = false;        // ITEM: BOX BOUNDS was given; else box_lo/hi are the unit cube
  std::array<double, 3> box_lo{0, 0, 0}, box_hi{1, 1, 1};
  std::array<bool, 3> periodic{true, true, true};  // by the boundary flags (pp); true without flags
  std::size_t box_line = 0;                        // line of ITEM: BOX BOUNDS
  // A triclinic box ("ITEM: BOX BOUNDS xy xz yz ..."): box_lo/hi are then its bounding box, as
  // LAMMPS writes them, and these its tilt factors (m).
  bool triclinic = false;
  double xy = 0, xz = 0, yz = 0;
  double at(std::size_t row, std::size_t column) const { return values[row * columns.size() + column]; }
};

// A position given in fractions of the box (xs ys zs) in m. A triclinic box's edge vectors are
// a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz) from its lower corner, which LAMMPS' bounding
// box hides: xlo = xlo_bound - min(0, xy, xz, xy + xz), xhi = xhi_bound - max(0, xy, xz, xy + xz),
// ylo = ylo_bound - min(0, yz), yhi = yhi_bound - max(0, yz) (LAMMPS manual, "Triclinic boxes").
std::array<double, 3> from_scaled(const DumpBlock& block, const std::array<double, 3>& s);

// Reads the next block, false at the end of the file. `rows_item` is "ATOMS" or "ENTRIES".
bool read_dump_block(TextLines& lines, const std::string& rows_item, DumpBlock& block);

// InputError naming the file, the row's line and the column for a value of `columns` that is not
// finite: the parser reads nan and inf as numbers, and one of them in a column that is used would
// spread through the fields (or, in a position, drop the particle from every grid cell).
void require_finite(const DumpBlock& block, const TextLines& lines, const std::vector<std::size_t>& columns);

// The value of row `row`, column `column` as an id: InputError naming the file, line and column
// unless it is a whole number of magnitude at most 2^53 (beyond it the conversion is inexact).
std::int64_t integer_at(const DumpBlock& block, const TextLines& lines, std::size_t row, std::size_t column);

// Index of the first of `names` among the block's columns (case-insensitive), if any.
std::optional<std::size_t> find_column(const DumpBlock& block, const std::vector<std::string>& names);

}  // namespace grainbridge::coarse_grain
