// The checkpoint of a run: simulation, recorder and the run loop's schedule, bitwise, in
// output.directory/checkpoint.bin, so that a restarted run continues exactly where it stopped.
#pragma once
#include <cstdint>
#include <string>

#include "engine/observables.hpp"
#include "engine/simulation.hpp"
#include "core/scene.hpp"

namespace stribeck {

inline constexpr const char* kCheckpointFile = "checkpoint.bin";
// The run's own checkpoint: where it writes and resumes from.
inline std::string checkpoint_path(const Scene& scene) { return scene.output.directory + "/" + kCheckpointFile; }

// Run-loop state that a checkpoint carries besides the simulation and the recorder.
struct Schedule {
  double next_sample = 0, next_snapshot = 0, next_checkpoint = 0;
  std::int64_t snapshots = 1;  // frames in the results file, the initial one included
};

// Also restarts the solver's state (a kept factor), which a checkpoint cannot hold, so that resuming from
// it repeats the uninterrupted run bitwise.
void write_checkpoint(const Scene& scene, Simulation& sim, const ObservableRecorder& rec, const Schedule& s);
// True when a checkpoint of this very scene was found and restored; a checkpoint of another scene throws.
bool restore_checkpoint(const Scene& scene, Simulation& sim, ObservableRecorder& rec, Schedule& s);
// particles.checkpoint: a new run from another run's state. The simulation is restored and its clock
// (strain, time, steps) restarted; the recorder and the schedule start afresh, and the rate is this scene's.
void branch_from_checkpoint(const Scene& scene, Simulation& sim);

}  // namespace stribeck
