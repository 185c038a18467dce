// Exponential repulsion as a component: one class, two scene sections ("repulsion" → "dlvo",
// "nondlvo" → "nondlvo"), both non-contact forces with implicit stiffness F/ℓ (docs/model.md §4.1, §5.2).
#pragma once
#include "physics/exponential_repulsion.hpp"
#include "physics/pair_interaction.hpp"
#include "physics/predicted_stiffness.hpp"

namespace stribeck {

class ExponentialRepulsion final : public PairInteraction {
 public:
  ExponentialRepulsion(std::string name, const ExponentialRepulsionParameters& p) : name_(std::move(name)), p_(p) {}
  std::string name() const override { return name_; }
  StressGroup group() const override { return StressGroup::noncontact; }
  double range(double, double) const override { return p_.range; }
  PairResponse evaluate(const PairGeometry& g, const PairKinematics& previous, double dt,
                        PairHistory&) const override {
    const ForceLaw f = exponential_repulsion(g.h, g.ai, g.aj, p_);
    PairResponse r;
    r.normal_force = f.force;
    auto force_at = [&](double h) { return exponential_repulsion(h, g.ai, g.aj, p_).force; };
    r.normal_stiffness = predicted_stiffness(force_at, g.h, g.h + dt * previous.normal, f.force, f.stiffness);
    return r;
  }
  double stored_energy(const PairGeometry& g, const PairResponse&) const override {
    return exponential_repulsion_energy(g.h, g.ai, g.aj, p_);
  }

 private:
  std::string name_;
  ExponentialRepulsionParameters p_;
};

}  // namespace stribeck
