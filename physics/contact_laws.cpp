#include "physics/contact_laws.hpp"

#include <cmath>

namespace stribeck {

ForceLaw normal_contact_force(double delta, const NormalContactParameters& p) {
  ForceLaw f;
  if (delta <= 0) return f;
  if (p.normal == NormalLaw::linear) {
    f.force = p.kn * delta;
    f.stiffness = p.kn;
    return f;
  }
  const double s = std::sqrt(delta / p.delta_c);
  f.force = p.kn * s * s * s;
  f.stiffness = 1.5 * p.kn / p.delta_c * s;
  return f;
}

double normal_contact_energy(double delta, const NormalContactParameters& p) {
  if (delta <= 0) return 0.0;
  if (p.normal == NormalLaw::linear) return 0.5 * p.kn * delta * delta;
  return 0.4 * p.kn * p.delta_c * std::pow(delta / p.delta_c, 2.5);
}

double van_der_waals_energy(double h, const VanDerWaalsParameters& p) {
  if (h >= p.range) return 0.0;
  const double root = std::sqrt(p.epsilon);
  return -p.strength / root * (std::atan((p.range - p.offset) / root) - std::atan((h - p.offset) / root));
}

ForceLaw van_der_waals(double h, const VanDerWaalsParameters& p) {
  ForceLaw f;
  if (h >= p.range) return f;
  const double u = h - p.offset;
  f.force = -p.strength / (u * u + p.epsilon);
  return f;
}

double van_der_waals_derivative(double h, const VanDerWaalsParameters& p) {
  if (h >= p.range) return 0.0;
  const double u = h - p.offset;
  const double q = u * u + p.epsilon;
  return p.strength * 2.0 * u / (q * q);
}

}  // namespace stribeck
