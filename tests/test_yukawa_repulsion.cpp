// The screened-Coulomb (Yukawa) repulsion of docs/model.md §4.6, the law added as docs/extending.md shows: its
// force and stiffness against the potential, its section read like every other, and the implicit step
// holding a pressed pair at the analytic gap far past the explicit limit.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/interactions.hpp"
#include "engine/simulation.hpp"
#include "io/scene_reader.hpp"
#include "physics/lubrication.hpp"
#include "physics/yukawa_repulsion.hpp"
#include "both_backends.hpp"
#include "test_support.hpp"

using namespace stribeck;

TEST_CASE("Yukawa repulsion: the force is -dU/dr and the stiffness -dF/dh, by finite differences; cut at range",
          "[yukawa]") {
  YukawaParameters p;
  p.strength = 0.02;
  p.length = 0.07;
  for (double ai : {1.0, 1.4})
    for (double h : {0.0, 0.01, 0.05, 0.2, 0.4}) {
      INFO("a_i " << ai << ", h " << h);
      const ForceLaw f = yukawa_repulsion(h, ai, 1.0, p);
      const double eps = 1e-6;
      const double dU = (yukawa_energy(h + eps, ai, 1.0, p) - yukawa_energy(h - eps, ai, 1.0, p)) / (2 * eps);
      CHECK(f.force == Approx(-dU).epsilon(1e-7));
      const double dF = (yukawa_repulsion(h + eps, ai, 1.0, p).force - yukawa_repulsion(h - eps, ai, 1.0, p).force) /
                        (2 * eps);
      CHECK(f.stiffness == Approx(-dF).epsilon(1e-7));
      CHECK(f.stiffness > 0);
    }
  // At contact, r = σ: F = ε (1/λ + 1/σ).
  CHECK(yukawa_repulsion(0.0, 1.0, 1.4, p).force == Approx(0.02 * (1 / 0.07 + 1 / 2.4)).epsilon(1e-14));
  CHECK(yukawa_repulsion(p.range, 1.0, 1.0, p).force == 0.0);
  CHECK(yukawa_repulsion(p.range, 1.0, 1.0, p).stiffness == 0.0);
}

TEST_CASE("[yukawa] is read, resolved and built like the built-in sections, and only when named", "[yukawa][scene]") {
  const Scene off = parse_scene("[particles]\ncount = 10\n", "plain.toml");
  CHECK_FALSE(off.interactions.has("yukawa"));
  for (const auto& c : make_interactions(off)) CHECK(c->name() != "yukawa");

  const Scene on = parse_scene("[particles]\ncount = 10\n[yukawa]\nlength = 0.1\n", "yukawa.toml");
  const YukawaParameters* p = on.interactions.find<YukawaParameters>("yukawa");
  REQUIRE(p);
  CHECK(p->length == 0.1);
  CHECK(p->strength == YukawaParameters{}.strength);
  const auto components = make_interactions(on);
  REQUIRE(components.size() == 1);
  CHECK(components[0]->name() == "yukawa");
  CHECK(components[0]->range(1, 1) == p->range);
  // The resolved scene records the section and reads back to the same values.
  CHECK(on.resolved_toml.find("[yukawa]\nstrength = 0.01\nlength = 0.1\nrange = 0.42\n") != std::string::npos);
  const Scene again = parse_scene(on.resolved_toml, "resolved.toml");
  CHECK(again.resolved_toml == on.resolved_toml);
  // Checked like every key: the range in the message comes from the registration.
  try {
    parse_scene("[particles]\ncount = 10\n[yukawa]\nlength = -1\n", "bad.toml");
    FAIL("a negative screening length was accepted");
  } catch (const SceneError& e) {
    CHECK_THAT(e.what(), Catch::Contains("bad.toml") && Catch::Contains("yukawa.length = -1") &&
                             Catch::Contains("must be > 0"));
  }
}

TEST_CASE("two spheres pressed against the Yukawa barrier settle at the analytic gap at 100x the explicit limit",
          "[yukawa][implicit][petsc]") {
  const SolverBackend backend = STRIBECK_BACKEND();
  INFO(testing::backend_name(backend));
  YukawaParameters p;  // ε = 0.01, λ = 0.05
  const double load = 0.05;
  // F(h) = load by bisection on the monotone law.
  double lo = 0.0, hi = p.range - 1e-9;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (yukawa_repulsion(mid, 1, 1, p).force > load ? lo : hi) = mid;
  }
  const double h_eq = 0.5 * (lo + hi);
  REQUIRE(h_eq > 0.01);
  const double dt_limit = testing::explicit_limit(h_eq, yukawa_repulsion(h_eq, 1, 1, p).stiffness);
  Scene scene;
  scene.interactions.set("lubrication", LubricationParameters{});
  scene.interactions.set("yukawa", p);
  testing::use_backend(scene, backend);
  const testing::PairRun implicit = testing::press_pair(scene, Scheme::implicit, 100 * dt_limit, load, 80);
  INFO(implicit.message);
  REQUIRE_FALSE(implicit.diverged);
  CHECK(implicit.gap == Approx(h_eq).margin(1e-9));
  // And the explicit scheme at that step does not hold it: the limit is real.
  const testing::PairRun explicit_run = testing::press_pair(scene, Scheme::explicit_, 100 * dt_limit, load, 80);
  CHECK(explicit_run.diverged);
}
