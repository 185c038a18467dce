#include "engine/solver_factory.hpp"

#include <cmath>
#include <stdexcept>

#include "solver/cholmod_solver.hpp"
#include "solver/fallback_solver.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_session.hpp"
#include "solver/petsc_solver.hpp"
#endif

namespace stribeck {

namespace {
std::unique_ptr<LinearSolver> make_cholmod(const SolverSection& s) {
  CholmodOptions o;
  o.ordering = s.ordering == Ordering::metis ? CholmodOptions::Ordering::metis : CholmodOptions::Ordering::amd;
  o.supernodal = s.supernodal;
  o.reuse_iterations = s.reuse_factor_iterations;
  o.reuse_rtol = s.reuse_factor_rtol;
  return std::make_unique<CholmodSolver>(o);
}

#ifdef STRIBECK_HAVE_PETSC
std::unique_ptr<LinearSolver> make_petsc(const SolverSection& s) {
  PetscSolverOptions o;
  o.ksp = s.ksp;
  o.pc = s.pc;
  o.rtol = s.rtol;
  o.reuse_preconditioner = s.reuse_preconditioner;
  o.petsc_options = s.petsc_options;
  return std::make_unique<PetscSolver>(o);
}
#endif
}  // namespace

double break_even_iterations(long particles) {
  // CG + pbjacobi to rtol 1e-8 on the block format cost 0.0281 ms per iteration at N = 313 and 0.197 ms at
  // N = 2002, a supernodal factorization and solve 8.53 and 313 ms (docs/performance.md §3): level at 304 and
  // 1592 iterations, N^0.89 between them.
  return 304.0 * std::pow(static_cast<double>(particles) / 313.0, 0.89);
}

bool auto_prefers_iterative(const SolverSection& s, long particles) {
#ifdef STRIBECK_HAVE_PETSC
  return s.backend == SolverBackend::automatic && particles >= kIterativeFromParticles;
#else
  (void)s;
  (void)particles;
  return false;
#endif
}

long planned_particles(const ParticlesSection& p) {
  if (p.configuration_particles > 0) return p.configuration_particles;
  if (p.count > 0) return p.count;
  double number = 0, volume = 0;
  for (std::size_t k = 0; k < p.radii.size() && k < p.volume_shares.size(); ++k) {
    number += p.volume_shares[k] / (p.radii[k] * p.radii[k] * p.radii[k]);
    volume += p.volume_shares[k];
  }
  if (number <= 0) return 0;
  const double mean_volume = 4.0 / 3.0 * 3.14159265358979323846 * volume / number;
  return std::lround(p.volume_fraction * p.box[0] * p.box[1] * p.box[2] / mean_volume);
}

std::unique_ptr<LinearSolver> make_solver(const SolverSection& s, long particles) {
  if (s.backend == SolverBackend::petsc) {
#ifdef STRIBECK_HAVE_PETSC
    return make_petsc(s);
#else
    throw std::runtime_error("solver.backend = \"petsc\": this Stribeck was built without PETSc (STRIBECK_PETSC=OFF)");
#endif
  }
#ifdef STRIBECK_HAVE_PETSC
  // On several ranks no rank holds the whole matrix a CHOLMOD fallback would need (distributed assembly,
  // docs/model.md §7.3.2), so "auto" is CG + pbjacobi alone there, whatever the size.
  if (s.backend == SolverBackend::automatic && PetscSession::size() > 1) return make_petsc(s);
  if (auto_prefers_iterative(s, particles) && PetscSession::running()) {
    const std::string reason = "N = " + std::to_string(particles) + " >= " + std::to_string(kIterativeFromParticles);
    FallbackSolver::Limits limits;
    limits.residual_limit = s.residual_limit;
    limits.switch_after = kFallbacksBeforeSwitch;
    limits.break_even_iterations = break_even_iterations(particles);
    return std::make_unique<FallbackSolver>(make_petsc(s), make_cholmod(s), limits, reason);
  }
#endif
  return make_cholmod(s);
}

}  // namespace stribeck
