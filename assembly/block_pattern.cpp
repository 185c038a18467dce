#include "assembly/block_pattern.hpp"

#include <algorithm>

namespace stribeck {

void BlockPattern::build(int n_particles, const std::vector<IndexPair>& pairs, bool pattern_changed) {
  pairs_ = pairs;
  std::vector<int> upper(n_particles, 0);
  rank_.resize(pairs.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) rank_[p] = upper[pairs[p].i]++;
  const int n = 6 * n_particles;
  A_.n = n;
  A_.colptr.assign(n + 1, 0);
  for (int i = 0; i < n_particles; ++i)
    for (int c = 0; c < 6; ++c) A_.colptr[6 * i + c + 1] = A_.colptr[6 * i + c] + (6 - c) + 6 * upper[i];
  A_.rowind.resize(A_.colptr[n]);
  A_.values.assign(A_.colptr[n], 0.0);
  // Fill row indices column block by column block; pairs are sorted, so rows come out sorted.
  std::size_t p = 0;
  for (int i = 0; i < n_particles; ++i) {
    const std::size_t first = p;
    while (p < pairs.size() && pairs[p].i == i) ++p;
    for (int c = 0; c < 6; ++c) {
      int k = A_.colptr[6 * i + c];
      for (int r = c; r < 6; ++r) A_.rowind[k++] = 6 * i + r;
      for (std::size_t q = first; q < p; ++q)
        for (int r = 0; r < 6; ++r) A_.rowind[k++] = 6 * pairs[q].j + r;
    }
  }
  if (pattern_changed) ++A_.pattern_version;
}

void BlockPattern::zero_values() { std::fill(A_.values.begin(), A_.values.end(), 0.0); }

int BlockPattern::entry(int col, int row_in_col_block, int rank) const {
  const int c = col % 6;
  return A_.colptr[col] + (6 - c) + 6 * rank + row_in_col_block;
}

void BlockPattern::add_diagonal(int i, const Matrix6& b) {
  for (int c = 0; c < 6; ++c) {
    double* col = &A_.values[A_.colptr[6 * i + c]];
    for (int r = c; r < 6; ++r) col[r - c] += b(r, c);
  }
}

void BlockPattern::add_diagonal(int i, double force_drag, double torque_drag) {
  for (int c = 0; c < 6; ++c) A_.values[A_.colptr[6 * i + c]] += c < 3 ? force_drag : torque_drag;
}

void BlockPattern::add_off_diagonal(int p, const Matrix6& b) {
  const int i = pairs_[p].i;
  for (int c = 0; c < 6; ++c) {
    double* col = &A_.values[entry(6 * i + c, 0, rank_[p])];
    for (int r = 0; r < 6; ++r) col[r] += b(r, c);
  }
}

void BlockPattern::add_pair(int p, const Matrix12& m) {
  add_diagonal(pairs_[p].i, m.block<6, 6>(0, 0));
  add_diagonal(pairs_[p].j, m.block<6, 6>(6, 6));
  add_off_diagonal(p, m.block<6, 6>(6, 0));
}

}  // namespace stribeck
