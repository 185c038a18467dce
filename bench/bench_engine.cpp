// Per-step cost by phase for N = 300, 1000, 3000 (and 10⁴) at φ = 0.57, lubrication + DLVO repulsion,
// γ̂ = 0.1, default max displacement. Prints a table; nothing here is asserted (speed is not a test).
//   build/stribeck_bench_engine [N ...] [--steps K] [--amd] [--skin S] [--reuse K]
// --reuse sets solver.reuse_factor_iterations (0: factorize every step).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "engine/simulation.hpp"

using namespace stribeck;
using bench::peak_memory_mib;

namespace {

struct Row {
  int n = 0;
  long steps = 0, analyses = 0, rebuilds = 0, factorizations = 0;
  PhaseSeconds seconds;
  double wall_per_step = 0, strain_per_step = 0, memory = 0;
};

struct Knobs {
  Ordering ordering = Ordering::metis;
  double skin = 0.3;
  int reuse = SolverSection{}.reuse_factor_iterations;
};

Row measure(int n, int steps, const Knobs& knobs) {
  Scene scene;
  scene.solver.ordering = knobs.ordering;
  scene.neighbour.skin = knobs.skin;
  scene.solver.reuse_factor_iterations = knobs.reuse;
  scene.interactions.set("lubrication", LubricationParameters{});
  scene.interactions.set("repulsion", ExponentialRepulsionParameters{});
  scene.flow.shear_rate = 0.1;
  ConfigurationRequest r;
  r.count = n;
  r.volume_fraction = 0.57;
  r.seed = 1;
  Simulation sim(scene, generate_configuration(r));
  // Warm-up: leave the initial transient (first factorization, first velocities) out of the figures.
  for (int k = 0; k < 20; ++k) sim.step();
  const PhaseSeconds before = sim.seconds();
  const long analyses0 = sim.analyses(), builds0 = sim.neighbours().builds();
  const double strain0 = sim.strain();
  const auto t0 = std::chrono::steady_clock::now();
  long factorizations = 0;
  for (int k = 0; k < steps; ++k) factorizations += sim.step().factorizations;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Row row;
  row.n = n;
  row.steps = steps;
  row.analyses = sim.analyses() - analyses0;
  row.factorizations = factorizations;
  row.rebuilds = sim.neighbours().builds() - builds0;
  const PhaseSeconds& s = sim.seconds();
  row.seconds = bench::per_step(s, before, steps);
  row.wall_per_step = wall / steps;
  row.strain_per_step = (sim.strain() - strain0) / steps;
  row.memory = peak_memory_mib();
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  int steps = 100;
  Knobs knobs;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--steps" && k + 1 < argc) steps = std::atoi(argv[++k]);
    else if (a == "--amd") knobs.ordering = Ordering::amd;
    else if (a == "--skin" && k + 1 < argc) knobs.skin = std::atof(argv[++k]);
    else if (a == "--reuse" && k + 1 < argc) knobs.reuse = std::atoi(argv[++k]);
    else sizes.push_back(std::atoi(a.c_str()));
  }
  if (sizes.empty()) sizes = {300, 1000, 3000};
  std::printf("phi = 0.57, lubrication + DLVO, shear rate 0.1, max displacement 1e-3, %s ordering, skin %g,"
              " factor reuse %d; ms per step after 20 warm-up steps\n",
              knobs.ordering == Ordering::amd ? "AMD" : "METIS", knobs.skin, knobs.reuse);
  std::printf("%7s %6s %9s %9s %9s %9s %9s %9s %9s %8s %9s %9s %10s %9s\n", "N", "steps", "neighbour", "assembly",
              "analysis", "factor", "solve", "other", "total", "non-f+s", "analyses", "factors", "steps/strn",
              "peak MiB");
  std::vector<Row> rows;
  for (int n : sizes) {
    const Row r = measure(n, n >= 10000 ? std::max(10, steps / 5) : steps, knobs);
    rows.push_back(r);
    const double ms = 1e3;
    const double total = r.seconds.total();
    const double overhead = (total - r.seconds.factorization - r.seconds.solve) / total;
    std::printf("%7d %6ld %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %7.1f%% %4ld/%-4ld %4ld/%-4ld %10.0f %9.0f\n", r.n,
                r.steps, ms * r.seconds.neighbour, ms * r.seconds.assembly, ms * r.seconds.analysis,
                ms * r.seconds.factorization, ms * r.seconds.solve, ms * r.seconds.other, ms * total, 100 * overhead,
                r.analyses, r.steps, r.factorizations, r.steps, 1.0 / r.strain_per_step, r.memory);
    std::fflush(stdout);
  }
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double e = std::log(rows[k].seconds.total() / rows[0].seconds.total()) / std::log(double(rows[k].n) / rows[0].n);
    std::printf("cost per step grows as N^%.2f from N = %d to N = %d\n", e, rows[0].n, rows[k].n);
  }
  return 0;
}
