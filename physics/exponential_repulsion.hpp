// The exponential repulsion law of docs/model.md §4.1, used both as DLVO (electrostatic) and non-DLVO (hydration).
#pragma once

namespace stribeck {

struct ForceLaw {
  double force = 0;      // along n, positive = repulsive
  double stiffness = 0;  // -dF/dh >= 0 (the stiffness against approach), 0 where the law is flat
};

struct ExponentialRepulsionParameters {
  double force = 1.0;    // F0
  double length = 0.04;  // ℓ
  double onset = 0.02;   // h0: F = F0 for h <= h0
  double range = 0.42;   // h_end: F = 0 for h >= h_end
  bool derjaguin = false;
};

// F(h) = F0 exp(-(h-h0)/ℓ) on h0 < h < h_end, F0 below h0, 0 beyond; optionally times 2 ai aj/(ai+aj).
ForceLaw exponential_repulsion(double h, double ai, double aj, const ExponentialRepulsionParameters& p);
// ∫_h^{h_end} F dh' of the same law.
double exponential_repulsion_energy(double h, double ai, double aj, const ExponentialRepulsionParameters& p);

}  // namespace stribeck
