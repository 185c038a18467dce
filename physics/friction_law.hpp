// Friction coefficient of an asperity contact as a function of its deformation (docs/model.md §4.5): the boundary
// part of the Stribeck curve. Pure functions: no state, no matrices.
#pragma once

namespace stribeck {

enum class FrictionLaw { none, constant, log_decay, brizmer, exponential };

struct FrictionParameters {
  FrictionLaw friction = FrictionLaw::log_decay;
  double mu = 1.0;                   // constant law
  double log_a = 1.0 / 3.0, log_b = -0.2;  // log_decay: μ = -a ln X + b
  double mu_min = 0.0, mu_max = 1.0; // clamp applied to every law (a choice, docs/model.md §4.5)
};

// X = (δ/δ_c)^{3/2} (= F_n/k_n for Hertz), λ_c = h/h_r. Returns the clamped μ; 0 for law none.
double friction_coefficient(const FrictionParameters& p, double X, double lambda_c);
// The law before the clamp, for plots and tests of the clamp itself.
double friction_coefficient_unclamped(const FrictionParameters& p, double X, double lambda_c);
// dμ/dδ of the clamped law at deformation δ, given dX/dδ and dλ_c/dδ (0 where the clamp holds): the Coulomb
// limit of the consistent step follows the end-of-step deformation, and Newton needs its slope (docs/model.md §5.12).
double friction_coefficient_slope(const FrictionParameters& p, double X, double lambda_c, double dX, double dlambda_c);

}  // namespace stribeck
