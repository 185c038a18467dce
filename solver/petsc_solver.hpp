// Iterative (or PETSc-direct) solves through a PETSc KSP (docs/model.md §7.3), behind the same interface as CHOLMOD.
//
// Distribution: every rank passes the same, replicated CSC, or, after set_block_owners, a CSC whose own rows alone
// are right (distributed assembly). The PETSc matrix and vectors live on
// PETSC_COMM_WORLD with each rank owning a contiguous range of whole 6-row blocks; a rank inserts only its
// own rows (both triangles, rebuilt from the lower one) and every rank gets the whole solution back, so
// the callers on all ranks continue identically.
//
// Options: each solver has its own PETSc options database, filled, lowest precedence first, with our
// defaults for the chosen names, then `petsc_options`, then the process-wide database (the command line
// given to PetscInitialize and PETSC_OPTIONS). It is made the default database only while this solver
// works, so options are spelled without a prefix (-ksp_monitor, -pc_factor_levels 1, -sub_pc_type ilu,
// -mat_type sbaij) and two solvers in one process do not see each other's options. Our defaults:
// bjacobi gets ICC blocks (-sub_pc_type icc); gamg gets -pc_gamg_use_sa_esteig false (see the .cpp).
// The matrix is BAIJ (block size 6) for pbjacobi, jacobi and none, AIJ with block size 6 for every other PC,
// unless -mat_type says otherwise: every PC named above works on AIJ,
// while gamg needs AIJ, pbjacobi is not available for SBAIJ, and CHOLMOD takes neither BAIJ nor bs 6 SBAIJ.
//
// Timings: seconds_analysis is matrix and KSP (re)creation on a pattern change; seconds_factorization
// is value insertion plus preconditioner setup; seconds_solve is KSPSolve plus the gather.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solver/linear_solver.hpp"

namespace stribeck {

struct PetscSolverOptions {
  std::string ksp = "cg";        // any KSPType
  std::string pc = "icc";        // any PCType; see describe() for what some names expand to
  double rtol = 1e-8;            // on |b - A x| / |b|: CG-type KSPs use the unpreconditioned norm
  int reuse_preconditioner = 0;  // keep a preconditioner for this many further solves; 0 = rebuild each solve
  std::string petsc_options;     // PETSc options text, e.g. "-ksp_monitor -pc_factor_levels 1"
  // Lanczos estimates of the extreme singular values of the preconditioned operator, from the KSP's own
  // iterations; with pc = "none" and a CG KSP they are the extreme eigenvalues of A.
  bool estimate_extremes = false;
};

class PetscSolver final : public LinearSolver {
 public:
  // Needs a running PETSc (see PetscSession). Unknown KSP or PC names, and option errors, throw
  // std::runtime_error here, naming the culprit, so that a run fails before it starts.
  explicit PetscSolver(const PetscSolverOptions& options);
  ~PetscSolver() override;
  PetscSolver(const PetscSolver&) = delete;
  PetscSolver& operator=(const PetscSolver&) = delete;

  // "petsc cg+icc rtol=1e-08", plus the sub-PC of bjacobi, the factor package of cholesky, the reuse count
  // and the rank count when they apply; types set by options are the ones shown.
  std::string describe() const override;
  // Throws std::runtime_error, with PETSc's reason name, when the KSP does not converge.
  SolveStats solve(const SymmetricCsc& A, const double* b, double* x) override;
  void start_afresh() override;
  // The PETSc rows then follow the owners: rank r's blocks, in particle order, after those of ranks below r.
  bool set_block_owners(const std::vector<int>& owner) override;

  // The point of each 6-unknown block (3 doubles per block: its particle's centre), from which the next solves
  // give the matrix the six rigid-body motions as its near-null space (translations, and rotations
  // v = e_k × x, ω = e_k). GAMG builds its coarse spaces from them instead of from constant vectors; other PCs
  // ignore them. Empty: none. The caller keeps the points current.
  void set_block_points(std::vector<double> xyz);

  long matrix_builds() const;       // pattern changes seen (the PETSc matrix was recreated)
  long preconditioner_builds() const;
  // (largest, smallest) from the last solve; needs estimate_extremes.
  std::pair<double, double> extreme_singular_values() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace stribeck
