// An iterative solver backed by a direct one: each system goes to the iterative solver first and, where that
// fails (no convergence, a residual above the limit), to the direct one; after `switch_after` such failures, or
// once the iterative solves of the last `window` systems took more than `break_even_iterations` iterations on
// average (where the direct solver is the cheaper), every later system goes to the direct solver alone, until
// start_afresh() tries the iterative one again. solver.backend = "auto" uses it (docs/model.md §7.3), so that a
// choice made from the system's size neither stops a run the direct solver would finish nor keeps a stiff run on
// the slower path. Iteration counts, not timings, decide: a run repeats itself bit for bit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solver/linear_solver.hpp"

namespace stribeck {

class FallbackSolver final : public LinearSolver {
 public:
  struct Limits {
    double residual_limit = 1e-8;
    int switch_after = 3;
    double break_even_iterations = 200;
    int window = 20;
  };
  FallbackSolver(std::unique_ptr<LinearSolver> iterative, std::unique_ptr<LinearSolver> direct, const Limits& limits,
                 std::string reason);
  std::string describe() const override;
  SolveStats solve(const SymmetricCsc& A, const double* b, double* x) override;
  SolveStats solve_again(const SymmetricCsc& A, const double* b, double* x) override;
  void start_afresh() override;
  int fallbacks() const { return total_fallbacks_; }

 private:
  SolveStats attempt(const SymmetricCsc& A, const double* b, double* x, bool again);
  std::unique_ptr<LinearSolver> iterative_, direct_;
  Limits limits_;
  std::string reason_;
  bool direct_only_ = false;
  std::string why_direct_;
  long window_iterations_ = 0;
  int window_solves_ = 0;
  // Failures since the last start_afresh() decide the switch, so that a run resumed from a checkpoint (taken after
  // start_afresh) repeats the uninterrupted one; the total is for the report.
  int fallbacks_ = 0, total_fallbacks_ = 0;
  bool last_direct_ = false;  // which solver holds the last system's matrix (for solve_again)
  std::vector<double> start_;  // the starting guess, for the direct solver where the iterative one fails
};

}  // namespace stribeck
