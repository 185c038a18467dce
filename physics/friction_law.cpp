#include "physics/friction_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stribeck {

double friction_coefficient_unclamped(const FrictionParameters& p, double X, double lambda_c) {
  switch (p.friction) {
    case FrictionLaw::none: return 0.0;
    case FrictionLaw::constant: return p.mu;
    case FrictionLaw::log_decay:
      // Diverges as X → 0 (a barely touching asperity): +∞ is what the clamp is for.
      return X > 0 ? -p.log_a * std::log(X) + p.log_b : std::numeric_limits<double>::infinity();
    case FrictionLaw::brizmer: {
      const double z = 0.27 * std::pow(std::max(X, 0.0), 0.35);
      return z > 0 ? 0.27 / std::tanh(z) : std::numeric_limits<double>::infinity();
    }
    case FrictionLaw::exponential: {
      // λ_c = h/h_r in [0, 1): 0 when the base spheres touch, → 1 at first asperity contact.
      const double l = std::min(std::max(lambda_c, 0.0), 1.0);
      if (l >= 1.0) return 1.0;
      return 1.0 - std::exp(-l * l / (1.0 - l));
    }
  }
  return 0.0;
}

double friction_coefficient(const FrictionParameters& p, double X, double lambda_c) {
  if (p.friction == FrictionLaw::none) return 0.0;
  return std::min(p.mu_max, std::max(p.mu_min, friction_coefficient_unclamped(p, X, lambda_c)));
}

double friction_coefficient_slope(const FrictionParameters& p, double X, double lambda_c, double dX,
                                  double dlambda_c) {
  const double unclamped = friction_coefficient_unclamped(p, X, lambda_c);
  if (!(unclamped > p.mu_min && unclamped < p.mu_max)) return 0.0;  // clamped (or infinite): flat
  switch (p.friction) {
    case FrictionLaw::none:
    case FrictionLaw::constant: return 0.0;
    case FrictionLaw::log_decay: return -p.log_a / X * dX;
    case FrictionLaw::brizmer: {
      const double z = 0.27 * std::pow(X, 0.35);
      const double s = std::sinh(z);
      return -0.27 / (s * s) * 0.35 * z / X * dX;  // d coth(z)/dz = -1/sinh²(z)
    }
    case FrictionLaw::exponential: {
      const double l = lambda_c;  // strictly inside (0, 1) here: the clamp to [0, 1] gives μ = 0 or 1
      if (!(l > 0 && l < 1)) return 0.0;
      const double q = l * l / (1.0 - l);
      return std::exp(-q) * (2.0 * l - l * l) / ((1.0 - l) * (1.0 - l)) * dlambda_c;
    }
  }
  return 0.0;
}

}  // namespace stribeck
