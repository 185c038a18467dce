#include "solver/fallback_solver.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace stribeck {

FallbackSolver::FallbackSolver(std::unique_ptr<LinearSolver> iterative, std::unique_ptr<LinearSolver> direct,
                               const Limits& limits, std::string reason)
    : iterative_(std::move(iterative)), direct_(std::move(direct)), limits_(limits), reason_(std::move(reason)) {}

std::string FallbackSolver::describe() const {
  std::string out = "auto: " + iterative_->describe() + " (" + reason_ + "), " + direct_->describe() +
                    " where it fails (" + std::to_string(total_fallbacks_) + " systems) or costs more";
  if (!why_direct_.empty()) out += "; last switched to " + direct_->describe() + " after " + why_direct_;
  return out;
}

SolveStats FallbackSolver::attempt(const SymmetricCsc& A, const double* b, double* x, bool again) {
  if (!direct_only_) {
    start_.assign(x, x + A.n);
    try {
      SolveStats s = again && !last_direct_ ? iterative_->solve_again(A, b, x) : iterative_->solve(A, b, x);
      if (std::isfinite(s.relative_residual) && s.relative_residual <= limits_.residual_limit) {
        last_direct_ = false;
        window_iterations_ += s.iterations;
        if (++window_solves_ == limits_.window) {
          const double mean = double(window_iterations_) / window_solves_;
          if (mean > limits_.break_even_iterations) {
            direct_only_ = true;
            why_direct_ = std::to_string(static_cast<long>(mean)) + " iterations per solve (break-even " +
                          std::to_string(static_cast<long>(limits_.break_even_iterations)) + ")";
          }
          window_iterations_ = 0;
          window_solves_ = 0;
        }
        return s;
      }
    } catch (const std::runtime_error&) {
      // CG did not converge (the PETSc backend throws with its reason): the direct solver takes the system.
    }
    std::copy(start_.begin(), start_.end(), x);
    ++total_fallbacks_;
    if (++fallbacks_ >= limits_.switch_after) {
      direct_only_ = true;
      why_direct_ = std::to_string(fallbacks_) + " failed iterative solves";
    }
  }
  last_direct_ = true;
  return direct_->solve(A, b, x);
}

SolveStats FallbackSolver::solve(const SymmetricCsc& A, const double* b, double* x) { return attempt(A, b, x, false); }

SolveStats FallbackSolver::solve_again(const SymmetricCsc& A, const double* b, double* x) {
  if (last_direct_) return direct_->solve_again(A, b, x);
  return attempt(A, b, x, true);
}

void FallbackSolver::start_afresh() {
  iterative_->start_afresh();
  direct_->start_afresh();
  fallbacks_ = 0;
  last_direct_ = false;
  direct_only_ = false;
  window_iterations_ = 0;
  window_solves_ = 0;
}

}  // namespace stribeck
