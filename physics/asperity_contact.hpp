// Rough-asperity contact (docs/model.md §4.3–§4.5, §5.4): Hertz (or linear) normal force with implicit stiffness, a
// tangential spring with history, and a Coulomb limit whose μ follows a friction law.
#pragma once
#include "physics/contact_laws.hpp"
#include "physics/friction_law.hpp"
#include "physics/pair_interaction.hpp"

namespace stribeck {

// The [contact] section of a scene: the normal law's and the friction law's parameters, flat (kn, delta_c,
// friction, mu, ...), and the asperity scale and tangential spring.
struct AsperityContactParameters : NormalContactParameters, FrictionParameters {
  double asperity_height = 0.01;  // h_r: contact for h <= h_r, deformation δ = h_r - h
  double kt = 0.0;                // tangential spring stiffness; 0 = k_n / δ_c (docs/model.md §4.4, a choice)
  double spring_stiffness() const { return kt > 0 ? kt : kn / delta_c; }
};

class AsperityContact final : public PairInteraction {
 public:
  explicit AsperityContact(const AsperityContactParameters& p) : p_(p), kt_(p.spring_stiffness()) {}
  std::string name() const override { return "contact"; }
  StressGroup group() const override { return StressGroup::contact; }
  double range(double, double) const override { return p_.asperity_height; }
  bool has_history() const override { return true; }
  PairResponse evaluate(const PairGeometry& g, const PairKinematics& previous, double dt,
                        ContactHistory& history) const override;
  bool advance(const PairGeometry& g, const PairKinematics& solved, double dt, const PairResponse& r,
               ContactHistory& history) const override;
  double spring_stiffness() const override { return kt_; }
  CoulombLimit coulomb_limit(const PairGeometry& at) const override;
  const AsperityContactParameters& parameters() const { return p_; }

 private:
  AsperityContactParameters p_;
  double kt_;
};

}  // namespace stribeck
