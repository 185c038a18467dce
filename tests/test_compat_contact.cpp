// LF-DEM's contact options of [contact] (docs/model.md §4.7) against their formulas: springs scaled with the
// mean radius, and the normal dashpot that replaces the lubrication squeeze term in contact.
#include <catch2/catch.hpp>

#include "engine/interactions.hpp"
#include "io/scene_reader.hpp"
#include "physics/asperity_contact.hpp"
#include "physics/lubrication.hpp"
#include "physics/resistance_functions.hpp"

using namespace stribeck;
using Catch::Matchers::Contains;

namespace {

PairGeometry pair_at(double h, double ai = 1.0, double aj = 1.4) {
  PairGeometry g;
  g.ai = ai;
  g.aj = aj;
  g.n = Vec3(1, 0, 0);
  g.r = ai + aj + h;
  g.d = g.r * g.n;
  g.h = h;
  return g;
}

AsperityContactParameters lfdem_contact() {
  AsperityContactParameters p;
  p.normal = NormalLaw::linear;
  p.kn = 100;
  p.kt = 50;
  p.asperity_height = 0;
  p.delta_c = 0;
  p.friction = FrictionLaw::constant;
  p.mu = 1;
  return p;
}

std::string scene_error(const std::string& text) {
  try {
    parse_scene(text, "t.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("radius-scaled springs: F_n = kn ā δ, F_t = kt ā ξ_t", "[contact]") {
  AsperityContactParameters p = lfdem_contact();
  p.radius_scaled = true;
  const AsperityContact contact(p);
  const PairGeometry g = pair_at(-0.01);  // δ = 0.01, ā = 1.2
  PairHistory history;
  PairResponse r = contact.evaluate(g, PairKinematics{}, 1e-4, history);
  CHECK(r.normal_force == Approx(100 * 1.2 * 0.01).epsilon(1e-14));
  CHECK(r.normal_stiffness == Approx(100 * 1.2).epsilon(1e-14));
  TangentialSpring spring = TangentialSpring::of(history);
  spring.spring = Vec3(0, 1e-3, 0);
  spring.store(history);
  r = contact.evaluate(g, PairKinematics{}, 1e-4, history);
  CHECK(r.tangential_stiffness == Approx(50 * 1.2).epsilon(1e-14));
  CHECK(r.tangential_force.y() == Approx(50 * 1.2 * 1e-3).epsilon(1e-14));
  // Equal spheres of radius 1 are unscaled; unscaled springs ignore the radii.
  CHECK(contact.evaluate(pair_at(-0.01, 1.0, 1.0), PairKinematics{}, 1e-4, history).normal_force == Approx(1.0));
  p.radius_scaled = false;
  CHECK(AsperityContact(p).evaluate(g, PairKinematics{}, 1e-4, history).normal_force == Approx(1.0).epsilon(1e-14));
  // The Coulomb limit is μ times the scaled force.
  p.radius_scaled = true;
  CHECK(AsperityContact(p).coulomb_limit(g).limit == Approx(1.2).epsilon(1e-14));
}

TEST_CASE("the contact dashpot: ζ = a_i g_XA(λ) 4 kn τ as a stiffness ζ/dt, in contact only", "[contact]") {
  AsperityContactParameters p = lfdem_contact();
  p.dashpot_relaxation_time = 1e-3;
  const double zeta = 1.0 * g_xa(1.4) * 4 * 100 * 1e-3;
  CHECK(p.dashpot_resistance(1.0, 1.4) == Approx(zeta).epsilon(1e-15));
  CHECK(p.dashpot_resistance(1.0, 1.0) == Approx(100 * 1e-3).epsilon(1e-15));  // k_n τ for equal unit spheres
  const AsperityContact contact(p);
  PairHistory history;
  const double dt = 1e-4;
  const PairResponse in = contact.evaluate(pair_at(-0.01), PairKinematics{}, dt, history);
  CHECK(in.normal_force == Approx(1.0).epsilon(1e-14));  // no force of its own at x^n
  CHECK(in.normal_stiffness == Approx(100 + zeta / dt).epsilon(1e-14));
  const PairResponse out = contact.evaluate(pair_at(0.01), PairKinematics{}, dt, history);
  CHECK(out.normal_stiffness == 0);
  // The end-of-step force F - dt k b·V with b·V the separation rate: the dashpot's part is -ζ b·V.
  const double rate = -0.5;
  CHECK(in.normal_force - dt * in.normal_stiffness * rate == Approx(1.0 - dt * 100 * rate - zeta * rate).epsilon(1e-13));
}

TEST_CASE("with the dashpot, lubrication drops its squeeze term in contact and keeps the rest", "[contact]") {
  const std::string text = "[particles]\ncount = 10\n[lubrication]\n[contact]\nnormal = \"linear\"\nkt = 50\n"
                           "friction = \"constant\"\nasperity_height = 0.01\n";
  for (const bool dashpot : {false, true}) {
    const Scene scene = parse_scene(text + (dashpot ? "dashpot_relaxation_time = 1e-3\n" : ""), "t.toml");
    const auto components = make_interactions(scene);
    const PairInteraction* lubrication = nullptr;
    for (const auto& c : components)
      if (c->name() == "lubrication") lubrication = c.get();
    REQUIRE(lubrication);
    PairHistory h;
    const LubricationParameters lp;
    const LubricationScalars in_contact = lubrication_scalars(1.0, 1.4, 0.005, lp);
    const PairResponse r = lubrication->evaluate(pair_at(0.005), PairKinematics{}, 1e-4, h);
    CHECK(r.has_resistance);
    CHECK(r.resistance.xa == (dashpot ? 0.0 : in_contact.xa));
    CHECK(r.resistance.ya == in_contact.ya);
    CHECK(r.resistance.yc_ij == in_contact.yc_ij);
    // Out of contact (h > h_r) lubrication is whole.
    CHECK(lubrication->evaluate(pair_at(0.02), PairKinematics{}, 1e-4, h).resistance.xa ==
          lubrication_scalars(1.0, 1.4, 0.02, lp).xa);
  }
}

TEST_CASE("the LF-DEM contact keys are read, written and refused like the others", "[contact][scene]") {
  const std::string base = "[particles]\ncount = 10\n[contact]\nnormal = \"linear\"\nkt = 50\nfriction = \"constant\"\n"
                           "asperity_height = 0\n";
  const Scene s = parse_scene(base + "radius_scaled = true\ndashpot_relaxation_time = 1e-3\n", "t.toml");
  const auto* k = s.interactions.find<AsperityContactParameters>("contact");
  CHECK(k->radius_scaled);
  CHECK(k->dashpot_relaxation_time == 1e-3);
  CHECK_THAT(s.resolved_toml, Contains("radius_scaled = true\ndashpot_relaxation_time = 0.001\n"));
  CHECK(parse_scene(s.resolved_toml, "r.toml").resolved_toml == s.resolved_toml);
  CHECK_THAT(parse_scene("[particles]\ncount = 10\n[contact]\n", "t.toml").resolved_toml,
             Contains("radius_scaled = false\ndashpot_relaxation_time = 0.0\n"));
  CHECK_THAT(scene_error("[particles]\ncount = 10\n[contact]\nradius_scaled = true\n"),
             Contains("t.toml: contact.radius_scaled = true") && Contains("contact.normal = \"linear\""));
  CHECK_THAT(scene_error(base + "dashpot_relaxation_time = -1\n"),
             Contains("contact.dashpot_relaxation_time = -1") && Contains("must be >= 0"));
  CHECK_THAT(scene_error(base + "dashpot_relaxation_time = 1e-3\n[time]\nnewton_iterations = 2\n"),
             Contains("t.toml: contact.dashpot_relaxation_time = 0.001") && Contains("time.newton_iterations = 2"));
  CHECK_THAT(scene_error(base + "radius_scaled = true\n[time]\ncontact_step = \"consistent\"\n"),
             Contains("contact.radius_scaled = true: not with time.contact_step"));
}
