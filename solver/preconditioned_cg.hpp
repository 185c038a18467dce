// Preconditioned conjugate gradients for an SPD system given by its product. Used with the Cholesky factor of
// an earlier matrix of the same pattern as preconditioner, so that a slowly changing matrix is factorized
// only now and then (CholmodOptions::reuse_iterations).
#pragma once

#include "solver/linear_map.hpp"

namespace stribeck {

struct CgResult {
  int iterations = 0;
  bool converged = false;
};

// Starts from x = 0, so the first iterate is the preconditioner's own answer, scaled optimally. Stops when
// the recurrence residual |r| / |b| falls to rtol (the caller measures the true one) or after max_iterations.
CgResult preconditioned_cg(const LinearMap& apply, const LinearMap& precondition, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x, double rtol, int max_iterations);

}  // namespace stribeck
