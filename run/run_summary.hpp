// summary.json of a run: steady-state averages with errors, counts and the wall-clock split.
#pragma once
#include <nlohmann/json.hpp>

#include "engine/observables.hpp"
#include "run/run.hpp"

namespace stribeck {
// A steady state in which more than this share of the steps reverse the velocity of the last one is an
// artefact of the step, not a flow: resolved runs measured at most 6 %, the friction chatter of a
// return mapping that never lets a sliding contact stick again reversed 70-100 % of its steps (docs/decisions.md).
constexpr double kReversalWarning = 0.2;
// Steps redone at a shorter step, per step taken, beyond which the nominal step is warned about: the retried
// settings of the stiffness sweep redo 2 % of their steps, a truncated Newton with time.retry_failed_steps
// every step four times (docs/decisions.md, "Retried steps are off by default").
constexpr double kRetryWarning = 1.0;
// The mean step over the loaded contacts' relaxation time (step/contact_stiffness_ratio, engine/microstructure.hpp)
// above which a steady state is warned about. On φ = 0.57 log decay the default step's η_r was within about 1 % of
// converged at a ratio of 8 (k_n = 10⁴, γ̂ = 10), 4 % low at 11 (k_n = 10³, γ̂ = 0.3) and 15–20 % low at 14–15
// (k_n = 10⁴ at γ̂ = 1, 10⁵ at γ̂ = 10; docs/step-targets.md).
constexpr double kContactStiffnessWarning = 10.0;
// The warning for a steady state above that ratio, for runs at the default step or a shorter displacement bound
// (where it was calibrated); empty otherwise.
std::string contact_stiffness_warning(const Scene& scene, const nlohmann::json& averages);
// The warnings of summary.json from its steady-state averages and the run's step retries per step: one text
// per problem, empty when none.
nlohmann::json run_warnings(const nlohmann::json& averages, double retries_per_step = 0);

// Hertz contacts at least this stiff need a shorter step than the default for converged averages: at k_n = 10⁵
// (φ = 0.57, γ̂ = 10) η_r converges at max_displacement = 10⁻⁴, and 10⁻³ is 15 % low (docs/step-targets.md).
constexpr double kStiffContactKn = 1e5;
constexpr double kStiffContactDisplacement = 1e-4;
// The warning for a scene whose displacement-bounded step is longer than that at such stiffness, before the run
// spends its time; empty otherwise (a fixed time.dt or time.tolerance picks its own step).
std::string stiff_step_warning(const Scene& scene);

// The cost of the averaging window (the samples with strain >= steady_from, as the averages take them): its
// strain, the steps, wall seconds and solver work counted in it, and each per unit strain. `walls` is the run's
// wall clock at every sample (results.h5 /observables/wall_seconds). Null when no sample is in the window.
nlohmann::json steady_window_json(const ObservableRecorder& rec, const std::vector<double>& walls, double from);

// wall_seconds: this process's; walls: the run's wall clock at every sample, earlier processes included.
nlohmann::json summary_json(const Scene& scene, const Simulation& sim, const ObservableRecorder& rec,
                            const RunOutcome& outcome, double wall_seconds, const std::vector<double>& walls = {});
}  // namespace stribeck
