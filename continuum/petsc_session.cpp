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

std::vector<std::string> unused_petsc_options() {
  PetscBool initialized = PETSC_FALSE;
  if (PetscInitialized(&initialized) != 0 || !initialized) return {};
  PetscInt count = 0;
  char **names = nullptr, **values = nullptr;
  if (PetscOptionsLeftGet(nullptr, &count, &names, &values) != 0) return {};
  std::vector<std::string> out;
  for (PetscInt i = 0; i < count; ++i)  // names are kept without their leading dash
    out.push_back("-" + std::string(names[i]) + (values[i] ? " " + std::string(values[i]) : ""));
  (void)PetscOptionsLeftRestore(nullptr, &count, &names, &values);
  return out;
}

}  // namespace grainbridge::continuum
