// The hard-case suite (ctest -L stability; docs/stability.md): stiff, dense cases at a long step
// (time.max_displacement = 10⁻², with the settings README.md recommends for each regime), checked against a
// resolved step (10⁻³) on paired windows from common states (tests/hard_case.hpp). Every condition compares
// runs of this test run, never one chaotic trajectory against a recorded number.
#include <catch2/catch.hpp>

#include "tests/hard_case.hpp"

using namespace stribeck;
using namespace stribeck::hard;

namespace {

// The box sets N: 11 a holds about 120 particles at φ = 0.57, small enough that the label fits its time budget
// of 45 minutes on two cores (docs/stability.md gives the measured duration).
const std::string kBox = "particles.box=11";
const std::vector<std::string> kSoftLong = {"time.max_displacement=0.01", "time.newton_iterations=2"};
const std::vector<std::string> kStiffLong = {"time.max_displacement=0.01", "time.newton_iterations=2",
                                             "time.fixed_point_passes=1"};

void require_all(const CaseSpec& spec) {
  const CaseResult result = run_case(spec);
  const std::vector<Condition> conditions = judge(result, 0.01);
  print(result, conditions);
  for (const Condition& c : conditions) {
    INFO(spec.name << ": " << c.what << ": " << c.measured);
    CHECK(c.pass);
  }
}

CaseSpec s1(double rate, double tolerance) {
  CaseSpec s;
  s.name = "S1 φ = 0.57 log decay, k_n = 1e3, γ̂ = " + fmt(rate);
  s.scene_file = "paper/phi057_log_decay.toml";
  s.state = {kBox, "flow.shear_rate=" + fmt(rate)};
  s.long_step = kSoftLong;
  s.eta_tolerance = tolerance;
  return s;
}

}  // namespace

TEST_CASE("S1 φ = 0.57 log decay at γ̂ = 50: the long step matches the resolved one", "[stability]") {
  require_all(s1(50, 0.05));
}

TEST_CASE("S1 φ = 0.57 log decay at γ̂ = 0.3: the long step matches the resolved one", "[stability]") {
  require_all(s1(0.3, 0.10));
}

TEST_CASE("S2 φ = 0.44 constant μ = 1 linear k_n = 1e4 at γ̂ = 10: the long step matches the resolved one",
          "[stability]") {
  // φ = 0.44, not 0.55: in this box resolved runs (10⁻³) of the state stop on the 0.1 overlap limit at φ = 0.48
  // (strain 1.29), η_r drifts 31 % between strain 1–1.5 and 1.5–2 at 0.46, and 2.5 % at 0.44 (docs/stability.md,
  // "S2").
  CaseSpec s;
  s.name = "S2 φ = 0.44 μ = 1, linear k_n = 1e4, γ̂ = 10";
  s.scene_file = "paper/phi057_log_decay.toml";
  s.state = {kBox, "particles.volume_fraction=0.44", "contact.normal=linear", "contact.kn=1e4",
             "contact.friction=constant", "contact.mu=1", "flow.shear_rate=10"};
  s.long_step = kStiffLong;
  s.eta_tolerance = 0.10;
  require_all(s);
}

TEST_CASE("S3 φ = 0.62 frictionless k_n = 1e4 at γ̂ = 1: the long step matches the resolved one", "[stability]") {
  CaseSpec s;
  s.name = "S3 φ = 0.62 frictionless, k_n = 1e4, γ̂ = 1";
  s.scene_file = "frictionless.toml";
  // min_gap 0.01 = h_r: the generator cannot open every gap to the default 0.02 at φ = 0.62 in this box.
  s.state = {kBox, "particles.volume_fraction=0.62", "particles.min_gap=0.01", "contact.kn=1e4", "flow.shear_rate=1"};
  s.long_step = kStiffLong;
  s.eta_tolerance = 0.05;
  require_all(s);
}

TEST_CASE("S5 k_n = 1e5 φ = 0.57 log decay at γ̂ = 10: the long step matches the resolved one within 10 %",
          "[stability]") {
  CaseSpec s;
  s.name = "S5 φ = 0.57 log decay, k_n = 1e5, γ̂ = 10";
  s.scene_file = "paper/phi057_log_decay.toml";
  s.state = {kBox, "contact.kn=1e5", "flow.shear_rate=10"};
  s.long_step = kStiffLong;
  s.eta_tolerance = 0.10;
  // The resolved step at this stiffness is 1e-4: the default 1e-3 is 15 % low in η_r (docs/step-targets.md).
  s.resolved_step = {"time.max_displacement=1e-4"};
  // One strain unit and three windows, not two and four: at k_n = 1e5 the long step takes about 3200 steps per
  // strain, and the full protocol alone took 14 of the label's 45 minutes.
  s.strain = 1.0;
  s.window_starts = {0.4, 0.6, 0.8};
  require_all(s);
}
