// Error-controlled time steps, time.tolerance > 0 (docs/model.md §5.13).
//
// Backward Euler's local error in the positions is (dt²/2) ẍ ≈ (dt/2)(V'_{n+1} − V'_n): the change of the
// non-affine velocity over the step. Held below τ dt per step (error per unit step), the drift from the exact
// trajectory grows at most like τ per unit time whatever dt the controller picks, so the global error follows
// the tolerance linearly. The velocity of the last step stands for V'_n: in overdamped motion the velocity is
// a function of the positions, and the last step's is that of x^n to first order. The first step of a run
// takes it from a solve at dt = 0 (Simulation::step), its dt from the max_displacement rule, and is then
// controlled like every other.
#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace stribeck {

double Simulation::step_error_ratio() const {
  double change = 0;  // max over particles of |ΔU| and a |ΔΩ|: the motion of a surface point
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(6 * i);
    const double du = (velocity_.segment<3>(k) - previous_velocity_.segment<3>(k)).norm();
    const double dw = a_[i] * (velocity_.segment<3>(k + 3) - previous_velocity_.segment<3>(k + 3)).norm();
    change = std::max({change, du, dw});
  }
  return 0.5 * change / scene_.time.tolerance;  // (dt/2)|ΔV| / (τ dt)
}

double Simulation::displacement_bound() const {
  if (scene_.time.tolerance > 0 && controlled_dt_ > 0)
    return kControlledDisplacement * (a_.empty() ? 1.0 : *std::min_element(a_.begin(), a_.end()));
  return scene_.time.max_displacement;
}

bool Simulation::reject_for_error(StepReport& report) {
  if (scene_.time.tolerance <= 0 || scene_.time.dt > 0) return false;
  const double ratio = step_error_ratio();
  report.error_ratio = ratio;
  const double factor = ratio > 0 ? kErrorSafety / ratio : kErrorGrowth;
  if (ratio > kErrorRejectRatio && report.retries < kMaxRetries) {
    ++report.error_rejections;
    velocity_ = previous_velocity_;
    redo_step_at(report, report.dt * std::max(kErrorShrink, factor));
    return true;
  }
  controlled_dt_ = report.dt * std::clamp(factor, kErrorShrink, kErrorGrowth);
  return false;
}

}  // namespace stribeck
