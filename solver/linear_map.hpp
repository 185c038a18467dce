// A linear operator given only by its action, for Krylov methods that never see the matrix.
#pragma once

#include <Eigen/Dense>
#include <functional>

namespace stribeck {

using LinearMap = std::function<void(const Eigen::VectorXd& in, Eigen::VectorXd& out)>;

}  // namespace stribeck
