// docs/model.md §4.1, §5: the exponential repulsion law, its stiffness, and the implicit scheme's stability.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "assembly/pair_block.hpp"
#include "engine/simulation.hpp"
#include "physics/exponential_repulsion.hpp"
#include "both_backends.hpp"
#include "test_support.hpp"

using namespace stribeck;

TEST_CASE("exponential repulsion: formula, plateau, cut-off and stiffness against finite differences", "[repulsion]") {
  ExponentialRepulsionParameters p;  // DLVO defaults: F0 = 1, ℓ = 0.04, h0 = 0.02, h_end = 0.42
  for (double h : {0.021, 0.05, 0.1, 0.3, 0.41}) {
    const ForceLaw f = exponential_repulsion(h, 1.0, 1.4, p);
    CHECK(f.force == Approx(std::exp(-(h - 0.02) / 0.04)).epsilon(1e-14));
    const double eps = 1e-7;
    const double fd = -(exponential_repulsion(h + eps, 1, 1.4, p).force - exponential_repulsion(h - eps, 1, 1.4, p).force) /
                      (2 * eps);
    CHECK(f.stiffness == Approx(fd).epsilon(1e-6));
  }
  // Junctions: flat at and below h0 (no stiffness), zero at and beyond h_end.
  CHECK(exponential_repulsion(0.02, 1, 1, p).force == Approx(1.0));
  CHECK(exponential_repulsion(0.02, 1, 1, p).stiffness == 0.0);
  CHECK(exponential_repulsion(-0.01, 1, 1, p).force == Approx(1.0));
  CHECK(exponential_repulsion(0.02 + 1e-12, 1, 1, p).force == Approx(1.0).epsilon(1e-9));
  CHECK(exponential_repulsion(0.42, 1, 1, p).force == 0.0);
  // Derjaguin factor 2 a_i a_j/(a_i + a_j).
  p.derjaguin = true;
  CHECK(exponential_repulsion(0.05, 1.0, 1.4, p).force == Approx(2 * 1.4 / 2.4 * std::exp(-0.75)).epsilon(1e-14));
}

TEST_CASE("two spheres under a load settle at the analytic gap at 100x the explicit limit", "[repulsion][implicit][petsc]") {
  const SolverBackend backend = STRIBECK_BACKEND();
  INFO(testing::backend_name(backend));
  const double load = 0.3;
  const double h_eq = 0.02 + 0.04 * std::log(1.0 / load);  // F0 exp(-(h-h0)/ℓ) = load
  const double dt_limit = testing::explicit_limit(h_eq, load / 0.04);
  INFO("explicit stability limit dt = " << dt_limit);

  // Below the limit the explicit scheme finds the same equilibrium: the limit is where we think it is.
  using testing::press_pair;
  Scene scene = testing::lubrication_repulsion_scene();
  testing::use_backend(scene, backend);
  const testing::PairRun slow = press_pair(scene, Scheme::explicit_, 0.5 * dt_limit, load, 400);
  REQUIRE_FALSE(slow.diverged);
  CHECK(slow.gap == Approx(h_eq).margin(1e-6));

  const testing::PairRun implicit = press_pair(scene, Scheme::implicit, 100 * dt_limit, load, 60);
  INFO(implicit.message);
  REQUIRE_FALSE(implicit.diverged);
  CHECK(implicit.gap == Approx(h_eq).margin(1e-9));

  const testing::PairRun explicit_run = press_pair(scene, Scheme::explicit_, 100 * dt_limit, load, 60);
  CHECK(explicit_run.diverged);
}

// The step-to-step velocity correlation of StepReport (a run-time sign of an unresolved stiff mode): with
// dt k/R between 1 and 2 the explicit step stays stable but overshoots the equilibrium every step, so the
// symmetric pair's velocity (u, -u) changes sign each step and the correlation is -1 exactly. The implicit
// step at 100x the limit, started inside the equilibrium gap, approaches it monotonically, +1: the law is
// convex, so its tangent at x^n lies below it and each linearised step stops short of h_eq.
TEST_CASE("velocity correlation: -1 for an overshooting explicit step, +1 for the implicit one", "[repulsion][implicit]") {
  const double load = 0.3;
  const double h_eq = 0.02 + 0.04 * std::log(1.0 / load);
  const double dt_limit = testing::explicit_limit(h_eq, load / 0.04);
  const Scene scene = testing::lubrication_repulsion_scene();
  auto correlations = [&](Scheme scheme, double dt, int steps) {
    const testing::PairRun run = testing::press_pair(scene, scheme, dt, load, steps, h_eq - 2e-3);
    REQUIRE_FALSE(run.diverged);
    return run.velocity_correlations;
  };
  const std::vector<double> overshooting = correlations(Scheme::explicit_, 0.75 * dt_limit, 12);
  CHECK(overshooting[0] == 1.0);  // no previous step
  for (std::size_t k = 1; k < overshooting.size(); ++k) {
    INFO("explicit step " << k);
    CHECK(overshooting[k] == Approx(-1.0).margin(1e-12));
  }
  const std::vector<double> implicit = correlations(Scheme::implicit, 100 * dt_limit, 4);
  for (std::size_t k = 1; k < implicit.size(); ++k) {
    INFO("implicit step " << k);
    CHECK(implicit[k] == Approx(1.0).margin(1e-12));
  }
}
