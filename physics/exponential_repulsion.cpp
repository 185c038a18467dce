#include "physics/exponential_repulsion.hpp"

#include <cmath>

namespace stribeck {

ForceLaw exponential_repulsion(double h, double ai, double aj, const ExponentialRepulsionParameters& p) {
  ForceLaw f;
  if (h >= p.range) return f;
  const double size = p.derjaguin ? 2.0 * ai * aj / (ai + aj) : 1.0;
  if (h <= p.onset) {
    f.force = size * p.force;  // flat plateau: no stiffness to linearise
    return f;
  }
  f.force = size * p.force * std::exp(-(h - p.onset) / p.length);
  f.stiffness = f.force / p.length;
  return f;
}

double exponential_repulsion_energy(double h, double ai, double aj, const ExponentialRepulsionParameters& p) {
  if (h >= p.range) return 0.0;
  const double size = p.derjaguin ? 2.0 * ai * aj / (ai + aj) : 1.0;
  const double tail = std::exp(-(p.range - p.onset) / p.length);
  if (h > p.onset) return size * p.force * p.length * (std::exp(-(h - p.onset) / p.length) - tail);
  return size * p.force * (p.length * (1.0 - tail) + (p.onset - h));
}

}  // namespace stribeck
