// Implicit sliding (time.sliding = "implicit", docs/model.md §5.7): the Coulomb force of a
// sliding contact follows the implicit normal force, a non-symmetric coupling solved by flexible GMRES
// preconditioned with the SPD factor. Checked: the Krylov solver on a system where the fixed-point
// iteration diverges, the force balance and the Coulomb law at the end of a coupled step, and the step it
// allows at k_n = 1e5 against explicit μF_n.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "run/initial_configuration.hpp"
#include "io/scene_reader.hpp"
#include "solver/flexible_gmres.hpp"
#include "both_backends.hpp"
#include "test_support.hpp"

using namespace stribeck;

TEST_CASE("flexible GMRES solves SPD + rank-3 non-symmetric where the fixed point diverges", "[gmres]") {
  const int n = 40, k = 3;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = g(rng);
    return m;
  };
  const Eigen::MatrixXd B = random(n, n);
  const Eigen::MatrixXd A = B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd C = 40.0 * random(n, k) * random(k, n);  // scaled so that ρ(A⁻¹C) > 1
  const Eigen::LLT<Eigen::MatrixXd> factor(A);
  const Eigen::VectorXd exact = random(n, 1), b = (A + C) * exact;
  const double rho = (factor.solve(C)).eigenvalues().cwiseAbs().maxCoeff();
  INFO("spectral radius of A⁻¹C: " << rho);
  REQUIRE(rho > 1.5);  // Picard x ← A⁻¹(b - C x) diverges on this system

  const LinearMap apply = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = (A + C) * in; };
  SECTION("with the exact factor it converges in at most rank(C) + 1 iterations") {
    const LinearMap exact_inverse = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = factor.solve(in); };
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const GmresResult r = flexible_gmres(apply, exact_inverse, b, x, 1e-12, 100);
    CHECK(r.converged);
    CHECK(r.iterations <= k + 1);
    CHECK(r.relative_residual <= 1e-12);
    CHECK((x - exact).norm() <= 1e-9 * exact.norm());
  }
  SECTION("with a preconditioner that changes every call (an inexact inner solve) it still converges") {
    std::normal_distribution<double> noise(0.0, 1e-2);
    const LinearMap inexact = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) {
      out = factor.solve(in);
      for (int i = 0; i < n; ++i) out(i) *= 1.0 + noise(rng);
    };
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const GmresResult r = flexible_gmres(apply, inexact, b, x, 1e-12, 200, 10);
    CHECK(r.converged);
    CHECK((x - exact).norm() <= 1e-9 * exact.norm());
  }
}

