#pragma once
// PETSc is initialised once per process, on first use, and finalised at exit. Options given here
// (command-line style, e.g. "-snes_monitor") go into PETSc's options database, so solver choices
// stay PETSc options. Errors are returned, not printed: callers turn them into RunError.
#include <string>
#include <vector>

namespace grainbridge::continuum {

void ensure_petsc(const std::vector<std::string>& options = {});

}  // namespace grainbridge::continuum
