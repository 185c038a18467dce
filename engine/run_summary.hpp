// summary.json of a run: steady-state averages with errors, counts and the wall-clock split (issue 2).
#pragma once
#include <nlohmann/json.hpp>

#include "engine/observables.hpp"
#include "engine/run.hpp"

namespace stribeck {
nlohmann::json summary_json(const Scene& scene, const Simulation& sim, const ObservableRecorder& rec,
                            const RunOutcome& outcome, double wall_seconds);
}  // namespace stribeck
