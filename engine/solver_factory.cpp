#include "engine/solver_factory.hpp"

#include <stdexcept>

#include "solver/cholmod_solver.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_solver.hpp"
#endif

namespace stribeck {

std::unique_ptr<LinearSolver> make_solver(const SolverSection& s) {
  if (s.backend == SolverBackend::petsc) {
#ifdef STRIBECK_HAVE_PETSC
    PetscSolverOptions o;
    o.ksp = s.ksp;
    o.pc = s.pc;
    o.rtol = s.rtol;
    o.reuse_preconditioner = s.reuse_preconditioner;
    o.petsc_options = s.petsc_options;
    return std::make_unique<PetscSolver>(o);
#else
    throw std::runtime_error("solver.backend = \"petsc\": this Stribeck was built without PETSc (STRIBECK_PETSC=OFF)");
#endif
  }
  CholmodOptions o;
  o.ordering = s.ordering == Ordering::metis ? CholmodOptions::Ordering::metis : CholmodOptions::Ordering::amd;
  o.supernodal = s.supernodal;
  o.reuse_iterations = s.reuse_factor_iterations;
  o.reuse_rtol = s.reuse_factor_rtol;
  return std::make_unique<CholmodSolver>(o);
}

}  // namespace stribeck
