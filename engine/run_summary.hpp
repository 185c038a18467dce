// summary.json of a run: steady-state averages with errors, counts and the wall-clock split (issue 2).
#pragma once
#include <nlohmann/json.hpp>

#include "engine/observables.hpp"
#include "engine/run.hpp"

namespace stribeck {
// A steady state in which more than this share of the steps reverse the velocity of the last one is an
// artefact of the step, not a flow: resolved runs measured at most 6 %, the friction chatter that the
// return mapping had until session 5 reversed 70-100 % of its steps (README, k_n calibration).
constexpr double kReversalWarning = 0.2;
// The warnings of summary.json from its steady-state averages: one text per problem, empty when none.
nlohmann::json run_warnings(const nlohmann::json& averages);

nlohmann::json summary_json(const Scene& scene, const Simulation& sim, const ObservableRecorder& rec,
                            const RunOutcome& outcome, double wall_seconds);
}  // namespace stribeck
