#pragma once
// Small pieces both PETSc solvers of the drum layer use (only inside continuum/).
#include <petscmat.h>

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

}  // namespace grainbridge::continuum
