// Small helpers shared by the test files.
#pragma once

#include <cmath>
#include <random>

#include "geometry/vec.hpp"
#include "io/scene.hpp"

namespace stribeck::testing {

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

// A scene with lubrication and DLVO repulsion at the DESIGN defaults.
inline Scene lubrication_repulsion_scene() {
  Scene s;
  s.lubrication = LubricationSection{};
  s.repulsion = ExponentialRepulsionSection{};
  return s;
}

}  // namespace stribeck::testing
