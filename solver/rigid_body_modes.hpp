// The six rigid-body motions of a set of points carrying 6 unknowns each (a velocity and an angular velocity):
// translations (v = e_k, ω = 0) and rotations about the origin (v = e_k × x, ω = e_k). Under them no two
// points move relative to each other at any material point, so they span the null space of any operator that
// only resists relative motion (contact springs, lubrication), the near-null space an aggregation multigrid
// preconditioner wants (docs/performance.md §3.2).
#pragma once

#include <array>
#include <vector>

namespace stribeck {

// xyz: 3 doubles per point. Returns 6 vectors of 6 × points entries, not orthonormalised.
std::array<std::vector<double>, 6> rigid_body_modes(const std::vector<double>& xyz);

}  // namespace stribeck
