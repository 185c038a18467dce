// The consistent step's convergence measure and merit (docs/model.md §5.12), shared by its two globalisations.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "assembly/assembler.hpp"

namespace stribeck {

// The residual as velocities: the force balance over the diagonal of the step's matrix, each friction law's
// residual times its pair's slip mobility. Their largest entry is the convergence measure, their weighted
// squares the merit m = Σ r²/D + Σ w_c |G|² (docs/model.md §5.12).
struct Measured {
  double largest = 0;
  double merit = 0;
};

inline Measured measure(const Assembler& assembler, const Assembler::ConsistentResidual& r, const std::vector<double>& d) {
  Measured out;
  for (Eigen::Index i = 0; i < r.balance.size(); ++i) {
    const double x = r.balance(i);
    out.merit += x * x / d[i];
    out.largest = std::max(out.largest, std::abs(x) / d[i]);
  }
  for (std::size_t p = 0; p < r.friction.size(); ++p) {
    const double w = assembler.slip_mobility(p), g = r.friction[p].squaredNorm();
    if (g == 0) continue;
    out.merit += w * g;
    out.largest = std::max(out.largest, w * std::sqrt(g));
  }
  if (!std::isfinite(out.merit)) out.largest = out.merit = std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace stribeck
