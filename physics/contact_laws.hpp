// Normal force laws of an asperity contact and the van der Waals attraction (docs/model.md §4.2–§4.3).
#pragma once
#include "physics/exponential_repulsion.hpp"  // ForceLaw

namespace stribeck {

enum class NormalLaw { hertz, linear };

struct NormalContactParameters {
  NormalLaw normal = NormalLaw::hertz;
  double kn = 1000.0;         // Hertz prefactor, or linear stiffness
  double delta_c = 0.0005;    // Hertz reference deformation
};

// Force at deformation δ (> 0 in contact) and its stiffness dF/dδ; zero for δ <= 0.
ForceLaw normal_contact_force(double delta, const NormalContactParameters& p);
// ∫_0^δ F dδ': the energy the law stores at deformation δ; zero for δ <= 0.
double normal_contact_energy(double delta, const NormalContactParameters& p);

struct VanDerWaalsParameters {
  double strength = 1e-3;  // F_A
  double epsilon = 0.01;   // ε
  double offset = 0.01;    // h_r
  double range = 0.42;
};

// Attractive: force < 0. Stiffness is reported as 0: the law softens on approach, so its linearisation
// would be negative and must stay explicit to keep R + dt K positive definite (docs/model.md §5.2).
ForceLaw van_der_waals(double h, const VanDerWaalsParameters& p);
// dF/dh of the attraction, for tests of the law itself.
double van_der_waals_derivative(double h, const VanDerWaalsParameters& p);
// ∫_h^{range} F dh': negative, attractive.
double van_der_waals_energy(double h, const VanDerWaalsParameters& p);

}  // namespace stribeck
