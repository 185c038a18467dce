// Armijo backtracking on a merit function m ≥ 0 along a Newton direction. For the exact (generalised) Newton
// direction d of F(x) = 0 and m = Fᵀ W F with any fixed SPD weight W, the slope of m(x + α d) at α = 0 is
// -2 m(0), so a step that decreases m by the fraction 2σα of that exists for every small enough α: the
// sufficient-decrease test m(α) ≤ (1 - 2σα) m(0) is reached unless d is not a descent direction (then the
// search fails, and the caller must not accept the iterate).
#pragma once

#include <functional>

namespace stribeck {

struct BacktrackingResult {
  double step = 1;
  double merit = 0;  // m(step)
  int evaluations = 0;
  bool accepted = false;
};

// merit0 = m(0) > 0. Tries α = 1 first, then the minimiser of the quadratic through m(0), m'(0) = -2 m(0) and
// m(α), kept within [0.1 α, 0.5 α], at most max_evaluations times in all.
// `reference` ≥ merit0 makes the test non-monotone (Grippo, Lampariello & Lucidi): m(α) ≤ reference - 2σα m(0),
// reference the largest merit of the last few iterates.
BacktrackingResult backtrack(const std::function<double(double)>& merit, double merit0, double reference,
                             double sigma = 1e-4, int max_evaluations = 12);

// Armijo backtracking on a potential Φ along a descent direction, from its change Δ(α) = Φ(x + α d) - Φ(x) and
// slope0 = dΦ/dα(0) < 0: accepts the first α of the same sequence with Δ(α) ≤ σ α slope0 + allowance, allowance
// ≥ 0 the round-off of Φ's terms. For a C¹ Φ such an α exists whatever the (SPD-preconditioned) descent direction;
// result.merit is Δ(step).
BacktrackingResult backtrack_descent(const std::function<double(double)>& change, double slope0, double allowance,
                                     double sigma = 1e-4, int max_evaluations = 12);

}  // namespace stribeck
