// van der Waals attraction as a component: explicit, non-contact (docs/model.md §4.2, §5.2).
#pragma once
#include "physics/contact_laws.hpp"
#include "physics/pair_interaction.hpp"

namespace stribeck {

class VanDerWaalsAttraction final : public PairInteraction {
 public:
  explicit VanDerWaalsAttraction(const VanDerWaalsParameters& p) : p_(p) {}
  std::string name() const override { return "vdw"; }
  StressGroup group() const override { return StressGroup::noncontact; }
  double range(double, double) const override { return p_.range; }
  PairResponse evaluate(const PairGeometry& g, const PairKinematics&, double, PairHistory&) const override {
    PairResponse r;
    r.normal_force = van_der_waals(g.h, p_).force;
    r.explicit_stiffness = -van_der_waals_derivative(g.h, p_);
    return r;
  }
  double stored_energy(const PairGeometry& g, const PairResponse&) const override {
    return van_der_waals_energy(g.h, p_);
  }

 private:
  VanDerWaalsParameters p_;
};

}  // namespace stribeck
