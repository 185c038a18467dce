#include "app/friction_table.hpp"

#include <cmath>

#include "physics/asperity_contact.hpp"

namespace stribeck {

void print_friction_table(std::ostream& out, int points) {
  const AsperityContactParameters defaults;  // the [contact] section's defaults
  const FrictionLaw laws[] = {FrictionLaw::log_decay, FrictionLaw::brizmer, FrictionLaw::exponential};
  out << "lambda_c,X,log_decay,brizmer,exponential,log_decay_unclamped,brizmer_unclamped,exponential_unclamped\n";
  for (int k = 0; k < points; ++k) {
    const double lambda_c = (k + 0.5) / points;  // contact range 0 <= λ_c < 1
    const double delta = (1.0 - lambda_c) * defaults.asperity_height;
    const double X = std::pow(delta / defaults.delta_c, 1.5);
    out << lambda_c << "," << X;
    for (int clamped = 1; clamped >= 0; --clamped)
      for (FrictionLaw law : laws) {
        FrictionParameters p;
        p.friction = law;
        p.log_a = defaults.log_a;
        p.log_b = defaults.log_b;
        out << "," << (clamped ? friction_coefficient(p, X, lambda_c) : friction_coefficient_unclamped(p, X, lambda_c));
      }
    out << "\n";
  }
}

}  // namespace stribeck
