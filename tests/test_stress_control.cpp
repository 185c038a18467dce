// Stress control: the rate follows from the linear response so that the end-of-step shear
// stress equals the target every step, and a steady state reproduces the rate-controlled flow curve.
#include <catch2/catch.hpp>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "engine/block_average.hpp"
#include "engine/simulation.hpp"
#include "test_support.hpp"

using namespace stribeck;

namespace {
constexpr double kPi = 3.14159265358979323846;

Configuration small_suspension() {
  ConfigurationRequest r;
  r.count = 80;
  r.volume_fraction = 0.45;
  r.seed = 12;
  return generate_configuration(r);
}

Scene base_scene() {
  Scene s = testing::lubrication_repulsion_scene();
  s.time.max_displacement = 1e-2;
  s.flow.shear_rate = 0.1;
  return s;
}

// Runs to `strain`, returning the shear stress (rate control) or the rate (stress control) of each step
// after `from`, weighted by strain increment through equal-strain resampling by the caller's averaging.
std::vector<double> series(Simulation& sim, double from, double strain, bool want_rate) {
  std::vector<double> out;
  while (sim.strain() < strain) {
    sim.step();
    if (sim.strain() < from) continue;
    out.push_back(want_rate ? sim.shear_rate() : sim.stress().total()(0, 1));
  }
  return out;
}
}  // namespace

TEST_CASE("stress control: measured σ_xy equals the target to 1e-8 every step", "[stress-control]") {
  Scene scene = base_scene();
  scene.flow.control = FlowControl::stress;
  scene.flow.stress = 2.0;  // σ_xy / σ0
  Simulation sim(scene, small_suspension());
  for (int k = 0; k < 200; ++k) {
    sim.step();
    const double sigma = sim.stress().total()(0, 1) * 6 * kPi;
    REQUIRE(sigma == Approx(2.0).epsilon(1e-8));
    REQUIRE(sim.shear_rate() > 0);
  }
}

TEST_CASE("stress control at the stress of a rate-controlled run recovers its rate", "[stress-control]") {
  // Rate control at γ̂ = 0.1 gives a mean stress; stress control at that stress must give γ̂ = 0.1 back,
  // within the two runs' combined statistical error (3 standard errors).
  Scene rate_scene = base_scene();
  Simulation by_rate(rate_scene, small_suspension());
  const MeanError stress = block_average(series(by_rate, 1.0, 6.0, false));
  Scene stress_scene = base_scene();
  stress_scene.flow.control = FlowControl::stress;
  stress_scene.flow.stress = stress.mean * 6 * kPi;
  Simulation by_stress(stress_scene, small_suspension());
  const MeanError rate = block_average(series(by_stress, 1.0, 6.0, true));
  // Propagate the stress error into a rate error with the local slope σ ∝ γ̇ (η_r nearly constant here).
  const double combined = std::hypot(rate.error, 0.1 * stress.error / stress.mean);
  INFO("rate-controlled stress " << stress.mean << " ± " << stress.error << "; stress-controlled rate " << rate.mean
                                 << " ± " << rate.error);
  CHECK(std::abs(rate.mean - 0.1) <= 3 * combined);
}

// Under stress control the rate changes with every solve, so the step is no minimum of one potential and the
// Newton line search does not apply: exact Newton falls back to halving, and the target still holds.
TEST_CASE("stress control with exact Newton: no line search, the target stress every step", "[stress-control][newton]") {
  Scene scene = base_scene();
  scene.flow.control = FlowControl::stress;
  scene.flow.stress = 50.0;
  scene.interactions.set("contact", AsperityContactParameters{});
  scene.time.newton_geometry = NewtonGeometry::exact;
  scene.time.newton_iterations = 40;
  scene.time.newton_tolerance = 1e-4;
  REQUIRE(scene.time.newton_damping == NewtonDamping::line_search);
  Simulation sim(scene, small_suspension());
  int newton = 0;
  for (int k = 0; k < 50; ++k) {
    const StepReport report = sim.step();
    newton += report.newton_iterations;
    CHECK(report.line_search_evaluations == 0);
    REQUIRE(sim.stress().total()(0, 1) * 6 * kPi == Approx(50.0).epsilon(1e-8));
  }
  CHECK(newton > 0);
}
