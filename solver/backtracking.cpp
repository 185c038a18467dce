#include "solver/backtracking.hpp"

#include <algorithm>
#include <cmath>

namespace stribeck {

namespace {
// The next trial step after α was refused with the change Δ: the minimum of the quadratic q(t) = slope0 t +
// (Δ - slope0 α) t²/α², kept within [0.1 α, 0.5 α] (0.1 α when Δ is not a number).
double shorter_step(double alpha, double change, double slope0) {
  double next = 0.5 * alpha;
  if (std::isfinite(change)) {
    const double curvature = change - slope0 * alpha;
    if (curvature > 0) next = -slope0 * alpha * alpha / (2.0 * curvature);
  } else {
    next = 0.1 * alpha;
  }
  return std::min(0.5 * alpha, std::max(0.1 * alpha, next));
}
}  // namespace

BacktrackingResult backtrack(const std::function<double(double)>& merit, double merit0, double reference,
                             double sigma, int max_evaluations) {
  BacktrackingResult result;
  const double slope0 = -2.0 * merit0;
  double alpha = 1.0;
  while (result.evaluations < max_evaluations) {
    const double m = merit(alpha);
    ++result.evaluations;
    if (std::isfinite(m) && m <= reference - 2.0 * sigma * alpha * merit0) {
      result.step = alpha;
      result.merit = m;
      result.accepted = true;
      return result;
    }
    alpha = shorter_step(alpha, std::isfinite(m) ? m - merit0 : m, slope0);
  }
  result.step = alpha;
  return result;
}

BacktrackingResult backtrack_descent(const std::function<double(double)>& change, double slope0, double allowance,
                                     double sigma, int max_evaluations) {
  BacktrackingResult result;
  double alpha = 1.0;
  while (result.evaluations < max_evaluations) {
    const double d = change(alpha);
    ++result.evaluations;
    if (std::isfinite(d) && d <= sigma * alpha * slope0 + allowance) {
      result.step = alpha;
      result.merit = d;
      result.accepted = true;
      return result;
    }
    alpha = shorter_step(alpha, d, slope0);
  }
  result.step = alpha;
  return result;
}

}  // namespace stribeck
