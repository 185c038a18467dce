// The particles of a run distributed over ranks (docs/model.md §7.3.2): slabs across the vorticity direction z,
// which the Lees–Edwards images never shift, each holding an equal count of particles (to one). A pair is
// evaluated by the rank of each of its particles, and counted, for sums over pairs, by the rank of its first.
#pragma once

#include <vector>

#include "core/vec.hpp"
#include "geometry/neighbour_list.hpp"

namespace stribeck {

// The rank of each particle: the `ranks` slabs of equal count in z (ties broken by index, so every rank that
// calls it with the same positions gets the same answer). Positions are taken as they are, inside the box.
std::vector<int> slab_partition(const std::vector<Vec3>& positions, int ranks);

// What one rank does with each pair of a list under a partition.
struct PairScope {
  std::vector<char> evaluated;  // the pair touches one of the rank's particles
  std::vector<char> counted;    // its first particle is the rank's: each pair is counted on exactly one rank
  long evaluated_pairs = 0;
};
PairScope pair_scope(const std::vector<IndexPair>& pairs, const std::vector<int>& owner, int rank);

}  // namespace stribeck
