#include <cmath>
#include <vector>

#include "solver/linear_solver.hpp"

namespace stribeck {

double relative_residual(const SymmetricCsc& A, const double* b, const double* x) {
  std::vector<double> Ax(A.n);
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
