#include "engine/observables.hpp"

#include <algorithm>
#include <limits>

#include "engine/microstructure.hpp"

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

void ObservableRecorder::accumulate(const std::string& name, const std::vector<double>& values, double weight) {
  std::vector<double>& sum = histogram_sums_[name];
  sum.resize(values.size(), 0.0);
  for (std::size_t k = 0; k < values.size(); ++k) sum[k] += values[k] * weight;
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
  for (const auto& [name, sigma] : s.details) accumulate("eta_r/component/" + name, relative_viscosity(sigma, rate), w);
  const Microstructure m =
      measure_microstructure(sim.assembler(), asperity_height_, static_cast<int>(sim.positions().size()));
  accumulate("microstructure/contact_number", m.contact_number, w);
  accumulate("microstructure/sliding_fraction", m.sliding_fraction, w);
  accumulate("microstructure/gap_pdf", m.gap_pdf, w);
  accumulate("microstructure/gap_pdf_contact", m.gap_contact_pdf, w);
  if (m.contacts > 0) accumulate("microstructure/mu_pdf", m.mu_pdf, w);
  const Mat3 particle = total - s.solvent;
  accumulate("N1", total(0, 0) - total(1, 1), w);
  accumulate("N2", total(1, 1) - total(2, 2), w);
  accumulate("pressure", -particle.trace() / 3.0, w);
  accumulate("shear_stress", total(0, 1), w);
  accumulate("max_overlap", report.max_overlap, w);
  accumulate("shear_rate", rate, w);
  // Solver cost and step-to-step velocity correlation, unweighted: means over steps, not over time.
  per_step_sums_["solver/iterations"] += report.solve.iterations;
  per_step_sums_["solver/factorizations"] += report.factorizations;
  // Every interval, zero included: the series must stay aligned with the sample strains (restart replay).
  per_step_sums_["solver/outer_iterations"] += report.solve.outer_iterations;
  per_step_sums_["solver/seconds_per_step"] +=
      report.solve.seconds_analysis + report.solve.seconds_factorization + report.solve.seconds_solve;
  per_step_sums_["velocity/correlation"] += report.velocity_correlation;
  per_step_sums_["step/contact_stiffness_ratio"] += m.contact_stiffness_ratio;
  per_step_sums_["velocity/reversal_fraction"] += report.velocity_correlation < 0 ? 1.0 : 0.0;
  per_step_sums_["newton/unconverged_fraction"] += report.newton_unconverged ? 1.0 : 0.0;
  weight_ += w;
  ++steps_in_interval_;
  interval_residual_ = std::max(interval_residual_, report.solve.relative_residual);
  max_residual_ = std::max(max_residual_, report.solve.relative_residual);
  interval_overlap_ = std::max(interval_overlap_, report.max_overlap);
  if (report.max_overlap > worst_overlap_.value)
    worst_overlap_ = {report.max_overlap, report.start_strain, report.start_step};
  fixed_point_passes_ += report.fixed_point_passes;
  if (report.fixed_point_passes > 0) ++steps_with_passes_;
  step_retries_ += report.retries;
  newton_iterations_ += report.newton_iterations;
  outer_iterations_ += report.solve.outer_iterations;
  if (report.newton_iterations > 0) ++steps_with_newton_;
  if (report.solve.fell_back) ++fallbacks_;
}

std::map<std::string, double> ObservableRecorder::close_interval(const Simulation& sim) {
  std::map<std::string, double> out;
  for (const auto& [name, sum] : sums_) out[name] = sum / weight_;
  out["dt"] = weight_ / steps_in_interval_;
  for (auto& [name, sum] : per_step_sums_) out[name] = sum / steps_in_interval_;
  per_step_sums_.clear();
  out["solver/max_relative_residual"] = interval_residual_;
  out["worst_overlap"] = interval_overlap_;
  out["lees_edwards_offset"] = sim.box().offset();
  last_histograms_.clear();
  for (auto& [name, sum] : histogram_sums_) {
    std::vector<double> mean = sum;
    for (double& v : mean) v /= weight_;
    last_histograms_[name] = mean;
  }
  histogram_sums_.clear();
  histogram_history_.push_back(last_histograms_);
  strains_.push_back(sim.strain());
  steps_.push_back(double(sim.steps()));
  times_.push_back(sim.time());
  for (const auto& [name, v] : out) {
    // An observable that starts late (absent from earlier intervals) is padded with gaps, so that every
    // series stays aligned with the sample strains for the restart replay.
    std::vector<double>& series = series_[name];
    series.resize(strains_.size() - 1, std::numeric_limits<double>::quiet_NaN());
    series.push_back(v);
  }
  sums_.clear();
  weight_ = 0;
  steps_in_interval_ = 0;
  interval_residual_ = 0;
  interval_overlap_ = 0;
  return out;
}

void ObservableRecorder::save(ArchiveWriter& out) const {
  out.put(sums_);
  out.put(per_step_sums_);
  out.put(histogram_sums_);
  out.put(last_histograms_);
  out.put(std::int64_t(histogram_history_.size()));
  for (const auto& h : histogram_history_) out.put(h);
  out.put(weight_);
  out.put(std::int64_t(steps_in_interval_));
  out.put(interval_residual_);
  out.put(interval_overlap_);
  out.put(strains_);
  out.put(steps_);
  out.put(times_);
  out.put(series_);
  for (long v : {fixed_point_passes_, fallbacks_, steps_with_passes_, step_retries_, newton_iterations_, steps_with_newton_,
                 outer_iterations_})
    out.put(std::int64_t(v));
  out.put(max_residual_);
  out.put(worst_overlap_.value);
  out.put(worst_overlap_.strain);
  out.put(std::int64_t(worst_overlap_.step));
}

void ObservableRecorder::restore(ArchiveReader& in) {
  sums_ = in.get_map();
  per_step_sums_ = in.get_map();
  histogram_sums_ = in.get_vector_map();
  last_histograms_ = in.get_vector_map();
  histogram_history_.resize(in.get_count(8));  // bounded by the bytes left in the file
  for (auto& h : histogram_history_) h = in.get_vector_map();
  weight_ = in.get_double();
  steps_in_interval_ = in.get_int();
  interval_residual_ = in.get_double();
  interval_overlap_ = in.get_double();
  strains_ = in.get_doubles();
  steps_ = in.get_doubles();
  times_ = in.get_doubles();
  series_ = in.get_vector_map();
  for (long* v : {&fixed_point_passes_, &fallbacks_, &steps_with_passes_, &step_retries_, &newton_iterations_,
                  &steps_with_newton_, &outer_iterations_})
    *v = in.get_int();
  max_residual_ = in.get_double();
  worst_overlap_.value = in.get_double();
  worst_overlap_.strain = in.get_double();
  worst_overlap_.step = in.get_int();
}

std::map<std::string, std::vector<double>> ObservableRecorder::steady_histograms(double from) const {
  std::map<std::string, std::vector<double>> sum;
  std::map<std::string, int> count;
  for (std::size_t k = 0; k < strains_.size(); ++k) {
    if (strains_[k] < from) continue;
    for (const auto& [name, h] : histogram_history_[k]) {
      auto& s = sum[name];
      s.resize(h.size(), 0.0);
      for (std::size_t b = 0; b < h.size(); ++b) s[b] += h[b];
      ++count[name];
    }
  }
  for (auto& [name, s] : sum)
    for (double& v : s) v /= count[name];
  return sum;
}

}  // namespace stribeck
