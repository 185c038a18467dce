#include "engine/solver_factory.hpp"

#include <stdexcept>

#include "solver/cholmod_solver.hpp"

namespace stribeck {

std::unique_ptr<LinearSolver> make_solver(const SolverSection& s) {
  if (s.backend == SolverBackend::petsc) throw std::runtime_error("solver.backend = \"petsc\" is not built yet (issue 4)");
  CholmodOptions o;
  o.ordering = s.ordering == Ordering::metis ? CholmodOptions::Ordering::metis : CholmodOptions::Ordering::amd;
  o.supernodal = s.supernodal;
  return std::make_unique<CholmodSolver>(o);
}

}  // namespace stribeck
