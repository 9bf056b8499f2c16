#pragma once
// Small pieces both PETSc solvers of the drum layer use (only inside continuum/).
#include <petscsnes.h>

#include <cctype>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace grainbridge::continuum {

// A PETSc error code turned into RunError naming the step that failed.
inline void check_petsc(PetscErrorCode code, const char* what) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw RunError(std::string("PETSc failed in ") + what + ": " + (text ? text : "unknown error"));
}

// A PETSc error raised while the solver read its options (SNESSetFromOptions and the like): one
// of the given options has a value PETSc refuses, such as an unknown type or a number it cannot
// read. InputError naming the option whose value PETSc's message quotes (all of them when it
// quotes none); other errors return, for check_petsc.
inline void check_petsc_options(PetscErrorCode code, const std::vector<std::string>& options) {
  if (code != PETSC_ERR_ARG_UNKNOWN_TYPE && code != PETSC_ERR_ARG_OUTOFRANGE && code != PETSC_ERR_ARG_WRONG &&
      code != PETSC_ERR_ARG_INCOMP && code != PETSC_ERR_USER_INPUT)
    return;
  const char* text = nullptr;
  char* specific = nullptr;
  PetscErrorMessage(code, &text, &specific);
  const std::string message = specific && *specific ? specific : (text ? text : "refused");
  const auto quotes = [&](const std::string& value) {
    for (std::size_t at = message.find(value); at != std::string::npos; at = message.find(value, at + 1)) {
      const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
      const std::size_t end = at + value.size();
      if ((at == 0 || !word(message[at - 1])) && (end == message.size() || !word(message[end]))) return true;
    }
    return false;
  };
  std::string named, all;
  int matches = 0;
  for (std::size_t i = 0; i < options.size(); ++i) {
    const bool is_name = options[i].size() > 1 && options[i][0] == '-' &&
                         !std::isdigit(static_cast<unsigned char>(options[i][1])) && options[i][1] != '.';
    all += (all.empty() ? "" : " ") + options[i];
    if (!is_name || i + 1 >= options.size()) continue;
    const std::string& value = options[i + 1];
    if (value.empty() || (value[0] == '-' && !std::isdigit(static_cast<unsigned char>(value[1]))) ||
        !quotes(value))
      continue;
    named = options[i] + " " + value;
    ++matches;
  }
  throw InputError(matches == 1 ? "PETSc option " + named + ": PETSc refused the value: " + message
                                : "PETSc options '" + all + "': PETSc refused a value: " + message);
}

// A residual that cannot be evaluated (non-finite): the SNES kept as the DM's application
// context is told so, and it shortens the step instead of failing.
inline PetscErrorCode FlagDomainError(DM da) {
  PetscFunctionBeginUser;
  SNES snes = nullptr;
  PetscCall(DMGetApplicationContext(da, &snes));
  if (snes) PetscCall(SNESSetFunctionDomainError(snes));
  PetscFunctionReturn(0);
}

// Final assembly of a preconditioning matrix P and, when it is another matrix, the Jacobian J.
inline PetscErrorCode assemble_jacobian(Mat J, Mat P) {
  PetscFunctionBeginUser;
  PetscCall(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
  if (J != P) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(0);
}

// The Newton set-up both solvers start from (PETSc options may still override it): backtracking
// line search and a direct LU solve of each linear step (the 1D systems are small and banded).
inline PetscErrorCode use_backtracking_newton_with_lu(SNES snes) {
  PetscFunctionBeginUser;
  SNESLineSearch linesearch = nullptr;
  PetscCall(SNESGetLineSearch(snes, &linesearch));
  PetscCall(SNESLineSearchSetType(linesearch, SNESLINESEARCHBT));
  KSP ksp = nullptr;
  PC pc = nullptr;
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscFunctionReturn(0);
}

}  // namespace grainbridge::continuum
