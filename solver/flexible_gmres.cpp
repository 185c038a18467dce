#include "solver/flexible_gmres.hpp"

#include <cmath>
#include <vector>

namespace stribeck {

GmresResult flexible_gmres(const LinearMap& apply, const LinearMap& precondition, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x, double rtol, int max_iterations, int restart) {
  GmresResult result;
  const double b_norm = b.norm();
  const double target = rtol * (b_norm > 0 ? b_norm : 1.0);
  Eigen::VectorXd r(b.size()), w(b.size());
  auto residual = [&]() {
    apply(x, w);
    r = b - w;
    return r.norm();
  };
  double beta = residual();
  result.relative_residual = beta / (b_norm > 0 ? b_norm : 1.0);
  std::vector<Eigen::VectorXd> V, Z;
  while (beta > target && result.iterations < max_iterations) {
    const int m = std::min(restart, max_iterations - result.iterations);
    V.assign(1, r / beta);
    Z.clear();
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
    Eigen::VectorXd cs = Eigen::VectorXd::Zero(m), sn = Eigen::VectorXd::Zero(m);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m + 1);
    g(0) = beta;
    int k = 0;
    while (k < m) {
      Z.emplace_back(b.size());
      precondition(V[k], Z[k]);
      apply(Z[k], w);
      for (int i = 0; i <= k; ++i) {  // modified Gram–Schmidt
        H(i, k) = w.dot(V[i]);
        w -= H(i, k) * V[i];
      }
      H(k + 1, k) = w.norm();
      for (int i = 0; i < k; ++i) {  // the earlier rotations, then a new one that zeroes H(k+1, k)
        const double t = cs(i) * H(i, k) + sn(i) * H(i + 1, k);
        H(i + 1, k) = -sn(i) * H(i, k) + cs(i) * H(i + 1, k);
        H(i, k) = t;
      }
      const double rho = std::hypot(H(k, k), H(k + 1, k));
      const bool breakdown = H(k + 1, k) == 0;
      if (!breakdown) V.push_back(w / H(k + 1, k));
      cs(k) = rho > 0 ? H(k, k) / rho : 1.0;
      sn(k) = rho > 0 ? H(k + 1, k) / rho : 0.0;
      H(k, k) = rho;
      H(k + 1, k) = 0;
      g(k + 1) = -sn(k) * g(k);
      g(k) = cs(k) * g(k);
      ++k;
      ++result.iterations;
      if (std::abs(g(k)) <= target || breakdown) break;
    }
    const Eigen::VectorXd y =
        H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    for (int i = 0; i < k; ++i) x += y(i) * Z[i];
    const double previous = beta;
    beta = residual();  // the true residual, not the recurrence's estimate
    result.relative_residual = beta / (b_norm > 0 ? b_norm : 1.0);
    if (!(beta < previous)) break;  // stagnation (or NaN): report, do not loop
  }
  result.converged = beta <= target;
  return result;
}

}  // namespace stribeck
