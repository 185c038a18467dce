// The hard-case checker (tests/hard_case.hpp) must be able to fail: on made-up runs it passes a long step
// identical to its reference and rejects one whose overlap, η_r or oscillation is off; and a long step the
// scheme cannot take (the explicit scheme at 10⁻²) is reported as a runaway with its diagnostic.
#include <catch2/catch.hpp>

#include "engine/interactions.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"

#include "tests/hard_case.hpp"

using namespace stribeck;
using namespace stribeck::hard;

namespace {

Series made_up(int steps, double dt, double eta, double overlap, long reversals) {
  Series s;
  for (int k = 0; k < steps; ++k) {
    StepRecord r;
    r.strain = k * dt;
    r.dt = dt;
    r.eta = eta;
    r.overlap = overlap * (1 + 0.1 * (k % 7));
    r.particles = 100;
    r.reversals = reversals;
    r.contact_number = 4;
    r.sliding_fraction = 0.2;
    s.steps.push_back(r);
  }
  s.end_strain = steps * dt;
  s.input = 1;
  s.dissipation = 1;
  s.time = 1;
  return s;
}

// Long windows of `steps` steps against resolved windows ten times finer.
CaseResult made_up_case(double eta_factor, double overlap_factor, long reversals) {
  CaseResult c;
  c.spec.name = "made up";
  c.spec.newton = false;
  c.long_run = made_up(100, 1e-3, 10, 0.002, 0);
  for (int w = 0; w < 3; ++w) {
    c.resolved_windows.push_back(made_up(1000, 1e-4, 10, 0.002, 1));
    c.long_windows.push_back(made_up(100, 1e-3, 10 * eta_factor, 0.002 * overlap_factor, reversals));
  }
  return c;
}

bool passes(const std::vector<Condition>& conditions, const std::string& number) {
  for (const Condition& c : conditions)
    if (c.what.rfind(number, 0) == 0) return c.pass;
  FAIL("no condition " << number);
  return false;
}

}  // namespace

TEST_CASE("hard-case checker: a long step equal to its reference passes and a wrong one is rejected", "[hard-case]") {
  const auto same = judge(made_up_case(1.0, 1.0, 1), 0.01);
  for (const char* k : {"1", "2", "3", "4", "5", "6", "7"}) CHECK(passes(same, k));
  CHECK_FALSE(passes(judge(made_up_case(1.0, 1.6, 1), 0.01), "3"));   // overlap 1.6× the reference
  CHECK_FALSE(passes(judge(made_up_case(1.0, 6.0, 1), 0.01), "3"));   // and beyond h_r
  CHECK_FALSE(passes(judge(made_up_case(1.06, 1.0, 1), 0.01), "4"));  // η_r 6 % off at 5 %
  CHECK_FALSE(passes(judge(made_up_case(1.0, 1.0, 6), 0.01), "6"));   // 6 % reversals against 1 %
  CaseResult slow = made_up_case(1.0, 1.0, 1);
  slow.long_run = made_up(500, 2e-4, 10, 0.002, 0);  // half the resolved steps per strain
  CHECK_FALSE(passes(judge(slow, 0.01), "7"));
  CaseResult unbalanced = made_up_case(1.0, 1.0, 1);
  unbalanced.long_run.dissipation = 0.97;
  CHECK_FALSE(passes(judge(unbalanced, 0.01), "5"));
  CaseResult off_balance = made_up_case(1.0, 1.0, 1);
  off_balance.long_run.steps[10].residual = 2e-6;
  CHECK_FALSE(passes(judge(off_balance, 0.01), "1"));
}

// Condition 1's measure on two spheres pressed into a Hertz contact at a long fixed step: exact-geometry
// Newton converged balances the end-of-step forces far below 10⁻⁶ of the force scale; the linearised step,
// whose forces are those of the straight-line tangent, does not.
static double pressed_residual(bool exact_newton) {
  Scene scene;
  scene.interactions.set("contact", AsperityContactParameters{});
  contact_section(scene)->friction = FrictionLaw::none;
  scene.time.dt = 1e-3;
  if (exact_newton) {
    scene.time.newton_iterations = 40;
    scene.time.newton_tolerance = 1e-12;
    scene.time.newton_geometry = NewtonGeometry::exact;
  }
  Configuration c;
  c.box = Vec3(40, 40, 40);
  c.positions = {Vec3(10, 20, 20), Vec3(12.0105, 20, 20)};
  c.radii = {1.0, 1.0};
  Simulation sim(scene, c);
  sim.set_shear_rate(0.0);
  sim.set_external_forces({Vec3(50, 0, 0), Vec3(-50, 0, 0)});
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    sim.step();
    worst = std::max(worst, end_of_step_residual(sim));
  }
  return worst;
}

TEST_CASE("hard-case checker: the force-balance measure is met by converged exact Newton and not by the tangent",
          "[hard-case]") {
  const double exact = pressed_residual(true), linearised = pressed_residual(false);
  INFO("exact Newton " << exact << ", linearised " << linearised);
  CHECK(exact <= 1e-9);
  CHECK(linearised > 1e-6);
}

// The failure on purpose, on a real run: the explicit scheme at the long step stops at its stability limit
// (docs/model.md §5.9), and the checker reports that as a runaway, with the stop's diagnostic.
TEST_CASE("hard-case checker: the explicit scheme at the long step is rejected as a runaway", "[stability]") {
  CaseSpec s;
  s.name = "S1 at γ̂ = 50 with the explicit scheme (must fail)";
  s.scene_file = "paper/phi057_log_decay.toml";
  s.state = {"particles.box=11", "flow.shear_rate=50"};
  s.long_step = {"time.max_displacement=0.01", "time.scheme=explicit"};
  s.newton = false;
  const CaseResult result = run_case(s);
  const auto conditions = judge(result, 0.01);
  print(result, conditions);
  CHECK(result.long_run.diverged);
  CHECK_THAT(result.long_run.diagnostic, Catch::Matchers::Contains("stability limit"));
  CHECK_FALSE(passes(conditions, "2"));
}
