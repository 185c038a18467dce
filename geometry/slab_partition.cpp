#include "geometry/slab_partition.hpp"

#include <algorithm>
#include <numeric>

namespace stribeck {

std::vector<int> slab_partition(const std::vector<Vec3>& positions, int ranks) {
  const std::size_t n = positions.size();
  std::vector<int> owner(n, 0);
  if (ranks <= 1 || n == 0) return owner;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return positions[a].z() < positions[b].z() || (positions[a].z() == positions[b].z() && a < b);
  });
  // Rank r takes the sorted positions [n r / ranks, n (r + 1) / ranks).
  for (std::size_t k = 0; k < n; ++k) owner[order[k]] = static_cast<int>(k * static_cast<std::size_t>(ranks) / n);
  return owner;
}

PairScope pair_scope(const std::vector<IndexPair>& pairs, const std::vector<int>& owner, int rank) {
  PairScope s;
  s.evaluated.assign(pairs.size(), 0);
  s.counted.assign(pairs.size(), 0);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const bool first = owner[pairs[p].i] == rank;
    s.counted[p] = first;
    s.evaluated[p] = first || owner[pairs[p].j] == rank;
    s.evaluated_pairs += s.evaluated[p];
  }
  return s;
}

}  // namespace stribeck
