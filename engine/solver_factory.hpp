#pragma once
#include <memory>
#include <string>

#include "core/scene.hpp"
#include "solver/linear_solver.hpp"

namespace stribeck {

// solver.backend = "auto" (docs/model.md §7.3, measured in docs/performance.md §3): CG + pbjacobi through PETSc from
// this many particles, where its cost grows as N against the factorization's N^1.6–1.9 and it is already faster
// (1.4–1.6× on the default scene at N = 500, 2.5× on a frictionless φ = 0.56 scene at N = 626), CHOLMOD below it.
constexpr int kIterativeFromParticles = 300;
// Systems the iterative solver may fail (since the last checkpoint) before auto uses CHOLMOD alone.
constexpr int kFallbacksBeforeSwitch = 3;
// The mean CG iterations per solve above which CHOLMOD is the cheaper for `particles` particles: auto then switches
// to it until the next checkpoint.
double break_even_iterations(long particles);

// True when "auto" would take the iterative path for `particles` particles, PETSc permitting: the program starts
// PETSc only then.
bool auto_prefers_iterative(const SolverSection& s, long particles);
// The particles a scene will run, before its configuration is made: the file's, the count, or φV over the mean
// particle volume (to rounding, which the choice's threshold does not need).
long planned_particles(const ParticlesSection& p);
// Maps the scene's [solver] section onto a backend; solver/ itself never sees a scene. "auto" takes the iterative
// path only where PETSc is built in and running; the description says which it took and why.
std::unique_ptr<LinearSolver> make_solver(const SolverSection& s, long particles);

}  // namespace stribeck
