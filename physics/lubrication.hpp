// Ball–Melrose pair lubrication as a component (docs/model.md §3). Self drag is not here: it is on every
// diagonal block whether or not lubrication is enabled, and the assembler adds it.
#pragma once
#include <limits>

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
    // A contact dashpot takes the squeeze term's place in contact (docs/model.md §4.7); the rest stays.
    if (g.h < squeeze_replaced_below_) r.resistance.xa = 0;
    return r;
  }
  // Below this gap (the asperity height of a [contact] with a dashpot) the squeeze term X^A is left out.
  void replace_squeeze_below(double h) { squeeze_replaced_below_ = h; }

 private:
  LubricationParameters p_;
  double squeeze_replaced_below_ = -std::numeric_limits<double>::infinity();
};

}  // namespace stribeck
