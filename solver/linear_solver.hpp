// The one interface every linear-algebra backend implements: solve A x = b for SPD A.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/symmetric_matrix.hpp"

namespace stribeck {

struct SolveStats {
  bool analyzed = false;       // symbolic analysis redone this call
  bool fell_back = false;      // supernodal factorization failed, simplicial used
  bool factorized = false;     // a numerical factorization was done (direct backend)
  int iterations = 0;          // iterative backends
  int outer_iterations = 0;    // GMRES around this solver, for a non-symmetric system (implicit sliding)
  bool converged = true;       // false: the outer GMRES stopped short of its tolerance
  double relative_residual = 0;  // |b - A x| / |b|, measured, not estimated
  double seconds_analysis = 0;
  double seconds_factorization = 0;
  double seconds_solve = 0;
};

// Adds the cost of a further solve of the same step to `total` (its residual is the caller's to set).
inline void add_solve_cost(SolveStats& total, const SolveStats& more) {
  total.analyzed = total.analyzed || more.analyzed;
  total.factorized = total.factorized || more.factorized;
  total.iterations += more.iterations;
  total.outer_iterations += more.outer_iterations;
  total.converged = total.converged && more.converged;
  total.seconds_analysis += more.seconds_analysis;
  total.seconds_factorization += more.seconds_factorization;
  total.seconds_solve += more.seconds_solve;
}

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string describe() const = 0;
  // x holds a starting guess on entry for iterative backends; it is overwritten with the solution.
  virtual SolveStats solve(const SymmetricCsc& A, const double* b, double* x) = 0;
  // Another right-hand side for the matrix of the last solve(): a direct backend reuses its factor.
  virtual SolveStats solve_again(const SymmetricCsc& A, const double* b, double* x) { return solve(A, b, x); }
  // Drop what is carried from one solve to the next (a kept factor or preconditioner), so that the next
  // solve does what a new solver's first one would: a run resumed from a checkpoint taken here then
  // repeats the uninterrupted run bit for bit.
  virtual void start_afresh() {}
  // Distributed assembly (docs/model.md §7.3.2): the rank of each 6-unknown block (particle). This rank's
  // rows of the matrices and right-hand sides passed from then on are those of its own blocks and are the only
  // ones read; every rank still gets the whole solution back, and the residual reported is the global one.
  // False when the backend cannot solve a system so assembled (then every rank must assemble all of it).
  virtual bool set_block_owners(const std::vector<int>& owner) {
    (void)owner;
    return false;
  }
};

// |b - A x| / |b| (1 when b = 0 and x != 0 is not a solution; 0 when both vanish).
double relative_residual(const SymmetricCsc& A, const double* b, const double* x);

}  // namespace stribeck
