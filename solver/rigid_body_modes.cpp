#include "solver/rigid_body_modes.hpp"

namespace stribeck {

std::array<std::vector<double>, 6> rigid_body_modes(const std::vector<double>& xyz) {
  const std::size_t points = xyz.size() / 3;
  std::array<std::vector<double>, 6> modes;
  for (auto& m : modes) m.assign(6 * points, 0.0);
  for (std::size_t i = 0; i < points; ++i) {
    const double* p = xyz.data() + 3 * i;
    for (int a = 0; a < 3; ++a) {
      modes[a][6 * i + a] = 1;  // translation along e_a
      double* u = modes[3 + a].data() + 6 * i;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      u[b] = -p[c];  // (e_a × x)_b
      u[c] = p[b];   // (e_a × x)_c
      u[3 + a] = 1;  // ω = e_a
    }
  }
  return modes;
}

}  // namespace stribeck
