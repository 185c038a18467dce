// stribeck: command-line entry. Exit codes: 0 success, 1 internal error, 2 bad input, 3 diverged run (for scan:
// some point failed), 128 + signal for an interrupted scan.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/convert.hpp"
#include "app/friction_table.hpp"
#include "app/scan.hpp"
#include "engine/solver_factory.hpp"
#include "run/run.hpp"
#include "io/result_table.hpp"
#include "io/scene_reader.hpp"
#include "io/toml_text.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_session.hpp"
#endif

namespace {

// OpenMP reads its thread limits when the runtime loads, before main can set them; measured (docs/decisions.md)
// CHOLMOD starting extra threads unless OMP_THREAD_LIMIT is set. So set the scene's thread count in the
// environment and re-execute once. Returns only when the environment already matches.
void pin_threads(int threads, char** argv) {
  const std::string want = std::to_string(threads);
  const char* have = std::getenv("STRIBECK_THREADS");
  if (have && want == have) return;
  for (const char* var : {"OMP_NUM_THREADS", "OMP_THREAD_LIMIT", "OPENBLAS_NUM_THREADS", "STRIBECK_THREADS"})
    setenv(var, want.c_str(), 1);
  // This process has printed the scene's warnings; the re-executed one reads the scene again and stays quiet.
  setenv(stribeck::kSceneWarnedVariable, "1", 1);
  execv("/proc/self/exe", argv);
  unsetenv(stribeck::kSceneWarnedVariable);
  // exec failed (no /proc): run on with whatever threading the libraries chose; it is recorded in the summary.
}

// Everything after a lone "--" belongs to PETSc (-ksp_monitor -pc_type gamg ...): CLI11 would read
// "-ksp_monitor" as a cluster of short flags. Both lists start with argv[0] and end with a null, as
// main's argv does, because PETSc keeps and rereads its list.
struct SplitArguments {
  std::vector<char*> ours, petsc;
};
SplitArguments split_arguments(int argc, char** argv) {
  SplitArguments a;
  a.ours.push_back(argv[0]);
  a.petsc.push_back(argv[0]);
  bool after = false;
  for (int i = 1; i < argc; ++i) {
    if (!after && std::strcmp(argv[i], "--") == 0) after = true;
    else (after ? a.petsc : a.ours).push_back(argv[i]);
  }
  a.ours.push_back(nullptr);
  a.petsc.push_back(nullptr);
  return a;
}


#ifdef STRIBECK_HAVE_PETSC
// Started by mpirun/mpiexec (Open MPI, MPICH, PMIx): then MPI must be initialised even for CHOLMOD, so
// that the ranks know they are ranks.
bool launched_by_mpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(var)) return true;
  return false;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stribeck: dense suspensions in shear flow, implicit lubrication + contact dynamics"};
  app.set_version_flag("--version", std::string("stribeck ") + STRIBECK_VERSION);
  app.require_subcommand(1);
  app.footer("PETSc options can also follow a lone '--', and take precedence over the scene's:\n"
             "  stribeck run scene.toml --set solver.backend=petsc -- -ksp_monitor -pc_type gamg\n"
             "Under mpirun the PETSc backend distributes the matrix and vectors over the ranks.");
  std::string scene_path;
  std::vector<std::string> overrides;
  std::string petsc_options;
  bool no_progress = false;

  auto* run = app.add_subcommand("run", "run a scene to its target strain");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("--set", overrides, "override a scene key: section.key=value (repeatable)");
  run->add_flag("--no-progress", no_progress, "no progress line even on a terminal");
  run->add_option("--petsc-options", petsc_options, "PETSc options appended to solver.petsc_options");

  auto* check = app.add_subcommand("check", "validate a scene and print it fully resolved");
  check->add_option("scene", scene_path, "scene file (TOML)")->required();
  check->add_option("--set", overrides, "override a scene key: section.key=value (repeatable)");
  check->add_option("--petsc-options", petsc_options, "PETSc options appended to solver.petsc_options");

  auto* friction = app.add_subcommand("friction-laws", "print μ(λ_c) of the three friction laws as CSV");
  int friction_points = 200;
  friction->add_option("--points", friction_points, "number of λ_c values")->check(CLI::Range(2, 100000));

  stribeck::ScanOptions scan_options;
  auto* scan = stribeck::add_scan_subcommand(app, scan_options);
  stribeck::ConvertOptions convert_options;
  auto* convert = stribeck::add_convert_subcommand(app, convert_options);

  SplitArguments arguments = split_arguments(argc, argv);
  try {
    app.parse(static_cast<int>(arguments.ours.size()) - 1, arguments.ours.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (friction->parsed()) {
    stribeck::print_friction_table(std::cout, friction_points);
    return 0;
  }
  if (scan->parsed()) return stribeck::run_scan(scan_options);
  if (convert->parsed()) return stribeck::run_convert(convert_options);
  stribeck::Scene scene;
  try {
    scene = stribeck::read_scene(scene_path, overrides);
    // Appended through an override rather than patched in afterwards, so that it is validated and
    // recorded in the resolved scene like every other setting.
    if (!petsc_options.empty()) {
      const std::string combined =
          scene.solver.petsc_options.empty() ? petsc_options : scene.solver.petsc_options + " " + petsc_options;
      overrides.push_back("solver.petsc_options=" + stribeck::toml_quote(combined));
      scene = stribeck::read_scene(scene_path, overrides);
    }
  } catch (const stribeck::SceneError& e) {
    std::cerr << "stribeck: " << e.what() << "\n";
    return 2;
  }
  if (check->parsed()) {
    std::cout << scene.resolved_toml;
    if (scene.particles.configuration_volume_fraction > 0)
      std::cout << "\n# the particles of particles.configuration fill phi = "
                << stribeck::shortest(scene.particles.configuration_volume_fraction) << " of the box\n";
    return 0;
  }
  pin_threads(scene.solver.threads, argv);
  unsetenv(stribeck::kSceneWarnedVariable);  // the processes this one starts read their own scenes

  // After pin_threads: a process must not exec itself once MPI is initialised. Only when needed, since
  // MPI start-up costs a serial CHOLMOD run about half a second.
  int rank = 0, ranks = 1;
#ifdef STRIBECK_HAVE_PETSC
  std::unique_ptr<stribeck::PetscSession> petsc;
  // "auto" takes PETSc's CG from kIterativeFromParticles particles (engine/solver_factory.hpp); below it no PETSc.
  if (scene.solver.backend == stribeck::SolverBackend::petsc ||
      stribeck::auto_prefers_iterative(scene.solver, stribeck::planned_particles(scene.particles)) ||
      arguments.petsc.size() > 2 || launched_by_mpi()) {
    int petsc_argc = static_cast<int>(arguments.petsc.size()) - 1;
    char** petsc_argv = arguments.petsc.data();
    try {
      petsc = std::make_unique<stribeck::PetscSession>(&petsc_argc, &petsc_argv);
    } catch (const std::exception& e) {
      std::cerr << "stribeck: " << e.what() << "\n";
      return 1;
    }
    rank = stribeck::PetscSession::rank();
    ranks = stribeck::PetscSession::size();
  }
#endif
  // Every rank runs the same replicated simulation, so one voice suffices; errors keep their rank.
  const std::string who = ranks > 1 ? "stribeck (rank " + std::to_string(rank) + "): " : "stribeck: ";
  try {
    const auto outcome =
        stribeck::run_scene(scene, rank == 0 && !no_progress);
    if (rank == 0 && !outcome.summary.is_null()) std::cout << stribeck::result_table(outcome.summary);
    if (!outcome.completed) {
      if (rank == 0)
        std::cerr << who << "run stopped: " << outcome.message << "\n"
                  << who << "output so far kept in " << outcome.results_file << " and " << outcome.summary_file
                  << "\n";
      return outcome.signal ? 128 + outcome.signal : 3;
    }
    if (rank == 0) std::cout << "results: " << outcome.results_file << "\nsummary: " << outcome.summary_file << "\n";
  } catch (const std::exception& e) {
    std::cerr << who << e.what() << "\n";
    return 2;
  }
  return 0;
}
