// PETSc (and, through it, MPI) for the lifetime of one object. PETSc can be started only once per
// process, because MPI cannot be initialised again after MPI_Finalize; so the first session started
// owns PETSc and finalises it, and later sessions while it runs are no-ops.
#pragma once

namespace stribeck {

class PetscSession {
 public:
  // argc/argv carry PETSc options (e.g. "-ksp_monitor"); both may be null. signal_handler = false keeps
  // PETSc from replacing the host's handlers (a test framework's, for instance).
  PetscSession(int* argc, char*** argv, bool signal_handler = true);
  ~PetscSession();
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;

  static bool running();
  // Rank and size in PETSC_COMM_WORLD; 0 and 1 when PETSc is not running, so callers need not care.
  static int rank();
  static int size();

 private:
  bool owner_ = false;
};

}  // namespace stribeck
