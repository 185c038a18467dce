// Compiled into the executables of a sanitizer build (STRIBECK_SANITIZE) only. Open MPI, which PETSc starts, does not
// free what it allocates at finalize, so LeakSanitizer would flag every process that starts it, and the solver
// "auto" starts it for every run of 300 particles or more. Its allocations are suppressed by the libraries on their
// stacks; our own code keeps full leak checks. The suppressions match only on a full stack, hence the slow unwinder.
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }

extern "C" const char* __lsan_default_suppressions() {
  return "leak:libmpi.so\n"
         "leak:libopen-pal.so\n"
         "leak:libopen-rte.so\n"
         "leak:libhwloc.so\n"
         "leak:libpmix.so\n"
         "leak:libevent\n"
         "leak:mca_\n"
         "leak:libucs\n"
         "leak:libucp\n"
         "leak:libfabric\n"
         // PETSc's options parser leaks its prefix string when it raises an error (an unknown KSP or PC name,
         // refused by a test on purpose).
         "leak:PetscOptionsBegin_Private\n";
}
