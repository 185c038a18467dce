// Iterative refinement of a solution that misses its residual limit. Under stress control the step's
// velocity is the combination V0 + γ̇ V1 of two solves (docs/model.md §5.10): each meets rtol against its own
// right-hand side, |rᵢ| ≤ rtol |bᵢ|, but their sum only satisfies |r| ≤ rtol (|b0| + γ̇ |b1|), which against
// b = b0 + γ̇ b1 is far looser where the two nearly cancel (low stress targets, where repulsion balances the
// imposed flow). Re-solving A x = b from the combination restores |b - A x| ≤ rtol |b| in a few iterations.
#pragma once

#include <functional>

#include "solver/linear_solver.hpp"

namespace stribeck {

// `solve_again` re-solves the system in place from the current x (same matrix: a direct backend reuses its
// factor) and `residual` measures |b - A x| / |b|. Rounds stop once the residual is ≤ limit, after `rounds`
// solves, or when a round does not lower it. Returns the summed cost of the solves done and the final residual.
SolveStats refine_solution(const std::function<SolveStats()>& solve_again, const std::function<double()>& residual,
                           double limit, int rounds = 3);

}  // namespace stribeck
