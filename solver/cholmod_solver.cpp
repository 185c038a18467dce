#include "solver/cholmod_solver.hpp"

#include <cholmod.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

namespace stribeck {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A cholmod_sparse header over our arrays: CHOLMOD only reads it, so no copy is made.
cholmod_sparse view_of(const SymmetricCsc& A) {
  cholmod_sparse s;
  std::memset(&s, 0, sizeof s);
  s.nrow = s.ncol = static_cast<size_t>(A.n);
  s.nzmax = A.values.size();
  s.p = const_cast<int*>(A.colptr.data());
  s.i = const_cast<int*>(A.rowind.data());
  s.x = const_cast<double*>(A.values.data());
  s.stype = -1;  // lower triangle holds the matrix
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}
}  // namespace

CholmodSolver::CholmodSolver(const CholmodOptions& options) : options_(options), common_(new cholmod_common) {
  cholmod_start(common_);
  common_->print = 0;
  common_->error_handler = nullptr;
  // One ordering, not CHOLMOD's default AMD-then-maybe-METIS search: DESIGN §7 measured the search at 25% slower.
  common_->nmethods = 1;
  common_->method[0].ordering = options_.ordering == CholmodOptions::Ordering::metis ? CHOLMOD_METIS : CHOLMOD_AMD;
  common_->postorder = 1;
}

CholmodSolver::~CholmodSolver() {
  free_factor();
  cholmod_free_dense(&work_y_, common_);
  cholmod_free_dense(&work_e_, common_);
  cholmod_free_dense(&solution_, common_);
  cholmod_finish(common_);
  delete common_;
}

std::string CholmodSolver::describe() const {
  return std::string("cholmod ") + (options_.supernodal ? "supernodal" : "simplicial") + " " +
         (options_.ordering == CholmodOptions::Ordering::metis ? "metis" : "amd");
}

void CholmodSolver::free_factor() {
  if (factor_) cholmod_free_factor(&factor_, common_);
}

void CholmodSolver::analyze(const SymmetricCsc& A, bool supernodal) {
  free_factor();
  common_->supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  cholmod_sparse view = view_of(A);
  factor_ = cholmod_analyze(&view, common_);
  if (!factor_ || common_->status < CHOLMOD_OK)
    throw std::runtime_error("cholmod_analyze failed (status " + std::to_string(common_->status) + ")");
  analyzed_version_ = A.pattern_version;
  analyzed_supernodal_ = supernodal;
  ++analyses_;
}

SolveStats CholmodSolver::solve(const SymmetricCsc& A, const double* b, double* x) {
  SolveStats stats;
  auto t0 = Clock::now();
  if (!factor_ || A.pattern_version != analyzed_version_ || analyzed_supernodal_ != options_.supernodal) {
    analyze(A, options_.supernodal);
    stats.analyzed = true;
  }
  stats.seconds_analysis = seconds_since(t0);

  t0 = Clock::now();
  cholmod_sparse view = view_of(A);
  int ok = cholmod_factorize(&view, factor_, common_);
  if (!ok || common_->status != CHOLMOD_OK) {
    // A supernodal failure (not positive definite, or BLAS trouble) gets one simplicial LDLᵀ retry, reported.
    if (analyzed_supernodal_) {
      const auto t1 = Clock::now();
      analyze(A, false);
      stats.seconds_analysis += seconds_since(t1);
      stats.analyzed = true;
      stats.fell_back = true;
      ok = cholmod_factorize(&view, factor_, common_);
    }
    if (!ok || common_->status != CHOLMOD_OK)
      throw std::runtime_error("cholmod_factorize failed: matrix not positive definite (status " +
                               std::to_string(common_->status) + ", column " + std::to_string(factor_->minor) + ")");
  }
  stats.seconds_factorization = seconds_since(t0);

  back_substitute(A, b, x, stats);
  return stats;
}

SolveStats CholmodSolver::solve_again(const SymmetricCsc& A, const double* b, double* x) {
  if (!factor_) return solve(A, b, x);
  SolveStats stats;
  back_substitute(A, b, x, stats);
  return stats;
}

void CholmodSolver::back_substitute(const SymmetricCsc& A, const double* b, double* x, SolveStats& stats) {
  const auto t0 = Clock::now();
  cholmod_dense rhs;
  std::memset(&rhs, 0, sizeof rhs);
  rhs.nrow = rhs.d = rhs.nzmax = static_cast<size_t>(A.n);
  rhs.ncol = 1;
  rhs.x = const_cast<double*>(b);
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &solution_, nullptr, &work_y_, &work_e_, common_))
    throw std::runtime_error("cholmod_solve2 failed (status " + std::to_string(common_->status) + ")");
  std::memcpy(x, solution_->x, sizeof(double) * A.n);
  stats.seconds_solve = seconds_since(t0);
  stats.relative_residual = relative_residual(A, b, x);
}

}  // namespace stribeck
