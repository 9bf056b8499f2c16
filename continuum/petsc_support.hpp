#pragma once
// Small pieces both PETSc solvers of the drum layer use (only inside continuum/).
#include <petscsnes.h>

#include <string>

#include "common/error.hpp"

namespace grainbridge::continuum {

// A PETSc error code turned into RunError naming the step that failed.
inline void check_petsc(PetscErrorCode code, const char* what) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw RunError(std::string("PETSc failed in ") + what + ": " + (text ? text : "unknown error"));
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
