#include "solver/preconditioned_cg.hpp"

namespace stribeck {

CgResult preconditioned_cg(const LinearMap& apply, const LinearMap& precondition, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x, double rtol, int max_iterations) {
  CgResult result;
  x.setZero(b.size());
  const double b_norm = b.norm();
  if (b_norm == 0) {
    result.converged = true;
    return result;
  }
  Eigen::VectorXd r = b, z(b.size()), p(b.size()), Ap(b.size());
  precondition(r, z);
  p = z;
  double rz = r.dot(z);
  while (result.iterations < max_iterations) {
    apply(p, Ap);
    const double pAp = p.dot(Ap);
    if (!(pAp > 0)) break;  // not SPD along p, or a NaN: let the caller factorize
    const double alpha = rz / pAp;
    x += alpha * p;
    r -= alpha * Ap;
    ++result.iterations;
    if (r.norm() <= rtol * b_norm) {
      result.converged = true;
      break;
    }
    precondition(r, z);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return result;
}

}  // namespace stribeck
