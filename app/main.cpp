// stribeck: command-line entry. Exit codes: 0 success, 1 internal error, 2 bad input, 3 diverged run.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "io/progress.hpp"
#include "io/scene_reader.hpp"

namespace {

// OpenMP reads its thread limits when the runtime loads, before main can set them; DESIGN §7 measured
// CHOLMOD starting extra threads unless OMP_THREAD_LIMIT is set. So set the scene's thread count in the
// environment and re-execute once. Returns only when the environment already matches.
void pin_threads(int threads, char** argv) {
  const std::string want = std::to_string(threads);
  const char* have = std::getenv("STRIBECK_THREADS");
  if (have && want == have) return;
  for (const char* var : {"OMP_NUM_THREADS", "OMP_THREAD_LIMIT", "OPENBLAS_NUM_THREADS", "STRIBECK_THREADS"})
    setenv(var, want.c_str(), 1);
  execv("/proc/self/exe", argv);
  // exec failed (no /proc): run on with whatever threading the libraries chose; it is recorded in the summary.
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stribeck: dense suspensions in shear flow, implicit lubrication + contact dynamics"};
  app.require_subcommand(1);
  std::string scene_path;
  std::vector<std::string> overrides;
  bool no_progress = false;

  auto* run = app.add_subcommand("run", "run a scene to its target strain");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("--set", overrides, "override a scene key: section.key=value (repeatable)");
  run->add_flag("--no-progress", no_progress, "no progress line even on a terminal");

  auto* check = app.add_subcommand("check", "validate a scene and print it fully resolved");
  check->add_option("scene", scene_path, "scene file (TOML)")->required();
  check->add_option("--set", overrides, "override a scene key: section.key=value (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  stribeck::Scene scene;
  try {
    scene = stribeck::read_scene(scene_path, overrides);
  } catch (const stribeck::SceneError& e) {
    std::cerr << "stribeck: " << e.what() << "\n";
    return 2;
  }
  if (check->parsed()) {
    std::cout << scene.resolved_toml;
    return 0;
  }
  pin_threads(scene.solver.threads, argv);
  try {
    const auto outcome = stribeck::run_scene(scene, !no_progress && stribeck::Progress::stderr_is_terminal());
    if (!outcome.completed) {
      std::cerr << "stribeck: run stopped: " << outcome.message << "\n"
                << "stribeck: output so far kept in " << outcome.results_file << " and " << outcome.summary_file
                << "\n";
      return 3;
    }
    std::cout << "results: " << outcome.results_file << "\nsummary: " << outcome.summary_file << "\n";
  } catch (const std::exception& e) {
    std::cerr << "stribeck: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
