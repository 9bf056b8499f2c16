#pragma once
// PETSc is initialised once per process, on first use, and finalised at exit. Options given here
// (command-line style, e.g. "-snes_monitor") go into PETSc's options database, so solver choices
// stay PETSc options. Errors are returned, not printed: callers turn them into RunError.
#include <string>
#include <vector>

namespace grainbridge::continuum {

void ensure_petsc(const std::vector<std::string>& options = {});

// The options in PETSc's database that nothing has read so far ("-snes_monitr", "-snes_max_it 20"
// with its value): misspelt, or not read by the solvers that ran. Empty before PETSc starts.
std::vector<std::string> unused_petsc_options();

}  // namespace grainbridge::continuum
