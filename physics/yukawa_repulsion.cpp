#include "physics/yukawa_repulsion.hpp"

#include <cmath>

#include "physics/interaction_registry.hpp"

namespace stribeck {

ForceLaw yukawa_repulsion(double h, double ai, double aj, const YukawaParameters& p) {
  ForceLaw f;
  if (h >= p.range) return f;
  const double sigma = ai + aj;
  // Deep overlaps are for the contact law to resolve; r stays positive so the law stays finite.
  const double r = std::max(h + sigma, 0.5 * sigma);
  const double lam = p.length;
  const double e = p.strength * sigma * std::exp(-(r - sigma) / lam);
  f.force = e * (1.0 / (lam * r) + 1.0 / (r * r));
  f.stiffness = r > 0.5 * sigma ? e * (1.0 / (lam * lam * r) + 2.0 / (lam * r * r) + 2.0 / (r * r * r)) : 0.0;
  return f;
}

double yukawa_energy(double h, double ai, double aj, const YukawaParameters& p) {
  if (h >= p.range) return 0.0;
  const double sigma = ai + aj;
  const double r = h + sigma;
  return p.strength * sigma * std::exp(-(r - sigma) / p.length) / r;
}

// ------------------------------------------------------------------------------------------------
// The [yukawa] section: off unless a scene names it.
namespace {

InteractionEntry yukawa_entry() {
  using Y = YukawaParameters;
  InteractionEntry e;
  e.position = 35;  // after the exponential repulsions in the resolved scene
  e.section.name = "yukawa";
  e.section.defaults = Y{};
  e.section.keys = {
      real_key("strength", &Y::strength, at_least(0)),
      real_key("length", &Y::length, above(0)),
      real_key("range", &Y::range, above(0)),
  };
  e.make = [](const std::any& p) { return std::make_unique<YukawaRepulsion>(std::any_cast<const Y&>(p)); };
  return e;
}

const InteractionRegistration registered(yukawa_entry());

}  // namespace
}  // namespace stribeck
