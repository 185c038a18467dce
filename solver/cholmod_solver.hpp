// Direct sparse Cholesky through CHOLMOD (DESIGN §7): analyze on pattern change only, factorize every
// call, supernodal by default with a simplicial fallback that is reported in SolveStats.
#pragma once

#include "solver/linear_solver.hpp"

struct cholmod_common_struct;
struct cholmod_factor_struct;
struct cholmod_dense_struct;

namespace stribeck {

struct CholmodOptions {
  enum class Ordering { amd, metis } ordering = Ordering::amd;
  bool supernodal = true;
};

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const CholmodOptions& options);
  ~CholmodSolver() override;
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  std::string describe() const override;
  SolveStats solve(const SymmetricCsc& A, const double* b, double* x) override;
  SolveStats solve_again(const SymmetricCsc& A, const double* b, double* x) override;
  long analyses() const { return analyses_; }

 private:
  void analyze(const SymmetricCsc& A, bool supernodal);
  void free_factor();
  void back_substitute(const SymmetricCsc& A, const double* b, double* x, SolveStats& stats);

  CholmodOptions options_;
  cholmod_common_struct* common_;
  cholmod_factor_struct* factor_ = nullptr;
  cholmod_dense_struct* work_y_ = nullptr;
  cholmod_dense_struct* work_e_ = nullptr;
  cholmod_dense_struct* solution_ = nullptr;
  long analyzed_version_ = -1;
  bool analyzed_supernodal_ = true;
  long analyses_ = 0;
};

}  // namespace stribeck
