// docs/model.md §4: every force law against its formula and a finite difference, junctions included;
// every friction law at chosen points, and the clamps.
#include <catch2/catch.hpp>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"
#include "physics/van_der_waals_attraction.hpp"
#include "physics/contact_laws.hpp"
#include "physics/exponential_repulsion.hpp"
#include "physics/friction_law.hpp"

using namespace stribeck;

namespace {
template <class F>
double central_difference(F f, double x, double eps) {
  return (f(x + eps) - f(x - eps)) / (2 * eps);
}
}  // namespace

TEST_CASE("Hertz and linear normal laws: formula and dF/dδ", "[force-laws]") {
  NormalContactParameters hertz;  // k_n = 1000, δ_c = 5e-4
  for (double delta : {1e-6, 1e-5, 5e-4, 2e-3}) {
    const ForceLaw f = normal_contact_force(delta, hertz);
    CHECK(f.force == Approx(1000 * std::pow(delta / 5e-4, 1.5)).epsilon(1e-13));
    const double fd = central_difference([&](double d) { return normal_contact_force(d, hertz).force; }, delta, delta * 1e-5);
    CHECK(f.stiffness == Approx(fd).epsilon(1e-7));
  }
  CHECK(normal_contact_force(0.0, hertz).force == 0.0);
  CHECK(normal_contact_force(-1e-3, hertz).stiffness == 0.0);
  NormalContactParameters linear;
  linear.normal = NormalLaw::linear;
  linear.kn = 5e4;
  CHECK(normal_contact_force(2e-3, linear).force == Approx(100.0).epsilon(1e-14));
  CHECK(normal_contact_force(2e-3, linear).stiffness == 5e4);
}

TEST_CASE("non-DLVO repulsion: plateau F_R below h_r, exponential on (h_r, 2h_r), zero beyond", "[force-laws]") {
  ExponentialRepulsionParameters p;
  p.force = 10;
  p.length = 1e-3;
  p.onset = 0.01;
  p.range = 0.02;
  CHECK(exponential_repulsion(0.005, 1, 1, p).force == 10.0);
  CHECK(exponential_repulsion(0.01, 1, 1, p).force == 10.0);
  CHECK(exponential_repulsion(0.0105, 1, 1, p).force == Approx(10 * std::exp(-0.5)).epsilon(1e-12));
  CHECK(exponential_repulsion(0.0199, 1, 1, p).force == Approx(10 * std::exp(-9.9)).epsilon(1e-10));
  CHECK(exponential_repulsion(0.02, 1, 1, p).force == 0.0);
  const double h = 0.0123;
  const double fd = -central_difference([&](double x) { return exponential_repulsion(x, 1, 1, p).force; }, h, 1e-8);
  CHECK(exponential_repulsion(h, 1, 1, p).stiffness == Approx(fd).epsilon(1e-6));
}

TEST_CASE("van der Waals: -F_A/((h-h_r)²+ε), cut at its range, explicit", "[force-laws]") {
  VanDerWaalsParameters p;  // F_A = 1e-3, ε = 0.01, h_r = 0.01, range 0.42
  CHECK(van_der_waals(0.01, p).force == Approx(-0.1).epsilon(1e-14));
  CHECK(van_der_waals(0.11, p).force == Approx(-1e-3 / 0.02).epsilon(1e-14));
  CHECK(van_der_waals(0.42, p).force == 0.0);
  CHECK(van_der_waals(0.2, p).stiffness == 0.0);
  for (double h : {-0.005, 0.0, 0.05, 0.3}) {
    const double fd = central_difference([&](double x) { return van_der_waals(x, p).force; }, h, 1e-7);
    CHECK(van_der_waals_derivative(h, p) == Approx(fd).epsilon(1e-6));
  }
}

TEST_CASE("friction laws at chosen points and the [0, 1] clamp", "[friction]") {
  FrictionParameters p;
  p.friction = FrictionLaw::log_decay;
  CHECK(friction_coefficient(p, 0.1, 0.5) == Approx(-std::log(0.1) / 3 - 0.2).epsilon(1e-14));  // 0.5675
  CHECK(friction_coefficient_unclamped(p, 1.0, 0.5) == Approx(-0.2));
  CHECK(friction_coefficient(p, 1.0, 0.5) == 0.0);    // clamped from -0.2
  CHECK(friction_coefficient(p, 1e-3, 0.9) == 1.0);   // clamped from 2.10
  CHECK(friction_coefficient(p, 0.0, 1.0) == 1.0);    // divergent at X → 0

  p.friction = FrictionLaw::brizmer;
  const double z = 0.27 * std::pow(100.0, 0.35);
  CHECK(friction_coefficient(p, 100.0, 0.0) == Approx(0.27 / std::tanh(z)).epsilon(1e-14));  // 0.3087
  CHECK(friction_coefficient_unclamped(p, 1.0, 0.0) == Approx(0.27 / std::tanh(0.27)).epsilon(1e-14));
  CHECK(friction_coefficient(p, 1.0, 0.0) == 1.0);  // 1.024 clamped

  p.friction = FrictionLaw::exponential;
  CHECK(friction_coefficient(p, 0.0, 0.5) == Approx(1 - std::exp(-0.5)).epsilon(1e-14));
  CHECK(friction_coefficient(p, 0.0, 0.0) == 0.0);
  CHECK(friction_coefficient(p, 0.0, -0.3) == 0.0);  // base spheres overlapping: λ_c clamped to 0
  CHECK(friction_coefficient(p, 0.0, 0.999) == Approx(1 - std::exp(-0.998001 / 0.001)).epsilon(1e-12));

  p.friction = FrictionLaw::constant;
  p.mu = 0.4;
  CHECK(friction_coefficient(p, 123.0, 0.2) == 0.4);
  p.mu = 3.0;
  CHECK(friction_coefficient(p, 1.0, 0.2) == 1.0);
  p.mu_max = 5.0;
  CHECK(friction_coefficient(p, 1.0, 0.2) == 3.0);
  p.friction = FrictionLaw::none;
  CHECK(friction_coefficient(p, 1.0, 0.2) == 0.0);
}
