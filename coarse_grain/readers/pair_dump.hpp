#pragma once
// Pair-local contact dumps (`dump local` of `compute pair/gran/local` in LIGGGHTS or
// `compute pair/local` in LAMMPS), attached to the particle frame of the same TIMESTEP.
#include <filesystem>
#include <memory>
#include <vector>

#include "coarse_grain/readers/dump_block.hpp"
#include "common/frame.hpp"

namespace grainbridge::coarse_grain {

class PairDumpCursor {
 public:
  explicit PairDumpCursor(std::vector<std::filesystem::path> paths);
  ~PairDumpCursor();
  // Fills frame.contacts from the entries with frame.step; the files are read forward once, so
  // frames must come in increasing step. InputError if the contact dumps lack that step.
  void attach(Frame& frame);

 private:
  bool advance();  // reads the next block of any remaining file into block_
  std::vector<std::filesystem::path> paths_;
  std::size_t next_file_ = 0;
  std::unique_ptr<TextLines> lines_;
  DumpBlock block_;
  bool have_block_ = false;
};

}  // namespace grainbridge::coarse_grain
