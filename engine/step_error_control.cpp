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

// The estimate filtered by the step's own matrix, (R + dt K)⁻¹ R (dt/2) ΔV (Shampine's estimate for stiff
// problems: (I − dt J)⁻¹ with J = −R⁻¹K the Jacobian of overdamped motion): a stiff contact's velocity changes
// with dt by O(γ̇ a) however short the step, but backward Euler damps that mode and its error with it, so
// the raw estimate would hold every step of a dense suspension at resolving contact transients. Its root mean
// square over particles (|ΔU| and a|ΔΩ|, the motion of a surface point) is the measure, as ODE codes use.
double Simulation::step_error_ratio() {
  const Eigen::VectorXd raw = velocity_ - previous_velocity_;
  Eigen::VectorXd filtered = Eigen::VectorXd::Zero(raw.size());
  const Eigen::VectorXd load = assembler_->apply_resistance(a_, raw);
  const SolveStats stats = solver_->solve_again(assembler_->matrix(), load.data(), filtered.data());
  seconds_.solve += stats.seconds_solve;
  double sum = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(6 * i);
    sum += filtered.segment<3>(k).squaredNorm() + a_[i] * a_[i] * filtered.segment<3>(k + 3).squaredNorm();
  }
  const double change = x_.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(2 * x_.size()));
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
