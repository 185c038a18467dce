// Physical checks of a configuration given as a file (docs/input-guarantees.md), made when it is read and
// before anything allocates per pair: spheres that overlap are bad input, not a run that diverges at its
// first step, and ten thousand copies of one line must not become a hundred million pairs.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/vec.hpp"

namespace stribeck {

// The largest volume fraction spheres of these radii can fill without overlapping: π/√18 ≈ 0.7405 for
// equal radii (the Kepler conjecture, proved by Hales, holds for periodic packings too); for unequal radii
// no general bound below 1 exists (small spheres fill the holes between large ones), so 1.
double packing_limit(const std::vector<double>& radii);

struct OverlappingPair {
  std::size_t i = 0, j = 0;  // indices in file order, i < j; i == j: a sphere wider than the box meets its image
  double distance = 0;       // centre distance under the periodic minimum image
};

// The first pair in index order (smallest i, then smallest j) whose base spheres overlap, centre distance
// < a_i + a_j under the periodic minimum image of `box` with the Lees–Edwards offset `offset` (docs/model.md §2),
// or nothing. Positions must lie in [0, L). A cell list kept as one sorted array: O(N log N) time and O(N)
// memory whatever the input, and the search stops at the first overlap, so coincident copies cost one pass.
// With `tolerance` > 0 only overlaps deeper than it count (a sheared state's contacts, docs/compatibility.md).
std::optional<OverlappingPair> first_overlap(const Vec3& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                                             double offset = 0, double tolerance = 0);

}  // namespace stribeck
