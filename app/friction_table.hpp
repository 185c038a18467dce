#pragma once
#include <ostream>

namespace stribeck {
// CSV of μ against λ_c = h/h_r for the three Stribeck laws at the default contact parameters
// (h_r = 0.01, δ_c = 0.05 h_r), clamped and unclamped: the data behind tools/plot_friction_laws.py.
void print_friction_table(std::ostream& out, int points);
}  // namespace stribeck
