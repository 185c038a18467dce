// time.retry_failed_steps: a failed step is redone from its start at half the step, and the step it then
// takes is the step the scheme takes at that size.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "engine/simulation.hpp"
#include "test_support.hpp"

using namespace stribeck;
using testing::contact_scene;
using testing::two_spheres;

namespace {

// A unit sphere far from the other one (no pair force): its Stokes drag is 1, so a force F moves it by F dt.
struct FreeSphereStep {
  bool diverged = false;
  StepReport report;
  double moved = 0;
};

FreeSphereStep pull_free_sphere(double force, bool retry) {
  Scene scene;
  scene.interactions.set("lubrication", LubricationParameters{});
  scene.time.dt = 1.0;
  scene.time.retry_failed_steps = retry;
  Simulation sim(scene, two_spheres(20.0));
  sim.set_shear_rate(0.0);
  sim.set_external_forces({Vec3(force, 0, 0), Vec3(0, 0, 0)});
  FreeSphereStep out;
  try {
    out.report = sim.step();
  } catch (const DivergenceError&) {
    out.diverged = true;
    return out;
  }
  out.moved = sim.positions()[0].x() - 10.0;
  return out;
}

}  // namespace

TEST_CASE("a step past the divergence limit is halved until it moves at most half a radius",
          "[step][retry]") {
  // F dt = 1.6 a: halved twice, the step moves 0.4 a ≤ 0.5 a.
  const FreeSphereStep retried = pull_free_sphere(1.6, true);
  REQUIRE_FALSE(retried.diverged);
  CHECK(retried.report.retries == 2);
  CHECK(retried.report.dt == 0.25);
  CHECK(retried.moved == Approx(0.4).epsilon(1e-12));
  // Without the option the same step is a divergence, as before.
  CHECK(pull_free_sphere(1.6, false).diverged);
  // Beyond kMaxRetries halvings (F dt = 100 a needs 8) the step still stops with the divergence diagnostic.
  REQUIRE(100.0 / std::pow(2.0, Simulation::kMaxRetries) > 0.5);
  CHECK(pull_free_sphere(100.0, true).diverged);
}

// The slid-contact step of tests/test_contact.cpp (k_n = 10⁵, exact Newton): with the iteration cap set
// between what the half step and the full step need, the full step runs Newton out. Retried, it must become
// exactly the half step: converged, with the balanced force equal to the law at the end positions.
TEST_CASE("a step whose Newton ran out is redone as the converged half step", "[step][retry][newton]") {
  Scene scene = contact_scene(FrictionLaw::none);
  contact_section(scene)->kn = 1e5;
  scene.time.newton_tolerance = 1e-12;
  scene.time.newton_geometry = NewtonGeometry::exact;
  const double dt = 1e-3, load = 10.0, shear = 5.0;
  auto one_step = [&](double step, int cap, bool retry) {
    scene.time.dt = step;
    scene.time.retry_failed_steps = retry;
    scene.time.newton_iterations = cap;
    return testing::slide_contact_one_step(scene, load, shear);
  };
  using Outcome = testing::SlidContactStep;
  const int full = one_step(dt, 40, false).report.newton_iterations;
  const int half = one_step(0.5 * dt, 40, false).report.newton_iterations;
  INFO("Newton iterations: " << full << " at dt, " << half << " at dt/2");
  REQUIRE(half < full);
  REQUIRE(one_step(dt, half, false).report.newton_unconverged);

  const Outcome direct = one_step(0.5 * dt, half, false), retried = one_step(dt, half, true);
  CHECK_FALSE(retried.report.newton_unconverged);
  CHECK(retried.report.retries == 1);
  CHECK(retried.report.dt == 0.5 * dt);
  CHECK((retried.x0 - direct.x0).norm() < 1e-14);
  CHECK((retried.x1 - direct.x1).norm() < 1e-14);
  CHECK(retried.at_positions == Approx(retried.balanced).epsilon(1e-6));
}