TEST_CASE("a coupled sliding step balances forces with |F_t| = μ F_n at the end of the step",
          "[contact][friction][gmres][petsc]") {
  const SolverBackend backend = STRIBECK_BACKEND();
  INFO(testing::backend_name(backend));
  const double mu = 0.5;
  // Newton re-linearisation moves the normal law to the iterate's gap; the coupled Coulomb force must move
  // with it, or |F_t| = μF_n fails after the first iteration.
  struct Variant {
    SlidingScheme scheme;
    int newton_iterations;
  };
  for (const Variant variant : {Variant{SlidingScheme::implicit_normal_force, 0},
                                Variant{SlidingScheme::implicit_normal_force, 2},
                                Variant{SlidingScheme::explicit_normal_force, 0}}) {
    const SlidingScheme scheme = variant.scheme;
    Scene scene = testing::contact_scene(FrictionLaw::constant, mu);
    testing::use_backend(scene, backend);
    scene.time.sliding = scheme;
    scene.time.newton_iterations = variant.newton_iterations;
    scene.time.dt = 1e-3;
    Simulation sim(scene, testing::two_spheres(0.005));
    sim.set_shear_rate(0.0);
    const std::size_t c = testing::contact_index(sim);
    double worst_balance = 0, worst_coulomb = 0;
    int sliding_steps = 0;
    for (int step = 0; step < 150; ++step) {
      // A squeeze that grows every step, so F_n changes within each step, and a tangential load above μF_n.
      const double normal_load = 10.0 + 0.5 * step, tangential_load = 0.8 * normal_load;
      const Eigen::VectorXd load = testing::squeeze_and_shear(normal_load, tangential_load);
      sim.set_external_load(load);
      const bool sliding_at_start = testing::contact_history(sim.assembler(), 0) && testing::contact_history(sim.assembler(), 0)->sliding;
      sim.step();
      const Assembler& a = sim.assembler();
      const Eigen::VectorXd& v = sim.velocity();
      // Force balance of the solved step from the end-of-step forces (an independent path from the matrix):
      // drag a U and (4/3) a³ Ω, every component's pair force, and the load.
      Vector12 total = load;
      total.segment<3>(0) -= v.segment<3>(0);
      total.segment<3>(3) -= 4.0 / 3.0 * v.segment<3>(3);
      total.segment<3>(6) -= v.segment<3>(6);
      total.segment<3>(9) -= 4.0 / 3.0 * v.segment<3>(9);
      for (std::size_t k = 0; k < a.components().size(); ++k) total += a.end_of_step_force(k, 0, v);
      worst_balance = std::max(worst_balance, total.norm() / load.norm());
      // Sliding through the step: the contact must also be closed at x^n (a contact that opened at the end of
      // the last step and closes again within this one has no spring and no friction in it).
      if (!sliding_at_start || !testing::contact_history(a, 0)->in_contact) continue;
      ++sliding_steps;
      // F_n is the normal law's force, which Newton puts along the end-of-step direction, not n at x^n.
      const double fn = a.end_of_step_force(c, 0, v, Assembler::ForcePart::normal).segment<3>(6).norm();
      const double ft = a.end_of_step_force(c, 0, v, Assembler::ForcePart::tangential).segment<3>(6).norm();
      worst_coulomb = std::max(worst_coulomb, std::abs(ft / (mu * fn) - 1.0));
    }
    INFO((scheme == SlidingScheme::implicit_normal_force ? "implicit" : "explicit")
         << " sliding, " << variant.newton_iterations << " Newton iterations: worst force imbalance " << worst_balance
         << ", worst | |F_t|/(μF_n) - 1 | " << worst_coulomb
         << " over " << sliding_steps << " sliding steps");
    REQUIRE(sliding_steps >= 40);  // the contact alternates between stick and slip as the load grows
    CHECK(worst_balance < 1e-8);
    if (scheme == SlidingScheme::implicit_normal_force) {
      CHECK(worst_coulomb < 1e-9);
    } else {
      CHECK(worst_coulomb > 1e-4);  // explicit μF_n lags the normal force by one step
    }
  }
}

namespace {
// The end-of-step check of one step of a many-body state: the Coulomb law |F_t| = μF_n of every contact
// that slid through the step, with F_n the normal force of the same step (the two-sphere test above checks
// the force balance from the end-of-step forces).
struct CoupledStep {
  double worst_coulomb = 0;   // | |F_t|/(μF_n) - 1 | over sliding contacts
  std::size_t sliding_contacts = 0;
  double residual = 0;        // of the coupled solve (A + C) V' = b
};

CoupledStep check_coupled_step(Simulation& sim, double mu) {
  const StepReport report = sim.step();
  CoupledStep out;
  out.residual = report.solve.relative_residual;
  const Eigen::VectorXd& v = sim.velocity();
  const Assembler& a = sim.assembler();
  const std::size_t contact = testing::contact_index(sim);
  for (std::size_t p = 0; p < a.pair_count(); ++p) {
    // The contacts the step solved as sliding: their response carries dF_t/dF_n = μŝ (docs/model.md §5.7).
    const PairResponse& r = a.response(contact, p);
    if (!(r.normal_stiffness > 0 && r.tangential_per_normal.squaredNorm() > 0)) continue;
    ++out.sliding_contacts;
    const double fn = a.end_of_step_force(contact, p, v, Assembler::ForcePart::normal).segment<3>(6).norm();
    const double ft = a.end_of_step_force(contact, p, v, Assembler::ForcePart::tangential).segment<3>(6).norm();
    if (fn > 0) out.worst_coulomb = std::max(out.worst_coulomb, std::abs(ft / (mu * fn) - 1.0));
  }
  return out;
}
}  // namespace

