#include "solver/line_search.hpp"

#include <cmath>

namespace stribeck {

LineSearchResult line_search(const std::function<double(double)>& slope, double slope0, double slope1,
                             double shrink, int max_evaluations) {
  LineSearchResult result;
  if (!(slope0 < 0) || slope1 <= 0) return result;  // not a descent direction, or still descending at 1
  double lo = 0, g_lo = slope0, hi = 1, g_hi = slope1;
  const double enough = shrink * std::abs(slope0);
  int kept_side = 0;  // Illinois: halve the value kept twice in a row, so the bracket shrinks from both ends
  result.step = lo - g_lo * (hi - lo) / (g_hi - g_lo);
  while (result.evaluations < max_evaluations) {
    const double g = slope(result.step);
    ++result.evaluations;
    if (std::abs(g) <= enough) break;
    if (g < 0) {
      lo = result.step;
      g_lo = g;
      if (kept_side == 1) g_hi *= 0.5;
      kept_side = 1;
    } else {
      hi = result.step;
      g_hi = g;
      if (kept_side == -1) g_lo *= 0.5;
      kept_side = -1;
    }
    result.step = lo - g_lo * (hi - lo) / (g_hi - g_lo);
  }
  return result;
}

}  // namespace stribeck
