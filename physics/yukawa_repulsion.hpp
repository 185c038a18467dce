// Screened-Coulomb (Yukawa) repulsion between the sphere centres (docs/model.md §4.6): the pair potential of
// two like charges in an electrolyte, U(r) = ε σ exp(-(r - σ)/λ) / r with σ = a_i + a_j and λ the Debye length.
// A non-contact force with implicit stiffness -dF/dh > 0, added to Stribeck as docs/extending.md shows: this
// file and physics/yukawa_repulsion.cpp are all it takes.
#pragma once
#include "physics/exponential_repulsion.hpp"  // ForceLaw
#include "physics/pair_interaction.hpp"
#include "physics/predicted_stiffness.hpp"

namespace stribeck {

struct YukawaParameters {
  double strength = 0.01;  // ε: U(σ) = ε, in F_r a
  double length = 0.05;    // λ: the screening (Debye) length, in a
  double range = 0.42;     // surface gap h_end beyond which the force is cut to 0, in a
};

// F = -dU/dr = ε σ e^{-(r-σ)/λ} (1/(λ r) + 1/r²) along n (repulsive), its stiffness -dF/dh =
// ε σ e^{-(r-σ)/λ} (1/(λ² r) + 2/(λ r²) + 2/r³), r = h + σ; zero for h >= range.
ForceLaw yukawa_repulsion(double h, double ai, double aj, const YukawaParameters& p);
// U(r) on the same cut, for the energy checks of the tests.
double yukawa_energy(double h, double ai, double aj, const YukawaParameters& p);

class YukawaRepulsion final : public PairInteraction {
 public:
  explicit YukawaRepulsion(const YukawaParameters& p) : p_(p) {}
  std::string name() const override { return "yukawa"; }
  StressGroup group() const override { return StressGroup::noncontact; }
  double range(double, double) const override { return p_.range; }
  PairResponse evaluate(const PairGeometry& g, const PairKinematics& previous, double dt,
                        PairHistory&) const override {
    const ForceLaw f = yukawa_repulsion(g.h, g.ai, g.aj, p_);
    auto force_at = [&](double h) { return yukawa_repulsion(h, g.ai, g.aj, p_).force; };
    PairResponse r;
    r.normal_force = f.force;
    r.normal_stiffness = predicted_stiffness(force_at, g.h, g.h + dt * previous.normal, f.force, f.stiffness);
    return r;
  }
  // ∫_h^{range} F dh' = U(h) - U(range): U shifted so that the stored energy does not jump at the cut.
  double stored_energy(const PairGeometry& g, const PairResponse&) const override {
    if (g.h >= p_.range) return 0.0;
    YukawaParameters uncut = p_;
    uncut.range = p_.range + 1.0;
    return yukawa_energy(g.h, g.ai, g.aj, p_) - yukawa_energy(p_.range, g.ai, g.aj, uncut);
  }

 private:
  YukawaParameters p_;
};

}  // namespace stribeck
