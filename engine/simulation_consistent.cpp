// time.contact_step = "consistent": the whole backward-Euler step, normal laws at the end-of-step separation and
// friction by the augmented return mapping with the Coulomb limit of the same step, solved by semi-smooth
// Newton with an Armijo search on a merit function (docs/model.md §5.12).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/consistent_measure.hpp"
#include "engine/phase_clock.hpp"
#include "engine/simulation.hpp"
#include "solver/backtracking.hpp"

namespace stribeck {

namespace {
constexpr std::size_t kNonmonotoneMemory = 5;
// The watchdog (Chamberlain, Powell, Lemarechal & Pedersen 1982): Newton's full step is taken up to this many
// times in a row without the merit's sufficient decrease, because while contacts change between stick and slip
// the merit at the full step rises though the step is on its way to the new stick/slip set (docs/model.md
// §5.12). If the merit is not below the best iterate's by then, the iterate goes back there and the Armijo search
// decides, so the best merit still decreases monotonically.
constexpr int kWatchdogSteps = 3;
std::vector<Vec3> along(const std::vector<Vec3>& x, double alpha, const std::vector<Vec3>& dx) {
  std::vector<Vec3> out(x.size());
  for (std::size_t p = 0; p < x.size(); ++p) out[p] = x[p] + alpha * dx[p];
  return out;
}
}  // namespace

double Simulation::consistent_velocity_scale(const Eigen::VectorXd& velocity) const {
  double scale = std::max(std::abs(shear_rate_), velocity.size() ? velocity.cwiseAbs().maxCoeff() : 0.0);
  for (std::size_t i = 0; i < a_.size() && external_.size(); ++i)
    scale = std::max(scale, external_.segment<3>(6 * i).norm() / a_[i]);
  return scale;
}

// Newton on F(V, λ) = 0, λ eliminated pair by pair so that each iterate factorizes the one SPD matrix (with
// consistent_jacobian = "full" the rest of the Jacobian is applied by flexible GMRES on that factor). Converged
// when the last update was a full step below newton_tolerance and the residual at the iterate, as a velocity, is
// below newton_tolerance too; the iterate itself is kept, with the system
// linearised about it, so the stress and the springs use the laws' values there. A step that does not
// converge (iterations out, a search that finds no decrease, GMRES short of its tolerance) is redone at half
// the step; after kMaxRetries it stops the run.
bool Simulation::consistent_step(StepReport& report, const Eigen::VectorXd* external) {
  // The predictor: the linearised step about x^n as assemble() built it (docs/model.md §5.1-§5.4), from the last
  // step's velocity.
  solve_into(report);
  if (!report.solve.converged || !velocity_.allFinite()) velocity_ = previous_velocity_;
  report.newton_residuals.clear();
  report.newton_unconverged = true;
  const ConsistentGlobalisation globalisation = scene_.time.consistent_globalisation;
  // Semi-smooth Newton on the merit, fast near the solution; where its search finds no decrease ("switching"),
  // the potential Newton, which always descends, takes over from that iterate until the error is a tenth of where
  // the merit stopped, and hands back.
  std::string failure;
  for (bool from_predictor = true;; from_predictor = false) {
    bool search_failed = false;
    failure = consistent_merit_newton(report, external, from_predictor, search_failed);
    if (!report.newton_unconverged || !search_failed || globalisation == ConsistentGlobalisation::merit) break;
    failure = consistent_potential_newton(report, external, 0.1 * report.newton_residuals.back());
    if (!report.newton_unconverged || !failure.empty()) break;
  }
  if (report.newton_unconverged) {
    // Never kept unconverged: the step is redone from its start at half its length.
    if (report.retries < kMaxRetries) {
      velocity_ = previous_velocity_;
      redo_step_at(report, 0.5 * report.dt);
      return false;
    }
    std::ostringstream os;
    os << "step " << step_ << ", strain " << strain_ << ": the consistent step did not converge (" << failure
       << ", residual " << report.newton_residuals.back() << ") after " << report.retries
       << " halvings of the step, at dt " << report.dt;
    throw DivergenceError(os.str());
  }
  if (shorten_step(report)) return false;
  check_step(report);
  assembler_->accept_consistent(velocity_);
  return true;
}

std::string Simulation::consistent_merit_newton(StepReport& report, const Eigen::VectorXd* external,
                                                bool from_predictor, bool& search_failed) {
  const TimeSection& settings = scene_.time;
  const int max_iterations = settings.newton_iterations > 0 ? settings.newton_iterations : kConsistentIterations;
  const double tolerance = settings.newton_tolerance;
  const bool full = settings.consistent_jacobian == ConsistentJacobian::full;
  Eigen::VectorXd V = velocity_;
  std::vector<Vec3> lambda = from_predictor ? assembler_->assembled_friction(V) : assembler_->spring_forces(V);
  double last_change = std::numeric_limits<double>::infinity();
  std::vector<double> recent;  // merits of the last iterates, for the non-monotone search
  bool full_step = false;
  // The watchdog's base: the iterate of least merit so far, to which relaxed full steps return.
  Eigen::VectorXd best_V;
  std::vector<Vec3> best_lambda;
  double best_merit = std::numeric_limits<double>::infinity();
  int relaxed_left = settings.consistent_watchdog ? kWatchdogSteps : 0;
  bool away_from_best = false;
  std::string failure;
  for (int iteration = 0;; ++iteration) {
    auto t0 = Clock::now();
    assembler_->linearise_consistent(a_, V, lambda, external, settings.augmentation, full);
    const Assembler::ConsistentResidual residual = assembler_->consistent_residual(V, lambda);
    const std::vector<double> diagonal = assembler_->matrix().diagonal();
    const Measured here = measure(*assembler_, residual, diagonal);
    seconds_.assembly += seconds_since(t0);
    const double scale = consistent_velocity_scale(V);
    const double error = scale > 0 ? here.largest / scale : here.largest;
    report.newton_residuals.push_back(error);
    const bool small = error <= tolerance;
    if (iteration > 0 && full_step && last_change <= tolerance * scale && small) {
      report.newton_unconverged = false;
      break;
    }
    if (report.newton_residuals.size() > static_cast<std::size_t>(max_iterations)) {
      failure = "ran out of " + std::to_string(max_iterations) + " iterations";
      break;
    }
    if (here.merit <= (1.0 - 1e-4) * best_merit) {
      best_V = V;
      best_lambda = lambda;
      best_merit = here.merit;
      away_from_best = false;
      relaxed_left = settings.consistent_watchdog ? kWatchdogSteps : 0;
    } else if (away_from_best && relaxed_left == 0) {
      // The relaxed steps found no decrease: back to the best iterate, where the Armijo search decides.
      V = best_V;
      lambda = best_lambda;
      away_from_best = false;
      recent.clear();
      continue;
    }
    // Newton's correction from the linearised system's residual at V, so that the solver's relative tolerance
    // is relative to it (an inexact Newton whose forcing term is that tolerance, not one relative to |b|).
    Eigen::VectorXd product, dV = Eigen::VectorXd::Zero(V.size());
    const auto newton_direction = [&]() {
      apply_system(V, product);
      const Eigen::VectorXd linear_residual = assembler_->rhs() - product;
      dV.setZero();
      report.solve = solve_system(linear_residual, dV, false);
      record_solve(report);
    };
    newton_direction();
    ++report.newton_iterations;
    // With time.consistent_secants (the default), laws that the direction closes far beyond their tangent (an open
    // contact has none) take the secant to where it put them, and the direction is solved again. That direction is
    // not Newton's: where a stiff law's secant overshoots, the search stalls (docs/model.md §5.12).
    if (report.solve.converged && dV.allFinite()) {
      const Eigen::VectorXd predicted = V + dV;
      t0 = Clock::now();
      const bool secants = settings.consistent_secants && assembler_->stiff_secants(V, predicted) > 0;
      if (secants) assembler_->linearise_consistent(a_, V, lambda, external, settings.augmentation, full, &predicted);
      seconds_.assembly += seconds_since(t0);
      if (secants) newton_direction();
    }
    if (!report.solve.converged || !(report.solve.relative_residual <= scene_.solver.residual_limit) ||
        !dV.allFinite()) {
      // Near round-off the linearised residual is noise and its solve cannot meet a relative tolerance.
      if (small) {
        report.newton_unconverged = false;
      } else if (away_from_best) {
        // A relaxed step led where the system cannot be solved: back to the best iterate, without relaxed steps.
        V = best_V;
        lambda = best_lambda;
        away_from_best = false;
        relaxed_left = 0;
        recent.clear();
        continue;
      } else {
        failure = "the linear solve did not converge";
      }
      break;
    }
    velocity_ = V + dV;
    t0 = Clock::now();
    std::vector<Vec3> dlambda = assembler_->friction_update(velocity_);
    for (std::size_t p = 0; p < dlambda.size(); ++p) dlambda[p] -= lambda[p];
    double alpha = 1.0;
    if (here.merit > 0) {
      const auto merit = [&](double step) {
        return measure(*assembler_, assembler_->consistent_residual(V + step * dV, along(lambda, step, dlambda)),
                       diagonal)
            .merit;
      };
      recent.push_back(here.merit);
      if (recent.size() > kNonmonotoneMemory) recent.erase(recent.begin());
      const double reference = *std::max_element(recent.begin(), recent.end());
      if (relaxed_left > 0) {
        const double full_merit = merit(1.0);
        ++report.line_search_evaluations;
        if (std::isfinite(full_merit)) {
          if (!(full_merit <= reference - 2e-4 * here.merit)) {
            --relaxed_left;
            away_from_best = true;
          }
          seconds_.assembly += seconds_since(t0);
          V += dV;
          lambda = along(lambda, 1.0, dlambda);
          last_change = dV.cwiseAbs().maxCoeff();
          full_step = true;
          continue;
        }
      }
      const BacktrackingResult found = backtrack(merit, here.merit, reference);
      report.line_search_evaluations += found.evaluations;
      if (!found.accepted) {
        seconds_.assembly += seconds_since(t0);
        // At round-off the merit can no longer decrease: the iterate is the solution when it already meets
        // the tolerance.
        if (small) {
          report.newton_unconverged = false;
        } else {
          failure = "the line search found no decrease of the merit";
          search_failed = true;
        }
        break;
      }
      alpha = found.step;
    }
    seconds_.assembly += seconds_since(t0);
    V += alpha * dV;
    lambda = along(lambda, alpha, dlambda);
    last_change = alpha * dV.cwiseAbs().maxCoeff();
    full_step = alpha == 1.0;
  }
  velocity_ = V;
  return failure;
}

}  // namespace stribeck
