#include "continuum/petsc_session.hpp"

#include <petscsys.h>

#include <cstdlib>
#include <mutex>

#include "common/error.hpp"

namespace grainbridge::continuum {
namespace {

void finalize_petsc() {
  PetscBool finalized = PETSC_FALSE;
  if (PetscFinalized(&finalized) == 0 && !finalized) (void)PetscFinalize();
}

std::string quoted_options(const std::vector<std::string>& options) {
  std::string text;
  for (const auto& option : options) text += (text.empty() ? "" : " ") + option;
  return text;
}

}  // namespace

void ensure_petsc(const std::vector<std::string>& options) {
  static std::once_flag once;
  std::call_once(once, [] {
    if (PetscInitializeNoArguments() != 0) throw RunError("PETSc could not be initialised");
    (void)PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
    std::atexit(finalize_petsc);
  });
  if (options.empty()) return;
  if (PetscOptionsInsertString(nullptr, quoted_options(options).c_str()) != 0)
    throw InputError("PETSc options '" + quoted_options(options) + "': could not be parsed");
}

}  // namespace grainbridge::continuum
