// Cost per step and memory against N (docs/scaling.md). For each N the scene (by default the paper's φ = 0.57
// log-decay scene at γ̂ = 10, the default scheme and solver) is given a cubic box holding about N particles and
// generated afresh; W untimed steps (the first builds the neighbour list and the matrix: a rebuild, reported on
// its own), then K steps timed by the engine's phase clock, with the run loop's per-step observables; then one
// sample, one position snapshot and one checkpoint written as a run writes them. Each N runs in a child process
// of its own, so that its peak memory is its own (a single N runs in this process, for heaptrack and perf).
// Prints a row per N and appends it to a CSV for tools/plot_scaling.py. Nothing here is asserted: speed is not
// a test.
//   build/stribeck_bench_scaling N [N ...] [--scene FILE] [--set section.key=value ...] [--warmup W]
//                                [--steps K] [--out CSV] [--dir DIR]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/observables.hpp"
#include "engine/phase_clock.hpp"
#include "bench/bench_support.hpp"
#include "engine/simulation.hpp"
#include "io/h5md_writer.hpp"
#include "io/scene_reader.hpp"
#include "run/initial_configuration.hpp"
#include "run/run_checkpoint.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_session.hpp"
#endif

using namespace stribeck;
using bench::peak_memory_mib;

namespace {

struct Options {
  std::string scene = "cases/paper/phi057_log_decay.toml";
  std::vector<std::string> overrides{"flow.shear_rate=10"};
  std::vector<long> sizes;
  int warmup = 5, steps = 20;
  std::string out = "scaling.csv";
  std::string dir = "bench-scaling";
};

// The side of the cubic box that holds N particles at the scene's φ and species shares (planned_particles inverted).
double box_for(const Scene& scene, long n) {
  const ParticlesSection& p = scene.particles;
  double number = 0, volume = 0;
  for (std::size_t k = 0; k < p.radii.size(); ++k) {
    number += p.volume_shares[k] / (p.radii[k] * p.radii[k] * p.radii[k]);
    volume += p.volume_shares[k];
  }
  const double mean_volume = 4.0 / 3.0 * 3.14159265358979323846 * volume / number;
  return std::cbrt(static_cast<double>(n) * mean_volume / p.volume_fraction);
}

struct Row {
  long n = 0, pairs = 0, steps = 0, rebuilds = 0;
  double box = 0, generate_s = 0, setup_s = 0;
  double first_list_ms = 0, first_matrix_ms = 0;  // the first step's neighbour list and PETSc matrix: a rebuild
  PhaseSeconds per_step;
  double observables = 0, wall = 0, strain_per_step = 0, iterations = 0;
  double sample_ms = 0, snapshot_ms = 0, checkpoint_ms = 0, checkpoint_mib = 0;
  double memory_generated = 0, memory_peak = 0;
};

Row measure(const Options& o, long target) {
  Row row;
  std::vector<std::string> overrides = o.overrides;
  const Scene base = read_scene(o.scene, overrides);
  row.box = box_for(base, target);
  overrides.push_back("particles.box=" + std::to_string(row.box));
  const std::string dir = o.dir + "/n" + std::to_string(target);
  std::filesystem::create_directories(dir);
  overrides.push_back("output.directory=" + dir);
  const Scene scene = read_scene(o.scene, overrides);

  auto t0 = Clock::now();
  const Configuration configuration = initial_configuration(scene);
  row.generate_s = seconds_since(t0);
  row.memory_generated = peak_memory_mib();
  row.n = static_cast<long>(configuration.positions.size());
  t0 = Clock::now();
  Simulation sim(scene, configuration);
  ObservableRecorder rec(contact_section(scene) ? contact_section(scene)->asperity_height : 0.01);
  row.setup_s = seconds_since(t0);
  for (int k = 0; k < o.warmup; ++k) rec.add_step(sim, sim.step());
  // The list is built (and the matrix created) once, in the first step; a run rebuilds about every 100 to 300
  // steps, so the rebuild's cost is reported on its own rather than averaged over the few steps timed here.
  row.first_list_ms = 1e3 * sim.seconds().neighbour;
  row.first_matrix_ms = 1e3 * sim.seconds().analysis;

  const PhaseSeconds before = sim.seconds();
  const long builds0 = sim.neighbours().builds();
  const double strain0 = sim.strain();
  double observables = 0;
  long iterations = 0;
  t0 = Clock::now();
  for (int k = 0; k < o.steps; ++k) {
    const StepReport report = sim.step();
    iterations += report.solve.iterations;
    const auto t1 = Clock::now();
    rec.add_step(sim, report);
    observables += seconds_since(t1);
  }
  const double wall = seconds_since(t0);
  const PhaseSeconds& s = sim.seconds();
  const double k = o.steps;
  row.steps = o.steps;
  row.per_step = bench::per_step(s, before, k);
  row.observables = observables / k;
  row.wall = wall / k;
  row.iterations = iterations / k;
  row.strain_per_step = (sim.strain() - strain0) / k;
  row.rebuilds = sim.neighbours().builds() - builds0;
  row.pairs = static_cast<long>(sim.assembler().pair_count());

  // One of each write of the run loop (run/run.cpp), to a results file of its own.
  H5mdWriter out(dir + "/results.h5", STRIBECK_VERSION);
  out.write_radius(sim.radii());
  t0 = Clock::now();
  const auto values = rec.close_interval(sim);
  for (const auto& [name, v] : values) out.append_observable(name, sim.steps(), sim.time(), sim.strain(), v);
  for (const auto& [name, v] : rec.interval_histograms())
    out.append_observable(name, sim.steps(), sim.time(), sim.strain(), v);
  out.flush();
  row.sample_ms = 1e3 * seconds_since(t0);
  t0 = Clock::now();
  out.append_positions(sim.steps(), sim.time(), sim.strain(), sim.positions(), sim.box().offset());
  out.flush();
  row.snapshot_ms = 1e3 * seconds_since(t0);
  t0 = Clock::now();
  write_checkpoint(scene, sim, rec, Schedule{});
  row.checkpoint_ms = 1e3 * seconds_since(t0);
  row.checkpoint_mib = std::filesystem::file_size(dir + "/" + kCheckpointFile) / (1024.0 * 1024.0);
  row.memory_peak = peak_memory_mib();
  return row;
}

const char* kHeader =
    "N,box,pairs,steps,rebuilds,neighbour_ms,assembly_ms,analysis_ms,factorization_ms,solve_ms,other_ms,"
    "observables_ms,total_ms,wall_ms,cg_iterations,strain_per_step,generate_s,setup_s,sample_ms,snapshot_ms,"
    "checkpoint_ms,checkpoint_mib,generated_peak_mib,peak_mib,bytes_per_particle,rebuild_list_ms,rebuild_matrix_ms";

void write_row(const Options& o, const Row& r) {
  const double ms = 1e3;
  const PhaseSeconds& s = r.per_step;
  const double total = s.total() + r.observables;
  const double bytes = r.memory_peak * 1024.0 * 1024.0 / static_cast<double>(r.n);
  char line[1024];
  std::snprintf(line, sizeof line,
                "%ld,%.4f,%ld,%ld,%ld,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.1f,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,"
                "%.1f,%.1f,%.0f,%.4g,%.4g",
                r.n, r.box, r.pairs, r.steps, r.rebuilds, ms * s.neighbour, ms * s.assembly, ms * s.analysis,
                ms * s.factorization, ms * s.solve, ms * s.other, ms * r.observables, ms * total, ms * r.wall,
                r.iterations, r.strain_per_step, r.generate_s, r.setup_s, r.sample_ms, r.snapshot_ms, r.checkpoint_ms,
                r.checkpoint_mib, r.memory_generated, r.memory_peak, bytes, r.first_list_ms, r.first_matrix_ms);
  const bool fresh = !std::filesystem::exists(o.out) || std::filesystem::file_size(o.out) == 0;
  std::ofstream csv(o.out, std::ios::app);
  if (fresh) csv << kHeader << "\n";
  csv << line << "\n";
  std::printf("%s\n", line);
  std::fflush(stdout);
}

// The child of one size: PETSc started here, so that every child has its own (MPI cannot start twice).
int run_one(const Options& o, long n, char* program) {
  try {
#ifdef STRIBECK_HAVE_PETSC
    int argc = 1;
    char* args[] = {program, nullptr};
    char** argv = args;
    PetscSession petsc(&argc, &argv);
#else
    (void)program;
#endif
    write_row(o, measure(o, n));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "N = %ld: %s\n", n, e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bench::pin_one_thread(argv);
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++k];
    };
    if (a == "--scene") o.scene = value();
    else if (a == "--set") o.overrides.push_back(value());
    else if (a == "--warmup") o.warmup = std::max(1, std::stoi(value()));  // the first step builds the list
    else if (a == "--steps") o.steps = std::stoi(value());
    else if (a == "--out") o.out = value();
    else if (a == "--dir") o.dir = value();
    else o.sizes.push_back(std::stol(a));
  }
  if (o.sizes.empty()) {
    std::fprintf(stderr, "usage: %s N [N ...] [--scene FILE] [--set key=value ...] [--warmup W] [--steps K] "
                         "[--out CSV] [--dir DIR]\n", argv[0]);
    return 2;
  }
  std::printf("%s\n", kHeader);
  if (o.sizes.size() == 1) return run_one(o, o.sizes[0], argv[0]);
  int failures = 0;
  for (long n : o.sizes) {
    std::fflush(stdout);
    const pid_t child = fork();
    if (child == 0) _exit(run_one(o, n, argv[0]));
    int status = 0;
    waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
