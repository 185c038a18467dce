// Ball–Melrose pair lubrication as a component (docs/model.md §3). Self drag is not here: it is on every
// diagonal block whether or not lubrication is enabled, and the assembler adds it.
#pragma once
#include "physics/pair_interaction.hpp"

namespace stribeck {

class Lubrication final : public PairInteraction {
 public:
  explicit Lubrication(const LubricationParameters& p) : p_(p) {}
  std::string name() const override { return "lubrication"; }
  StressGroup group() const override { return StressGroup::hydrodynamic; }
  double range(double ai, double aj) const override { return 0.5 * p_.cutoff * (ai + aj); }
  PairResponse evaluate(const PairGeometry& g, const PairKinematics&, double, PairHistory&) const override {
    PairResponse r;
    r.resistance = lubrication_scalars(g.ai, g.aj, g.h, p_);
    r.has_resistance = r.resistance.xa != 0;
    return r;
  }

 private:
  LubricationParameters p_;
};

}  // namespace stribeck
