#pragma once
// Pair-local contact dumps (`dump local` of `compute pair/gran/local` in LIGGGHTS or
// `compute pair/local` in LAMMPS), attached to the particle frame of the same TIMESTEP.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "coarse_grain/readers/dump_block.hpp"
#include "common/frame.hpp"

namespace grainbridge::coarse_grain {

// The column names of a LIGGGHTS 3.8 `compute pair/gran/local` or `wall/gran/local` dumped with
// `dump local`, whose header calls them c_ID[1] ... c_ID[n]. `spec` is the compute's style,
// optionally with the keywords given to it: "pair/gran/local", "wall/gran/local:id,force,delta".
// LIGGGHTS writes the values in its own order whatever the keyword order: pos, vel, id, force,
// force_normal, force_tangential, torque, history, contactArea, delta, heatFlux; without keywords
// pos, vel, id, force, torque, history and contactArea. The history's length depends on the
// contact model and is what the other keywords leave of `columns`. Pairs: x1.. (pos), vx1..
// (vel), id1 id2 periodic, fx.., fnx.., ftx.., tqx.., history1.., contact_area, delta,
// heat_flux. Walls: cpx cpy cpz (the contact point) then x1.. for pos, the wall's then the
// particle's velocity, mesh_id triangle_id id1 for id, the rest as for pairs.
// InputError naming `source` for an unknown style or keyword, or a column count that does not fit.
std::vector<std::string> contact_column_names(const std::string& spec, std::size_t columns,
                                              const std::string& source);

// The contact dumps of a run read alongside its particle frames. Every file's block of a frame's
// TIMESTEP is attached: a pair dump and a wall dump of one step add up, and a dump split in time
// over several files gives each step from the file that holds it.
class PairDumpCursor {
 public:
  // `column_specs`: none (the dumps' own names), one for every file, or one per file.
  explicit PairDumpCursor(const std::vector<std::filesystem::path>& paths,
                          const std::vector<std::string>& column_specs = {});
  ~PairDumpCursor();
  // Fills frame.contacts from the entries with frame.step; the files are read forward once, so
  // frames must come in increasing step. InputError if no contact dump holds that step.
  void attach(Frame& frame);

 private:
  struct Source {
    std::filesystem::path path;
    std::string column_spec;
    std::unique_ptr<TextLines> lines;
    DumpBlock block;
    bool have_block = false;
  };
  std::vector<Source> sources_;
};

}  // namespace grainbridge::coarse_grain
