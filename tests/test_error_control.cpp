// Error-controlled time steps (time.tolerance, docs/model.md §5.13) on a problem with a known solution: two
// spheres pushed apart by the exponential repulsion against Stokes drag alone, dh/dt = 2 F0 e^{−(h−h0)/ℓ},
// so h(t) = h0 + ℓ ln(e^{(h_s−h0)/ℓ} + 2 F0 t / ℓ). The error at a fixed time must follow the tolerance.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/simulation.hpp"
#include "physics/repulsion.hpp"
#include "both_backends.hpp"
#include "test_support.hpp"

using namespace stribeck;

namespace {

struct Relaxation {
  double error = 0;  // |h − h_exact| at time T
  long steps = 0;
  int rejections = 0;
};

Relaxation relax(double tolerance, double end_time, SolverBackend backend) {
  Scene scene;  // drag only: no lubrication
  testing::use_backend(scene, backend);
  const ExponentialRepulsionParameters law;  // F0 = 1, ℓ = 0.04, h0 = 0.02
  scene.interactions.set("repulsion", law);
  scene.time.tolerance = tolerance;
  const double h_start = 0.03;
  Simulation sim(scene, testing::two_spheres(h_start));
  sim.set_shear_rate(0.0);
  auto gap = [&] { return sim.positions()[1].x() - sim.positions()[0].x() - 2.0; };
  Relaxation out;
  double t_before = 0, h_before = gap();
  while (sim.time() < end_time) {
    t_before = sim.time();
    h_before = gap();
    const StepReport r = sim.step();
    out.rejections += r.error_rejections;
    ++out.steps;
  }
  // Backward Euler's own continuous extension between two steps is the straight line.
  const double h = h_before + (gap() - h_before) * (end_time - t_before) / (sim.time() - t_before);
  const double exact =
      law.onset + law.length * std::log(std::exp((h_start - law.onset) / law.length) + 2 * law.force * end_time / law.length);
  out.error = std::abs(h - exact);
  return out;
}

}  // namespace

TEST_CASE("error-controlled steps: the error at a fixed time follows the tolerance over three decades",
          "[error-control][petsc]") {
  const SolverBackend backend = STRIBECK_BACKEND();
  INFO(testing::backend_name(backend));
  const double end_time = 0.05;
  std::vector<double> per_tolerance;
  for (double tolerance : {3e-2, 3e-3, 3e-4, 3e-5}) {
    const Relaxation r = relax(tolerance, end_time, backend);
    INFO("tolerance " << tolerance << ": error " << r.error << ", " << r.steps << " steps, " << r.rejections
                      << " redone");
    // The documented bound (docs/model.md §5.13): every kept step's error estimate is below
    // kErrorRejectRatio τ dt, so on this contracting problem the drift stays below kErrorRejectRatio τ T.
    CHECK(r.error <= Simulation::kErrorRejectRatio * tolerance * end_time);
    per_tolerance.push_back(r.error / tolerance);
  }
  // Proportional to τ within a factor 3: a control of the absolute error per step would give error ∝ √τ here,
  // a factor 30 over the three decades.
  const auto [lo, hi] = std::minmax_element(per_tolerance.begin(), per_tolerance.end());
  INFO("error / tolerance from " << *lo << " to " << *hi);
  CHECK(*hi <= 3 * *lo);
}
