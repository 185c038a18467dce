#include "solver/rank_reduction.hpp"

#ifdef STRIBECK_HAVE_PETSC
#include <petscsys.h>

#include "solver/petsc_session.hpp"
#endif

namespace stribeck {

namespace {
#ifdef STRIBECK_HAVE_PETSC
bool several_ranks() { return PetscSession::size() > 1; }
#else
bool several_ranks() { return false; }
#endif
}  // namespace

void sum_over_ranks(double* values, int count) {
#ifdef STRIBECK_HAVE_PETSC
  if (several_ranks() && count > 0)
    MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
#else
  (void)values;
  (void)count;
#endif
}

void sum_over_ranks(std::vector<double>& values) { sum_over_ranks(values.data(), static_cast<int>(values.size())); }

long sum_over_ranks(long value) {
#ifdef STRIBECK_HAVE_PETSC
  if (several_ranks()) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD);
#endif
  return value;
}

double max_over_ranks(double value) {
#ifdef STRIBECK_HAVE_PETSC
  if (several_ranks()) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
#endif
  return value;
}

void max_over_ranks(std::vector<long>& values) {
#ifdef STRIBECK_HAVE_PETSC
  if (several_ranks() && !values.empty())
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_LONG, MPI_MAX, PETSC_COMM_WORLD);
#else
  (void)values;
#endif
}

}  // namespace stribeck
