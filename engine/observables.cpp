#include "engine/observables.hpp"

#include <algorithm>

namespace stribeck {

namespace {
const char* group_name(StressGroup g) {
  switch (g) {
    case StressGroup::hydrodynamic: return "hydrodynamic";
    case StressGroup::contact: return "contact";
    case StressGroup::noncontact: return "noncontact";
  }
  return "?";
}
}  // namespace

void ObservableRecorder::accumulate(const std::string& name, double value, double weight) {
  sums_[name] += value * weight;
}

void ObservableRecorder::add_step(const Simulation& sim, const StepReport& report) {
  const double w = report.dt;
  const double rate = sim.shear_rate();
  const StressBreakdown& s = sim.stress();
  const Mat3 total = s.total();
  accumulate("eta_r/total", relative_viscosity(total, rate), w);
  accumulate("eta_r/solvent", relative_viscosity(s.solvent, rate), w);
  for (StressGroup g : {StressGroup::hydrodynamic, StressGroup::contact, StressGroup::noncontact})
    accumulate(std::string("eta_r/") + group_name(g), relative_viscosity(s.group_total(g), rate), w);
  for (std::size_t c = 0; c < s.names.size(); ++c)
    accumulate("eta_r/component/" + s.names[c], relative_viscosity(s.by_component[c], rate), w);
  const Mat3 particle = total - s.solvent;
  accumulate("N1", total(0, 0) - total(1, 1), w);
  accumulate("N2", total(1, 1) - total(2, 2), w);
  accumulate("pressure", -particle.trace() / 3.0, w);
  accumulate("shear_stress", total(0, 1), w);
  accumulate("max_overlap", report.max_overlap, w);
  weight_ += w;
  ++steps_in_interval_;
  interval_residual_ = std::max(interval_residual_, report.solve.relative_residual);
  max_residual_ = std::max(max_residual_, report.solve.relative_residual);
  fixed_point_passes_ += report.fixed_point_passes;
  if (report.solve.fell_back) ++fallbacks_;
}

std::map<std::string, double> ObservableRecorder::close_interval(const Simulation& sim) {
  std::map<std::string, double> out;
  for (const auto& [name, sum] : sums_) out[name] = sum / weight_;
  out["dt"] = weight_ / steps_in_interval_;
  out["solver/max_relative_residual"] = interval_residual_;
  strains_.push_back(sim.strain());
  for (const auto& [name, v] : out) series_[name].push_back(v);
  sums_.clear();
  weight_ = 0;
  steps_in_interval_ = 0;
  interval_residual_ = 0;
  return out;
}

}  // namespace stribeck