// What implicit sliding guarantees on a many-body state, step by step: the coupled system is solved, and
// every contact that slides through the step carries |F_t| = μF_n with the normal force of that same step.
// The state is the sheared φ = 0.57 configuration of tests/data at k_n = 1e5, μ = 0.5, γ̂ = 10, dt = 2e-5.
// Only per-step properties are asserted: whether a 100-step run at this dt survives depends on round-off
// (docs/known-problems.md, "Implicit sliding at a fixed long step"), so no run's survival, overlap or step
// count is.
TEST_CASE("on a sheared k_n = 1e5 state every implicit-sliding step has |F_t| = μF_n with that step's F_n",
          "[contact][friction][gmres]") {
  const std::string data = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/phi057_kn1e5_sheared.txt";
  const double mu = 0.5;
  const Scene scene = read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/paper/phi057_log_decay.toml",
                                 {"particles.configuration=" + data, "flow.shear_rate=10", "contact.kn=1e5",
                                  "contact.friction=constant", "contact.mu=0.5", "time.dt=2e-5",
                                  "time.sliding=implicit", "flow.strain=1", "flow.steady_from=0"});
  Simulation sim(scene, initial_configuration(scene));
  double worst_coulomb = 0, worst_residual = 0;
  std::size_t sliding_contacts = 0;
  // Three steps create the contacts and their sliding states (the stored file carries positions only);
  // the next three are checked.
  for (int k = 0; k < 3; ++k) sim.step();
  for (int k = 0; k < 3; ++k) {
    const CoupledStep c = check_coupled_step(sim, mu);
    worst_coulomb = std::max(worst_coulomb, c.worst_coulomb);
    worst_residual = std::max(worst_residual, c.residual);
    sliding_contacts += c.sliding_contacts;
  }
  INFO(sliding_contacts << " sliding contact-steps, worst | |F_t|/(μF_n) - 1 | " << worst_coulomb
                        << ", worst residual " << worst_residual);
  REQUIRE(sliding_contacts >= 30);
  CHECK(worst_residual <= 1e-9);
  CHECK(worst_coulomb < 1e-8);
}

// Every solve of a step obeys the adaptive step control, including the Newton iterations and fixed-point
// passes that follow the first solve: a pass that finds a faster motion (a contact changing state) redoes the
// step at the dt that motion calls for. Before, such a pass went unchecked and implicit sliding with two
// passes stopped at step 5 with "particle 44 moved 0.72 in one step".
TEST_CASE("Newton iterations and fixed-point passes that find a faster motion shorten the step", "[contact][friction][gmres]") {
  const std::string data = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/phi057_kn1e5_sheared.txt";
  const double max_displacement = 0.01;
  for (const std::vector<std::string>& variant :
       {std::vector<std::string>{"time.sliding=implicit", "time.fixed_point_passes=2"},
        std::vector<std::string>{"time.newton_iterations=2", "time.fixed_point_passes=1"}}) {
    std::vector<std::string> overrides = {"particles.configuration=" + data, "flow.shear_rate=10", "contact.kn=1e5",
                                          "time.max_displacement=0.01", "flow.strain=1", "flow.steady_from=0"};
    overrides.insert(overrides.end(), variant.begin(), variant.end());
    INFO(variant[0] << ", " << variant[1]);
    const Scene scene = read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/paper/phi057_log_decay.toml", overrides);
    Simulation sim(scene, initial_configuration(scene));
    int redone = 0;
    for (int k = 0; k < 30; ++k) {
      StepReport report;
      REQUIRE_NOTHROW(report = sim.step());
      redone += report.retries > 0;
      double fastest = sim.shear_rate();
      for (std::size_t i = 0; i < sim.positions().size(); ++i)
        fastest = std::max(fastest, sim.velocity().segment<3>(6 * i).norm());
      INFO("step " << k << ", dt " << report.dt << ", retries " << report.retries);
      if (report.retries < Simulation::kMaxRetries)
        CHECK(report.dt * fastest <= Simulation::kRetryFactor * max_displacement * (1 + 1e-12));
    }
    CHECK(redone > 0);  // the state is stiff enough that some steps are redone
  }
}
