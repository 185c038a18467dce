// Sums and maxima over the ranks of PETSC_COMM_WORLD, for a run whose ranks each assemble their own part of the
// system (docs/model.md §7.3.2). Without PETSc, or with PETSc not running, there is one rank and each is the
// identity. Every rank must make the same calls in the same order.
#pragma once

#include <vector>

namespace stribeck {

// In place: each element becomes its sum (or maximum) over the ranks.
void sum_over_ranks(std::vector<double>& values);
void sum_over_ranks(double* values, int count);
long sum_over_ranks(long value);
double max_over_ranks(double value);
void max_over_ranks(std::vector<long>& values);

}  // namespace stribeck
