// The energy budget observable (engine/energy_budget.hpp) on two spheres, against closed forms.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/energy_budget.hpp"
#include "assembly/pair_block.hpp"
#include "engine/simulation.hpp"
#include "physics/lubrication.hpp"
#include "physics/repulsion.hpp"

using namespace stribeck;

namespace {

Configuration two_spheres(const Vec3& separation) {
  Configuration c;
  c.box = Vec3(40, 40, 40);
  c.positions = {Vec3(20, 20, 20), Vec3(20, 20, 20) + separation};
  c.radii = {1.0, 1.0};
  return c;
}

}  // namespace

// Two unit spheres pressed into a linear asperity contact, with Stokes drag only and no flow: each moves at
// u = k δ, so δ(t) decays and the drag dissipates 2 (k δ)². Backward Euler is exact here in closed form:
// δ_{n+1} = δ_n/(1 + 2k dt), and its dissipation over a step is the stored energy released divided by 1 + k dt.
TEST_CASE("energy budget: a relaxing contact's stored energy, drag and their balance match the closed forms",
          "[energy]") {
  const double k = 100, delta0 = 0.005, dt = 1e-4, h_r = 0.01;
  Scene scene;
  scene.interactions.set("contact", AsperityContactParameters{});
  contact_section(scene)->normal = NormalLaw::linear;
  contact_section(scene)->kn = k;
  contact_section(scene)->friction = FrictionLaw::none;
  scene.time.dt = dt;
  Simulation sim(scene, two_spheres(Vec3(2 + h_r - delta0, 0, 0)));
  sim.set_shear_rate(0.0);
  double delta = delta0, dissipated = 0, first_energy = 0;
  const int steps = 200;
  for (int n = 0; n < steps; ++n) {
    sim.step();
    const EnergyRates e = energy_rates(sim.assembler(), sim.velocity(), sim.radii(), sim.stress(), sim.box().volume(), 0.0);
    const double energy = stored_energy(sim.assembler());  // at the start of this step
    CHECK(energy == Approx(0.5 * k * delta * delta).epsilon(1e-9));
    if (n == 0) first_energy = energy;
    delta /= 1 + 2 * k * dt;
    CHECK(e.drag == Approx(2 * k * k * delta * delta).epsilon(1e-9));
    CHECK(e.normal == Approx(-e.drag).epsilon(1e-9));  // what the contact releases, the drag dissipates
    CHECK(e.input == 0);
    CHECK(std::abs(e.imbalance()) <= 1e-12 * e.drag);
    dissipated += e.drag * dt;
  }
  const double released = first_energy - 0.5 * k * delta * delta;
  CHECK(dissipated == Approx(released / (1 + k * dt)).epsilon(1e-9));
}

// A sheared pair in a compressing orientation, lubrication and a frictionless Hertz contact: the shear power
// σ_xy γ̇ V leaves as solvent, drag and lubrication dissipation and as power into the contact, exactly (to the
// solve's round-off) for the forces the step balanced.
TEST_CASE("energy budget: the shear power of a sheared pair splits exactly into dissipation and stored power",
          "[energy]") {
  Scene scene;
  scene.interactions.set("lubrication", LubricationParameters{});
  scene.interactions.set("repulsion", ExponentialRepulsionParameters{});
  scene.interactions.set("contact", AsperityContactParameters{});
  contact_section(scene)->friction = FrictionLaw::none;
  scene.time.dt = 1e-3;
  scene.flow.shear_rate = 1.0;
  const double r = 2.005;
  Simulation sim(scene, two_spheres(r / std::sqrt(2.0) * Vec3(-1, 1, 0)));
  for (int n = 0; n < 100; ++n) {
    sim.step();
    const EnergyRates e = energy_rates(sim.assembler(), sim.velocity(), sim.radii(), sim.stress(), sim.box().volume(), 1.0);
    INFO("step " << n << ": input " << e.input << ", lubrication " << e.lubrication << ", normal " << e.normal);
    CHECK(e.solvent == Approx(sim.box().volume() / (6 * 3.14159265358979323846)));
    CHECK(e.lubrication > 0);
    CHECK(std::abs(e.imbalance()) <= 1e-9 * e.input);
  }
}

// With friction the split holds to the lever arm of the tangential force (the stress uses the centre distance,
// the torques the radii), and a sliding contact's slip work rate is its friction force on i times the slip
// velocity w of j's contact point relative to i's (docs/model.md §4.4): F_t · w.
TEST_CASE("energy budget: a sheared frictional pair's slip work is F_t · w, and the split holds to the lever arm",
          "[energy]") {
  Scene scene;
  scene.interactions.set("lubrication", LubricationParameters{});
  scene.interactions.set("repulsion", ExponentialRepulsionParameters{});
  scene.interactions.set("contact", AsperityContactParameters{});
  contact_section(scene)->friction = FrictionLaw::constant;
  contact_section(scene)->mu = 0.01;
  scene.time.dt = 1e-3;
  scene.flow.shear_rate = 1.0;
  Simulation sim(scene, two_spheres(2.0099 / std::sqrt(2.0) * Vec3(-1, 1, 0)));
  long sliding = 0;
  for (int n = 0; n < 300; ++n) {
    sim.step();
    const EnergyRates e = energy_rates(sim.assembler(), sim.velocity(), sim.radii(), sim.stress(), sim.box().volume(), 1.0);
    const Assembler& a = sim.assembler();
    // The offset's bound: γ̇/2 |r − (a_i + a_j)| |F_t|, and F_t · w of the sliding contacts.
    double lever = 0, slip = 0;
    long negative = 0;
    for (std::size_t p = 0; p < a.pair_count(); ++p)
      for (std::size_t c = 0; c < a.components().size(); ++c) {
        const Vec3 ft = a.end_of_step_force(c, p, sim.velocity(), Assembler::ForcePart::tangential).head<3>();
        lever += 0.5 * std::abs(a.geometry(p).h) * ft.norm();
        const PairResponse& r = a.response(c, p);
        if (r.has_resistance || r.tangential_stiffness > 0 || ft.squaredNorm() == 0) continue;
        const Vector12 v = a.gather(p, sim.velocity()) + affine_velocity(a.geometry(p).d, 1.0);
        const double power = ft.dot(pair_kinematics(a.geometry(p), v).tangential);
        slip += power;
        negative += power < 0;
      }
    INFO("step " << n << ": input " << e.input << ", slip " << e.slip << ", spring " << e.spring << ", imbalance "
                 << e.imbalance());
    CHECK(e.slip == Approx(slip).margin(1e-12 * e.input));
    CHECK(e.negative_slips == negative);
    CHECK(std::abs(e.imbalance()) <= 1e-9 * e.input + 1.000001 * lever);
    sliding += e.sliding_contacts;
  }
  CHECK(sliding > 0);
}
