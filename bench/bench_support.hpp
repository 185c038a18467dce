// What the benchmarks share: one thread for every library, and the engine's phase times per step.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "engine/simulation.hpp"

namespace stribeck::bench {

// As in app/main.cpp: OpenMP and OpenBLAS read their thread limits when they load, and CHOLMOD otherwise starts
// extra threads, which on a shared 2-core machine makes the timings noise. So set them and re-execute; returns
// only when pinned.
inline void pin_one_thread(char** argv) {
  const char* have = std::getenv("STRIBECK_THREADS");
  if (have && std::strcmp(have, "1") == 0) return;
  for (const char* var : {"OMP_NUM_THREADS", "OMP_THREAD_LIMIT", "OPENBLAS_NUM_THREADS", "STRIBECK_THREADS"})
    setenv(var, "1", 1);
  execv("/proc/self/exe", argv);
}

// The process's peak resident memory so far, in MiB.
inline double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// The phase times spent between `before` and `now`, per step over `steps` steps.
inline PhaseSeconds per_step(const PhaseSeconds& now, const PhaseSeconds& before, double steps) {
  PhaseSeconds out;
  out.neighbour = (now.neighbour - before.neighbour) / steps;
  out.assembly = (now.assembly - before.assembly) / steps;
  out.analysis = (now.analysis - before.analysis) / steps;
  out.factorization = (now.factorization - before.factorization) / steps;
  out.solve = (now.solve - before.solve) / steps;
  out.other = (now.other - before.other) / steps;
  return out;
}

}  // namespace stribeck::bench
