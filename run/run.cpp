#include "run/run.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "run/initial_configuration.hpp"
#include "engine/microstructure.hpp"
#include "engine/observables.hpp"
#include "run/run_checkpoint.hpp"
#include "run/run_summary.hpp"
#include "engine/simulation.hpp"
#include "core/binary_archive.hpp"
#include "io/directory_lock.hpp"
#include "io/h5md_reader.hpp"
#include "io/h5md_writer.hpp"
#include "io/json_file.hpp"
#include "io/progress.hpp"
#include "io/result_table.hpp"
#include "io/xdmf_writer.hpp"
#ifdef STRIBECK_HAVE_PETSC
#include "solver/petsc_session.hpp"
#endif

namespace stribeck {

namespace {
// The run's wall clock at every sample, in results.h5 beside the observables (it is not one: no average).
constexpr const char* kWallSeconds = "wall_seconds";

double wrapped_offset(const Vec3& box, double offset) {
  LeesEdwardsBox b(box);
  b.set_offset(offset);
  return b.offset();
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

bool completed_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    return nlohmann::json::parse(in).value("status", "") == "completed";
  } catch (const std::exception&) {
    return false;  // unreadable: not a finished result worth protecting
  }
}

// Under mpirun every rank runs the same simulation, replicated or with the assembly distributed (docs/model.md
// §7.3.2); one of them writes.
bool writes_output() {
#ifdef STRIBECK_HAVE_PETSC
  return PetscSession::rank() == 0;
#else
  return true;
#endif
}

void write_sample(H5mdWriter& out, const Simulation& sim, const ObservableRecorder& rec,
                  const std::map<std::string, double>& values, double wall_seconds) {
  for (const auto& [name, v] : values) out.append_observable(name, sim.steps(), sim.time(), sim.strain(), v);
  for (const auto& [name, v] : rec.interval_histograms())
    out.append_observable(name, sim.steps(), sim.time(), sim.strain(), v);
  out.append_observable(kWallSeconds, sim.steps(), sim.time(), sim.strain(), wall_seconds);
  out.flush();
}

// After a restart the results file is written anew: every sample the restored recorder holds, and the
// snapshots the old file had up to the checkpoint, so the file equals that of an uninterrupted run (the
// wall clock aside, which continues from the old file's last value).
void replay_samples(H5mdWriter& out, const ObservableRecorder& rec, const std::vector<double>& walls) {
  const auto& strains = rec.sample_strains();
  for (std::size_t k = 0; k < strains.size(); ++k) {
    const long step = static_cast<long>(rec.sample_steps()[k]);
    const double time = rec.sample_times()[k];
    for (const auto& [name, values] : rec.series()) out.append_observable(name, step, time, strains[k], values[k]);
    for (const auto& [name, values] : rec.histogram_history()[k])
      out.append_observable(name, step, time, strains[k], values);
    out.append_observable(kWallSeconds, step, time, strains[k], walls[k]);
  }
  out.flush();
}

// The wall-clock series of the samples a restored recorder holds, from the results file of the interrupted
// process (NaN where it has none), and the seconds the run had taken by its last sample.
double restore_walls(const std::string& previous, std::size_t samples, std::vector<double>& walls) {
  walls.clear();
  if (std::filesystem::exists(previous)) {
    try {
      walls = read_observable_values(previous, kWallSeconds, samples);
    } catch (const std::exception&) {
      walls.clear();  // an unreadable old file costs the wall clock of the samples before the restart only
    }
  }
  walls.resize(samples, std::numeric_limits<double>::quiet_NaN());
  for (auto it = walls.rbegin(); it != walls.rend(); ++it)
    if (std::isfinite(*it)) return *it;
  return 0;
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void request_stop(int sig) { g_signal = sig; }
}  // namespace

RunOutcome run_scene(const Scene& scene, bool show_progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunOutcome outcome;
  const bool writer = writes_output();
  outcome.results_file = scene.output.directory + "/results.h5";
  outcome.summary_file = scene.output.directory + "/summary.json";
  // Everything that reads input comes first, so that bad input leaves no output directory behind. A run that
  // will restore a checkpoint (its own first, as restore_checkpoint does) starts from its particles.
  const std::string own_checkpoint = checkpoint_path(scene);
  const Configuration config = starting_configuration(
      scene, std::filesystem::exists(own_checkpoint) ? own_checkpoint : scene.particles.checkpoint);
  Simulation sim(scene, config);
  // Said before the run spends its time, and again in summary.json's warnings after its result table.
  if (const std::string stiff = stiff_step_warning(scene); writer && !stiff.empty())
    std::fprintf(stderr, "stribeck: warning: %s\n", stiff.c_str());
  std::optional<DirectoryLock> lock;
  if (writer) {
    ensure_directory(scene.output.directory);
    lock.emplace(scene.output.directory, kRunLockFile, "output.directory = '" + scene.output.directory + "'",
                 "stribeck run");
    if (completed_summary(outcome.summary_file))
      throw std::runtime_error("output.directory = '" + scene.output.directory +
                               "' already holds a completed run; remove it or choose another directory");
  }
  ObservableRecorder rec(contact_section(scene) ? contact_section(scene)->asperity_height : 0.01);
  Schedule schedule{scene.output.sample_every, scene.output.snapshot_every, scene.output.checkpoint_every, 1};
  const bool resumed = restore_checkpoint(scene, sim, rec, schedule);
  outcome.resumed = resumed;
  if (!resumed && !scene.particles.checkpoint.empty()) branch_from_checkpoint(scene, sim);

  std::optional<H5mdWriter> out;
  std::vector<double> walls;  // the run's wall seconds at every sample, earlier processes of it included
  double wall_before = 0;     // seconds of the processes before a restart, up to their last kept sample
  long last_snapshot_step = 0;
  if (writer) {
    std::ofstream(scene.output.directory + "/scene.toml") << scene.resolved_toml;
    std::vector<PositionFrame> frames;
    const std::string previous = outcome.results_file + ".before-restart";
    // The old file is kept under another name until the new one holds everything it had: a resume that
    // stops in between finds it there next time (results.h5 missing, the renamed file present).
    if (resumed && std::filesystem::exists(outcome.results_file)) std::filesystem::rename(outcome.results_file, previous);
    if (resumed && std::filesystem::exists(previous))
      frames = read_position_frames(previous, static_cast<std::size_t>(schedule.snapshots));
    out.emplace(outcome.results_file, STRIBECK_VERSION);
    out->write_parameters(scene.resolved_toml, {{"N", double(config.radii.size())},
                                                {"phi", volume_fraction(config)},
                                                {"shear_rate", scene.flow.shear_rate}});
    out->write_box(config.box);
    out->write_radius(config.radii);
    if (frames.empty()) frames.push_back({0, 0, 0, sim.positions(), sim.box().offset()});
    for (const PositionFrame& f : frames) {
      // A file from before offsets were recorded: Δ follows from the strain when the run started at Δ = 0.
      const double offset = std::isfinite(f.offset) ? f.offset : f.strain * config.box.y();
      out->append_positions(f.step, f.time, f.strain, f.x, wrapped_offset(config.box, offset));
    }
    last_snapshot_step = frames.back().step;
    schedule.snapshots = static_cast<std::int64_t>(frames.size());
    out->write_attribute("/parameters", "solver", sim.solver_description());
    out->write_attribute("/parameters", "assembly", sim.assembly_mode());
    out->append_observable("histogram_bins/gap_lambda_c", 0, 0, 0, kGapHistogram.centres());
    out->append_observable("histogram_bins/gap_lambda_c_contact", 0, 0, 0, kGapContactHistogram.centres());
    out->append_observable("histogram_bins/mu", 0, 0, 0, kMuHistogram.centres());
    wall_before = restore_walls(previous, rec.sample_strains().size(), walls);
    replay_samples(*out, rec, walls);
    std::error_code ignored;
    std::filesystem::remove(previous, ignored);
  }

  Progress progress(scene.output.directory, scene.flow.strain, Progress::mode_for_stderr(show_progress && writer));
  auto sample = [&] {
    const auto values = rec.close_interval(sim);  // on every rank: the recorders must stay identical
    walls.push_back(wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
    if (out) write_sample(*out, sim, rec, values, walls.back());
  };
  auto snapshot = [&] {
    if (out) out->append_positions(sim.steps(), sim.time(), sim.strain(), sim.positions(), sim.box().offset());
    last_snapshot_step = sim.steps();
    ++schedule.snapshots;
  };
  long checkpointed_step = resumed ? sim.steps() : -1;
  double checkpointed_strain = sim.strain();
  auto checkpoint = [&] {
    // The results file first: a checkpoint that counts a snapshot the file has not flushed would, after a
    // SIGKILL, resume past a frame that is then lost (a snapshot and a checkpoint often share a step).
    if (out) out->flush();
    sim.share_pair_histories();  // collective: every rank, before the writer saves
    if (writer) write_checkpoint(scene, sim, rec, schedule);
    else sim.start_solver_afresh();  // as write_checkpoint does, so that every rank's solver starts alike
    checkpointed_step = sim.steps();
    checkpointed_strain = sim.strain();
  };
  g_signal = 0;
  auto old_int = std::signal(SIGINT, request_stop);
  auto old_term = std::signal(SIGTERM, request_stop);
  try {
    while (sim.strain() < scene.flow.strain) {
      if (g_signal) {
        // No checkpoint here: a checkpoint makes the solver start afresh (Simulation::start_solver_afresh), which the
        // uninterrupted run does only at its scheduled checkpoints, so a state saved at this step would resume
        // on other round-off. The last scheduled checkpoint resumes bit for bit.
        outcome.signal = g_signal;
        outcome.message = std::string("stopped by ") + (g_signal == SIGINT ? "SIGINT" : "SIGTERM") + " at strain " +
                          std::to_string(sim.strain()) + "; rerun the same command to " +
                          (checkpointed_step >= 0 ? "resume from the checkpoint at strain " +
                                                        std::to_string(checkpointed_strain)
                                                  : "start again (no checkpoint yet)");
        break;
      }
      if (sim.steps() >= scene.time.max_steps)
        throw DivergenceError("time.max_steps = " + std::to_string(scene.time.max_steps) + " reached at strain " +
                              std::to_string(sim.strain()));
      const StepReport report = sim.step();
      rec.add_step(sim, report);
      if (sim.strain() >= schedule.next_sample) {
        sample();
        schedule.next_sample += scene.output.sample_every;
      }
      if (sim.strain() >= schedule.next_snapshot) {
        snapshot();
        schedule.next_snapshot += scene.output.snapshot_every;
      }
      if (sim.strain() >= schedule.next_checkpoint) {
        schedule.next_checkpoint += scene.output.checkpoint_every;
        checkpoint();
      }
      progress.update(sim.strain(), sim.steps());
    }
    if (!outcome.signal) {
      if (!rec.empty()) sample();
      // The final state is always a frame, for `stribeck convert RUN/results.h5 ...` (docs/compatibility.md).
      if (sim.steps() != last_snapshot_step) snapshot();
      outcome.completed = true;
      // The final state, for branching (particles.checkpoint), unless the last periodic one is it.
      if (sim.steps() != checkpointed_step) checkpoint();
    }
  } catch (const std::exception& e) {
    // Keep what the good steps measured; the failed step itself never reached the recorder. The last
    // checkpoint stays, from before the failure.
    outcome.message = e.what();
    if (!rec.empty()) sample();
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  progress.finish();
  if (out) out->flush();
  // ParaView's view of the snapshots, before summary.json so that a completed run always has one. A failure
  // costs only the view, not the run.
  if (writer) {
    out.reset();  // closed, so that the XDMF describes the finished file
    try {
      write_particles_xdmf(outcome.results_file, scene.output.directory + "/results.xdmf");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stribeck: warning: %s\n", e.what());
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (writer) {
    nlohmann::json summary = summary_json(scene, sim, rec, outcome, wall, walls);
    summary["version"] = STRIBECK_VERSION;
    summary["units"] = summary_units();
    write_json_file(outcome.summary_file, summary);
    outcome.summary = summary;
    for (const auto& w : summary["warnings"]) std::fprintf(stderr, "stribeck: warning: %s\n", w.get<std::string>().c_str());
  }
  return outcome;
}

}  // namespace stribeck
