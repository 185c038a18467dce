#include "engine/run.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "engine/block_average.hpp"
#include "engine/initial_configuration.hpp"
#include "engine/microstructure.hpp"
#include "engine/observables.hpp"
#include "engine/simulation.hpp"
#include "io/h5md_writer.hpp"
#include "io/json_file.hpp"
#include "io/progress.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_session.hpp"
#endif

namespace stribeck {

namespace {
constexpr const char* kVersion = "0.1.0";

nlohmann::json mean_error_json(const std::vector<double>& strains, const std::vector<double>& values, double from) {
  std::vector<double> steady;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (strains[k] >= from) steady.push_back(values[k]);
  const MeanError m = block_average(steady);
  return {{"mean", m.mean}, {"error", m.error}, {"samples", m.samples}, {"error_converged", m.converged}};
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("output.directory = '" + dir + "': cannot create it (" + ec.message() + ")");
  const std::string probe = dir + "/.write-test";
  std::ofstream out(probe);
  if (!out) throw std::runtime_error("output.directory = '" + dir + "': not writable");
  out.close();
  std::filesystem::remove(probe, ec);
}

nlohmann::json summary_json(const Scene& scene, const Simulation& sim, const ObservableRecorder& rec,
                            const RunOutcome& outcome, double wall_seconds) {
  nlohmann::json j;
  j["status"] = outcome.completed ? "completed" : "diverged";
  if (!outcome.completed) j["message"] = outcome.message;
  j["N"] = sim.positions().size();
  double solid = 0;
  for (double a : sim.radii()) solid += 4.0 / 3.0 * 3.14159265358979323846 * a * a * a;
  j["phi"] = solid / sim.box().volume();
  const Vec3& L = sim.box().lengths();
  j["box"] = {L.x(), L.y(), L.z()};
  j["shear_rate"] = scene.flow.shear_rate;
  j["strain"] = sim.strain();
  j["steady_from"] = scene.flow.steady_from;
  nlohmann::json averages;
  for (const auto& [name, values] : rec.series())
    averages[name] = mean_error_json(rec.sample_strains(), values, scene.flow.steady_from);
  if (scene.stress.einstein && averages.contains("eta_r/total")) {
    averages["eta_r/total"]["mean"] = averages["eta_r/total"]["mean"].get<double>() + 2.5 * j["phi"].get<double>();
    averages["eta_r/total"]["includes_einstein"] = true;
  }
  j["averages"] = averages;
  if (scene.flow.control == FlowControl::stress && averages.contains("shear_rate")) {
    // η_r = (σ_xy/σ0)/γ̂ with the time-averaged rate: the viscosity of the controlled-stress flow curve.
    const double rate = averages["shear_rate"]["mean"].get<double>();
    const double rate_error = averages["shear_rate"]["error"].get<double>();
    j["stress_control"] = {{"target_stress", scene.flow.stress},
                           {"mean_shear_rate", rate},
                           {"eta_r", scene.flow.stress / rate},
                           {"eta_r_error", scene.flow.stress * rate_error / (rate * rate)}};
  }
  j["steps"] = sim.steps();
  j["steps_per_unit_strain"] = sim.strain() > 0 ? sim.steps() / sim.strain() : 0.0;
  j["neighbour_rebuilds"] = sim.neighbours().builds();
  j["symbolic_analyses"] = sim.analyses();
  j["fixed_point_passes"] = rec.fixed_point_passes();
  j["steps_with_fixed_point_passes"] = rec.steps_with_passes();
  j["step_retries"] = rec.step_retries();
  j["newton_iterations"] = rec.newton_iterations();
  j["steps_with_newton_iterations"] = rec.steps_with_newton();
  nlohmann::json hist;
  for (const auto& [name, values] : rec.steady_histograms(scene.flow.steady_from)) hist[name] = values;
  hist["gap_bin_centres"] = kGapHistogram.centres();
  hist["mu_bin_centres"] = kMuHistogram.centres();
  j["steady_histograms"] = hist;
  j["simplicial_fallbacks"] = rec.fallbacks();
  j["max_relative_residual"] = rec.max_residual();
  const PhaseSeconds& s = sim.seconds();
  j["seconds"] = {{"neighbour_search", s.neighbour}, {"assembly", s.assembly}, {"analysis", s.analysis},
                  {"factorization", s.factorization}, {"solve", s.solve}, {"stress_and_motion", s.other},
                  {"wall", wall_seconds}};
  j["solver"] = sim.solver_description();
  const char* omp = std::getenv("OMP_NUM_THREADS");
  const char* blas = std::getenv("OPENBLAS_NUM_THREADS");
  j["threads"] = {{"OMP_NUM_THREADS", omp ? omp : "unset"}, {"OPENBLAS_NUM_THREADS", blas ? blas : "unset"}};
  return j;
}

// Under mpirun every rank runs the same replicated simulation (DESIGN §7); one of them writes.
bool writes_output() {
#ifdef STRIBECK_HAVE_PETSC
  return PetscSession::rank() == 0;
#else
  return true;
#endif
}

void write_sample(H5mdWriter& out, const Simulation& sim, const ObservableRecorder& rec,
                  const std::map<std::string, double>& values) {
  for (const auto& [name, v] : values) out.append_observable(name, sim.steps(), sim.time(), sim.strain(), v);
  for (const auto& [name, v] : rec.interval_histograms())
    out.append_observable(name, sim.steps(), sim.time(), sim.strain(), v);
  out.append_observable("lees_edwards_offset", sim.steps(), sim.time(), sim.strain(), sim.box().offset());
  out.flush();
}
}  // namespace

RunOutcome run_scene(const Scene& scene, bool show_progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunOutcome outcome;
  const bool writer = writes_output();
  if (writer) {
    ensure_directory(scene.output.directory);
    std::ofstream resolved(scene.output.directory + "/scene.toml");
    resolved << scene.resolved_toml;
  }
  const Configuration config = initial_configuration(scene);
  Simulation sim(scene, config);

  outcome.results_file = scene.output.directory + "/results.h5";
  outcome.summary_file = scene.output.directory + "/summary.json";
  std::optional<H5mdWriter> out;
  if (writer) {
    out.emplace(outcome.results_file, kVersion);
    double solid = 0;
    for (double a : config.radii) solid += 4.0 / 3.0 * 3.14159265358979323846 * a * a * a;
    out->write_parameters(scene.resolved_toml, {{"N", double(config.radii.size())},
                                                {"phi", solid / (config.box.x() * config.box.y() * config.box.z())},
                                                {"shear_rate", scene.flow.shear_rate}});
    out->write_box(config.box);
    out->write_radius(config.radii);
    out->append_positions(0, 0, 0, sim.positions());
    out->write_attribute("/parameters", "solver", sim.solver_description());
    out->flush();
    out->append_observable("histogram_bins/gap_lambda_c", 0, 0, 0, kGapHistogram.centres());
    out->append_observable("histogram_bins/mu", 0, 0, 0, kMuHistogram.centres());
  }

  ObservableRecorder rec(scene.contact ? scene.contact->asperity_height : 0.01);
  Progress progress(scene.output.directory, scene.flow.strain, show_progress && writer);
  double next_sample = scene.output.sample_every;
  double next_snapshot = scene.output.snapshot_every;
  auto sample = [&] {
    const auto values = rec.close_interval(sim);  // on every rank: the recorders must stay identical
    if (out) write_sample(*out, sim, rec, values);
  };
  try {
    while (sim.strain() < scene.flow.strain) {
      if (sim.steps() >= scene.time.max_steps)
        throw DivergenceError("time.max_steps = " + std::to_string(scene.time.max_steps) + " reached at strain " +
                              std::to_string(sim.strain()));
      const StepReport report = sim.step();
      rec.add_step(sim, report);
      if (sim.strain() >= next_sample) {
        sample();
        next_sample += scene.output.sample_every;
      }
      if (sim.strain() >= next_snapshot) {
        if (out) out->append_positions(sim.steps(), sim.time(), sim.strain(), sim.positions());
        next_snapshot += scene.output.snapshot_every;
      }
      progress.update(sim.strain());
    }
    if (!rec.empty()) sample();
    outcome.completed = true;
  } catch (const std::exception& e) {
    // Keep what the good steps measured; the failed step itself never reached the recorder.
    outcome.message = e.what();
    if (!rec.empty()) sample();
  }
  progress.finish();
  if (out) out->flush();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (writer) write_json_file(outcome.summary_file, summary_json(scene, sim, rec, outcome, wall));
  return outcome;
}

}  // namespace stribeck
