// Feature tests that touch the solve run on every solver backend from one test body: the body starts with
// `const SolverBackend backend = STRIBECK_BACKEND();` and puts `use_backend(scene, backend)` on its scenes, and
// Catch runs it once per backend. Such a test carries the [petsc] tag, so CTest runs it in the PETSc group with
// the environment MPI needs (CMakeLists.txt).
#pragma once

#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "core/scene.hpp"
#if defined(STRIBECK_HAVE_PETSC)
#include "solver/petsc_session.hpp"
#endif

#if defined(STRIBECK_HAVE_PETSC)
#define STRIBECK_BACKEND() GENERATE(stribeck::SolverBackend::cholmod, stribeck::SolverBackend::petsc)
#else
#define STRIBECK_BACKEND() GENERATE(stribeck::SolverBackend::cholmod)
#endif

namespace stribeck::testing {

#if defined(STRIBECK_HAVE_PETSC)
// PETSc (MPI) can start only once per process and only the PETSc tests need it: started by the first of
// them, finalised when the run ends (the listener in tests/test_petsc_solver.cpp), so that a test binary
// running other tests never touches MPI.
inline std::unique_ptr<PetscSession>& petsc_session() {
  static std::unique_ptr<PetscSession> session;
  return session;
}
inline void ensure_petsc() {
  // No PETSc signal handlers: Catch2 reports crashes itself.
  if (!petsc_session()) petsc_session() = std::make_unique<PetscSession>(nullptr, nullptr, false);
}
#endif

// PETSc with its default CG + ICC, converged far below what any of these tests measure, so that the test's
// tolerance is the feature's, not the iterative solve's.
inline void use_backend(Scene& scene, SolverBackend backend) {
  scene.solver.backend = backend;
  if (backend == SolverBackend::petsc) {
#if defined(STRIBECK_HAVE_PETSC)
    ensure_petsc();
#endif
    scene.solver.rtol = 1e-13;
    scene.solver.residual_limit = 1e-8;
  }
}

inline std::string backend_name(SolverBackend backend) {
  return backend == SolverBackend::petsc ? "PETSc" : "CHOLMOD";
}

}  // namespace stribeck::testing
