// Small helpers shared by the test files.
#pragma once

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <string>
#include <vector>

#include "assembly/pair_block.hpp"
#include "engine/interactions.hpp"
#include "engine/simulation.hpp"
#include "physics/asperity_contact.hpp"
#include "core/vec.hpp"
#include "core/scene.hpp"
#include "physics/contact_laws.hpp"

namespace stribeck::testing {

// The asperity contact's state of pair p, read from its history slots; none when no component keeps a history.
inline std::optional<TangentialSpring> contact_history(const Assembler& a, std::size_t p) {
  for (std::size_t c = 0; c < a.components().size(); ++c)
    if (const PairHistory* h = a.history(c, p)) return TangentialSpring::of(*h);
  return std::nullopt;
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

// A scene with lubrication and DLVO repulsion at their defaults.
inline Scene lubrication_repulsion_scene() {
  Scene s;
  s.interactions.set("lubrication", LubricationParameters{});
  s.interactions.set("repulsion", ExponentialRepulsionParameters{});
  return s;
}

struct PairRun {
  bool diverged = false;
  std::string message;
  double gap = 0;
  std::vector<double> velocity_correlations;  // StepReport::velocity_correlation of every step taken
};

// Two unit spheres on the x axis, surface gap `gap0`, pushed together by ±load, no shear, fixed dt.
inline PairRun press_pair(Scene scene, Scheme scheme, double dt, double load, int steps, double gap0 = 0.1) {
  scene.time.scheme = scheme;
  scene.time.dt = dt;
  // These runs probe the explicit scheme's own behaviour on both sides of its limit (docs/model.md §5.9).
  scene.time.explicit_past_limit = true;
  Configuration c;
  c.box = Vec3(40, 40, 40);
  c.positions = {Vec3(10, 20, 20), Vec3(12 + gap0, 20, 20)};
  c.radii = {1.0, 1.0};
  Simulation sim(scene, c);
  sim.set_shear_rate(0.0);
  sim.set_external_forces({Vec3(load, 0, 0), Vec3(-load, 0, 0)});
  PairRun out;
  try {
    for (int k = 0; k < steps; ++k) out.velocity_correlations.push_back(sim.step().velocity_correlation);
  } catch (const DivergenceError& e) {
    out.diverged = true;
    out.message = e.what();
  }
  out.gap = sim.box().separation(sim.positions()[0], sim.positions()[1]).d.norm() - 2.0;
  return out;
}

// R = Stokes drag + lubrication of two unit spheres on the x axis at gap h.
inline Matrix12 two_sphere_resistance(double h) {
  Matrix12 R = resistance_block(Vec3(1, 0, 0), lubrication_scalars(1.0, 1.0, h, LubricationParameters{}));
  for (int k = 0; k < 12; ++k) R(k, k) += (k % 6) < 3 ? 1.0 : 4.0 / 3.0;
  return R;
}

// Explicit Euler on R V = F(x) is stable while dt < 2 / λ_max(R⁻¹K), K = k b bᵀ, R = two_sphere_resistance(h).
inline double explicit_limit(double h, double stiffness) {
  const Vec3 n(1, 0, 0);
  const Matrix12 R = two_sphere_resistance(h);
  const Vector12 b = normal_operator(n);
  const Matrix12 K = stiffness * b * b.transpose();
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix12> eig(K, R);
  return 2.0 / eig.eigenvalues().maxCoeff();
}

// A generated configuration (seed 17) under a Lees–Edwards offset, its neighbour list and the system
// [R + dt K] V' = b assembled for lubrication + DLVO at γ̂ = 0.1 before the first step.
struct AssembledSystem {
  Configuration config;
  LeesEdwardsBox box;
  std::vector<InteractionPtr> components;
  std::unique_ptr<Assembler> assembler;
  NeighbourList list;
  AssembledSystem(double phi, int n, double offset, double dt)
      : config(generate_configuration([&] {
          ConfigurationRequest r;
          r.count = n;
          r.volume_fraction = phi;
          r.seed = 17;
          return r;
        }())),
        box(config.box),
        components(make_interactions(lubrication_repulsion_scene())),
        list([this](double ai, double aj) { return interaction_range(components, ai, aj); }, 0.3) {
    box.set_offset(offset);
    std::vector<const PairInteraction*> raw;
    for (auto& c : components) raw.push_back(c.get());
    assembler = std::make_unique<Assembler>(raw);
    list.build(box, config.positions, config.radii);
    assembler->set_pairs(n, list.pairs(), true);
    assembler->update_geometry(box, config.positions, config.radii);
    AssemblyParameters p;
    p.shear_rate = 0.1;
    p.dt = dt;
    const Eigen::VectorXd previous = Eigen::VectorXd::Zero(6 * n);
    assembler->assemble(p, config.radii, previous, nullptr);
  }
};

// Lubrication and an asperity contact with friction law `law`.
inline Scene contact_scene(FrictionLaw law, double mu = 0.5) {
  Scene s;
  s.interactions.set("lubrication", LubricationParameters{});
  s.interactions.set("contact", AsperityContactParameters{});
  contact_section(s)->friction = law;
  contact_section(s)->mu = mu;
  return s;
}

// Index of the asperity-contact component among the simulation's components.
inline std::size_t contact_index(const Simulation& sim) {
  const auto& c = sim.assembler().components();
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c[k]->name() == "contact") return k;
  throw std::logic_error("no contact component");
}

// Loads on the two spheres of two_spheres(): a squeeze along x, a shear along ±y, and torques that cancel
// the contact's torque a n × F_t, so that the pair sticks (a static equilibrium) or slips, but cannot roll.
inline Eigen::VectorXd squeeze_and_shear(double normal_load, double tangential_load) {
  Eigen::VectorXd load = Eigen::VectorXd::Zero(12);
  load.segment<3>(0) = Vec3(normal_load, tangential_load, 0);
  load.segment<3>(3) = Vec3(0, 0, tangential_load);
  load.segment<3>(6) = Vec3(-normal_load, -tangential_load, 0);
  load.segment<3>(9) = Vec3(0, 0, tangential_load);
  return load;
}

// Two unit spheres on the x axis with surface gap `gap`, in a box large enough to keep images away.
inline Configuration two_spheres(double gap) {
  Configuration c;
  c.box = Vec3(40, 40, 40);
  c.positions = {Vec3(10, 20, 20), Vec3(12 + gap, 20, 20)};
  c.radii = {1.0, 1.0};
  return c;
}

// One step of two k_n-stiff spheres pressed together by ±load along x and sheared by ∓shear along y, starting at
// the Hertz deformation of the load, at the scene's fixed dt (tests/test_contact.cpp, "a contact slid across
// in one step"): the force the step balanced along the end-of-step direction, and the law at the positions
// the step produced.
struct SlidContactStep {
  StepReport report;
  Vec3 x0, x1;
  double balanced = 0, at_positions = 0, slid = 0, misalignment = 0;
};

inline SlidContactStep slide_contact_one_step(const Scene& scene, double load, double shear) {
  const NormalContactParameters hertz{NormalLaw::hertz, contact_section(scene)->kn, contact_section(scene)->delta_c};
  const double delta_eq = contact_section(scene)->delta_c * std::pow(load / contact_section(scene)->kn, 2.0 / 3.0);
  Simulation sim(scene, two_spheres(contact_section(scene)->asperity_height - delta_eq));
  sim.set_shear_rate(0.0);
  Eigen::VectorXd push = Eigen::VectorXd::Zero(12);
  push.segment<3>(0) = Vec3(load, -shear, 0);
  push.segment<3>(6) = Vec3(-load, shear, 0);
  sim.set_external_load(push);
  SlidContactStep out;
  out.report = sim.step();
  out.x0 = sim.positions()[0];
  out.x1 = sim.positions()[1];
  const Vec3 d = sim.box().separation(out.x0, out.x1).d;
  const Vector12 f =
      sim.assembler().end_of_step_force(contact_index(sim), 0, sim.velocity(), Assembler::ForcePart::normal);
  out.balanced = f.segment<3>(6).dot(d.normalized());
  out.at_positions = normal_contact_force(contact_section(scene)->asperity_height - (d.norm() - 2.0), hertz).force;
  out.slid = std::abs(d.y());
  out.misalignment = f.segment<3>(6).normalized().cross(d.normalized()).norm();
  return out;
}

}  // namespace stribeck::testing
