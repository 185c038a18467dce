#include "solver/refinement.hpp"

namespace stribeck {

SolveStats refine_solution(const std::function<SolveStats()>& solve_again, const std::function<double()>& residual,
                           double limit, int rounds) {
  SolveStats total;
  total.relative_residual = residual();
  for (int k = 0; k < rounds && !(total.relative_residual <= limit); ++k) {
    add_solve_cost(total, solve_again());
    const double after = residual();
    const bool progress = after < total.relative_residual;
    total.relative_residual = after;
    if (!progress) break;
  }
  return total;
}

}  // namespace stribeck
