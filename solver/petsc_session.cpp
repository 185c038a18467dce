#include "solver/petsc_session.hpp"

#include <petscsys.h>

#include <stdexcept>
#include <string>

namespace stribeck {

namespace {
bool finalized_by_us = false;
}

PetscSession::PetscSession(int* argc, char*** argv, bool signal_handler) {
  if (running()) return;
  if (finalized_by_us) throw std::runtime_error("PETSc cannot be started again after it was finalised in this process");
  // Set before PetscInitialize, which reads it while installing handlers; PETSc allows this one call early.
  if (!signal_handler && PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr) != 0)
    throw std::runtime_error("PETSc: cannot set -no_signal_handler");
  if (PetscInitialize(argc, argv, nullptr, nullptr) != 0) throw std::runtime_error("PetscInitialize failed");
  owner_ = true;
}

PetscSession::~PetscSession() {
  if (!owner_) return;
  PetscFinalize();
  finalized_by_us = true;
}

bool PetscSession::running() {
  PetscBool initialized = PETSC_FALSE, finalized = PETSC_FALSE;
  PetscInitialized(&initialized);
  PetscFinalized(&finalized);
  return initialized && !finalized;
}

int PetscSession::rank() {
  if (!running()) return 0;
  PetscMPIInt r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

int PetscSession::size() {
  if (!running()) return 1;
  PetscMPIInt s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

}  // namespace stribeck
