// The consistent step's potential phase (time.consistent_globalisation = "switching", docs/model.md §5.12,
// "Globalisation"): Newton on the backward-Euler step with the Coulomb limits lagged, so that each lagged problem
// is the minimum of an incremental potential Φ and every Newton direction of the SPD matrix descends it; the limits
// are brought to those of the step's own end-of-step state between iterations. It takes over where the merit
// Newton's search fails and hands back once the error has fallen tenfold.
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/consistent_measure.hpp"
#include "engine/phase_clock.hpp"
#include "engine/simulation.hpp"
#include "solver/backtracking.hpp"

namespace stribeck {

namespace {
// ρ = k_t: the plain return mapping Π_c(k_t ξ), a function of V alone, whose energy is Φ's friction term.
constexpr double kPlainReturn = std::numeric_limits<double>::infinity();
// Round-off of Φ relative to the magnitude of its terms: the search accepts a change below it as no increase.
constexpr double kPotentialRoundOff = 1e-13;
// Below this many times the round-off allowance the promised decrease of Φ is not measurable.
constexpr double kRoundOffRegime = 1e3;
// The limits are lagged again once the lagged problem's own error is below this share of the full error (the lag
// dominates): Newton then works on the problem it will end on.
constexpr double kLagShare = 0.1;

// The balance half of the measure: the lagged problem's own residual (Φ's gradient) as a velocity.
double balance_largest(const Eigen::VectorXd& balance, const std::vector<double>& diagonal) {
  double out = 0;
  for (Eigen::Index i = 0; i < balance.size(); ++i) out = std::max(out, std::abs(balance(i)) / diagonal[i]);
  return std::isfinite(out) ? out : std::numeric_limits<double>::infinity();
}
}  // namespace

std::string Simulation::consistent_potential_newton(StepReport& report, const Eigen::VectorXd* external,
                                                    double hand_over) {
  const TimeSection& settings = scene_.time;
  const int max_iterations = settings.newton_iterations > 0 ? settings.newton_iterations : kConsistentIterations;
  const double tolerance = settings.newton_tolerance;
  Eigen::VectorXd V = velocity_;
  assembler_->freeze_coulomb_limits(assembler_->coulomb_limits(V));
  double last_change = std::numeric_limits<double>::infinity();
  bool full_step = false;
  std::string failure;
  for (int iteration = 0;; ++iteration) {
    auto t0 = Clock::now();
    const std::vector<Vec3> lambda = assembler_->spring_forces(V);
    assembler_->linearise_consistent(a_, V, lambda, external, kPlainReturn, false);
    const Assembler::ConsistentResidual residual = assembler_->consistent_residual(V, lambda);
    const std::vector<double> diagonal = assembler_->matrix().diagonal();
    const double scale = consistent_velocity_scale(V);
    const double unit = scale > 0 ? scale : 1.0;
    // The full measure: the balance and, in the friction residual, the lag of the limits behind the end-of-step
    // state (consistent_residual takes those); the lagged problem's own error is its balance alone.
    const double error = measure(*assembler_, residual, diagonal).largest / unit;
    const double lagged_error = balance_largest(residual.balance, diagonal) / unit;
    seconds_.assembly += seconds_since(t0);
    report.newton_residuals.push_back(error);
    if (iteration > 0 && full_step && last_change <= tolerance * scale && error <= tolerance) {
      report.newton_unconverged = false;
      break;
    }
    if (error <= hand_over) break;  // back to the merit Newton, still unconverged
    if (report.newton_residuals.size() > static_cast<std::size_t>(max_iterations)) {
      failure = "ran out of " + std::to_string(max_iterations) + " iterations";
      break;
    }
    if (error > tolerance && lagged_error <= std::max(tolerance, kLagShare * error)) {
      // The lagged problem is solved but its limits are not those of its end-of-step state: lag them again.
      assembler_->freeze_coulomb_limits(assembler_->coulomb_limits(V));
      last_change = std::numeric_limits<double>::infinity();
      continue;
    }
    Eigen::VectorXd product, dV = Eigen::VectorXd::Zero(V.size());
    apply_system(V, product);
    report.solve = solve_system(assembler_->rhs() - product, dV, false);
    record_solve(report);
    ++report.newton_iterations;
    // No secant for the laws a direction closes beyond their tangent (the merit Newton's rule): the search on Φ
    // stops such a direction where the law's energy rises, and a secant far stiffer than the law's curvature
    // would make every later direction as short.
    if (!report.solve.converged || !(report.solve.relative_residual <= scene_.solver.residual_limit) ||
        !dV.allFinite()) {
      if (error <= tolerance) {
        report.newton_unconverged = false;  // near round-off the solve cannot meet a relative tolerance
      } else {
        failure = "the linear solve did not converge";
      }
      break;
    }
    t0 = Clock::now();
    // dΦ/dα at 0 is -r·d, r = -∇Φ the lagged problem's balance; the SPD matrix makes it -rᵀA⁻¹r < 0.
    const double slope0 = -residual.balance.dot(dV);
    const Assembler::PotentialLine line = assembler_->potential_line(a_, V, dV, external);
    const auto change = [&](double alpha) { return assembler_->potential_change(line, V, dV, alpha); };
    const double allowance = kPotentialRoundOff * line.magnitude;
    BacktrackingResult found;
    if (slope0 < 0 && -slope0 <= kRoundOffRegime * allowance) {
      // The decrease Newton promises is within Φ's round-off, so Φ cannot judge the step: the full step is taken
      // where it does not raise the residual (near the solution, where Newton converges).
      const Eigen::VectorXd next = V + dV;
      const double next_error =
          measure(*assembler_, assembler_->consistent_residual(next, assembler_->spring_forces(next)), diagonal)
              .largest / unit;
      found.evaluations = 1;
      found.accepted = next_error <= std::max(error, tolerance);
    }
    if (!found.accepted && slope0 < 0) found = backtrack_descent(change, slope0, allowance);
    report.line_search_evaluations += found.evaluations;
    seconds_.assembly += seconds_since(t0);
    if (!found.accepted) {
      if (error <= tolerance) {
        report.newton_unconverged = false;  // at round-off Φ can no longer fall
      } else {
        failure = slope0 < 0 ? "the line search found no decrease of the step's potential"
                             : "the Newton direction does not descend the step's potential";
      }
      break;
    }
    V += found.step * dV;
    last_change = found.step * dV.cwiseAbs().maxCoeff();
    full_step = found.step == 1.0;
  }
  velocity_ = V;
  assembler_->freeze_coulomb_limits({});
  return failure;
}

}  // namespace stribeck
