// Flexible restarted GMRES for a non-symmetric system M x = b given only M's product and an approximate
// inverse (a preconditioner that may change from one application to the next, e.g. an inner Krylov solve).
// Written here rather than taken from Eigen: Eigen's GMRES lives in its "unsupported" module, needs an
// assembled matrix type and a fixed preconditioner, while ours is a factor of the SPD part plus a sparse
// correction. The stopping test is on the true residual |b - M x| / |b|.
#pragma once

#include "solver/linear_map.hpp"

namespace stribeck {

struct GmresResult {
  int iterations = 0;
  double relative_residual = 0;
  bool converged = false;
};

// x holds the starting guess on entry. At most max_iterations products, restarting every `restart`.
GmresResult flexible_gmres(const LinearMap& apply, const LinearMap& precondition, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x, double rtol, int max_iterations, int restart = 40);

}  // namespace stribeck
