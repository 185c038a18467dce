#include <cmath>
#include <vector>

#include "solver/linear_solver.hpp"

namespace stribeck {

double relative_residual(const SymmetricCsc& A, const double* b, const double* x) {
  // Kept between calls: every solve measures its residual, and a fresh 6N vector each time was 48 MB of
  // newly mapped pages per solve at N = 10⁶.
  thread_local std::vector<double> Ax;
  Ax.resize(A.n);
  A.multiply(x, Ax.data());
  double rr = 0, bb = 0;
  for (int k = 0; k < A.n; ++k) {
    rr += (b[k] - Ax[k]) * (b[k] - Ax[k]);
    bb += b[k] * b[k];
  }
  if (bb == 0) return std::sqrt(rr);
  return std::sqrt(rr / bb);
}

}  // namespace stribeck
