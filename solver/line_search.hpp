// Step length along a descent direction of a potential Φ, from its directional derivative alone,
// slope(α) = dΦ(x + α d)/dα. Newton's full step is kept when Φ still falls at α = 1; otherwise the minimum
// in (0, 1) is bracketed by slope(0) < 0 < slope(1) and found by the Illinois variant of regula falsi. Exact
// enough is |slope(α)| ≤ shrink |slope(0)| (a strong Wolfe curvature condition): the next Newton iterate
// then starts where the potential has come down, which is all the globalisation needs.
#pragma once

#include <functional>

namespace stribeck {

struct LineSearchResult {
  double step = 1;
  int evaluations = 0;  // of slope(α) beyond the two given
};

// slope0 < 0 (a descent direction) and slope1 = slope(1) are given; at most max_evaluations more.
LineSearchResult line_search(const std::function<double(double)>& slope, double slope0, double slope1,
                             double shrink = 0.25, int max_evaluations = 6);

}  // namespace stribeck
