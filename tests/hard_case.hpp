// The hard-case checker of the stability label (docs/stability.md). A case runs a long step over the whole
// strain and, from states that run passes through, paired windows of the long step and of a resolved step
// (10⁻³). Conditions that a chaotic trajectory would make meaningless as absolute numbers (overlap, η_r,
// oscillation) compare the paired windows; the rest hold over every step of the long run.
#pragma once

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/binary_archive.hpp"
#include "engine/energy_budget.hpp"
#include "engine/microstructure.hpp"
#include "engine/simulation.hpp"
#include "engine/stress.hpp"
#include "io/scene_reader.hpp"
#include "run/initial_configuration.hpp"

namespace stribeck::hard {

// What the checker keeps of one step.
struct StepRecord {
  double strain = 0, dt = 0, eta = 0;
  double overlap = 0;   // largest base-sphere overlap at the start of the step
  double residual = 0;  // nonlinear force balance at the end-of-step positions, relative to the force scale
  int retries = 0;
  bool newton_unconverged = false;
  long reversals = 0, particles = 0;  // particles whose non-affine velocity reversed since the last step
  double contact_number = 0, sliding_fraction = 0;
};

// One run or window.
struct Series {
  std::vector<StepRecord> steps;
  bool diverged = false;
  std::string diagnostic;
  double start_strain = 0, end_strain = 0, seconds = 0;
  // Energy over every step but the last, and the stored energy at the start of the first and the last step.
  double input = 0, dissipation = 0, stored_power = 0, imbalance = 0, time = 0;
  double stored_first = 0, stored_last = 0;
  long sliding_contact_steps = 0, negative_slips = 0;
  double least_slip = std::numeric_limits<double>::infinity();
  std::vector<std::string> states;  // checkpoint files written at the requested strains

  double strain_covered() const { return end_strain - start_strain; }
  double steps_per_strain() const { return strain_covered() > 0 ? steps.size() / strain_covered() : 0; }
  template <class F>
  double dt_mean(F f) const {  // dt-weighted mean of a per-step quantity
    double w = 0, s = 0;
    for (const StepRecord& r : steps) {
      w += r.dt;
      s += r.dt * f(r);
    }
    return w > 0 ? s / w : 0;
  }
  double eta() const { return dt_mean([](const StepRecord& r) { return r.eta; }); }
  double contact_number() const { return dt_mean([](const StepRecord& r) { return r.contact_number; }); }
  double sliding_fraction() const { return dt_mean([](const StepRecord& r) { return r.sliding_fraction; }); }
};

// The force scale of a step: the largest sum of the non-hydrodynamic normal forces on one pair, at least F_r.
inline double force_scale(const Assembler& assembler) {
  double scale = 1.0;
  for (std::size_t p = 0; p < assembler.pair_count(); ++p) {
    double pair = 0;
    for (std::size_t c = 0; c < assembler.components().size(); ++c) {
      const PairResponse& r = assembler.response(c, p);
      if (!r.has_resistance) pair += std::abs(r.normal_force);
    }
    scale = std::max(scale, pair);
  }
  return scale;
}

// Condition 1's measure: the nonlinear end-of-step force balance (every normal law at the separation the step
// produced, Assembler::exact_residual) of the step just taken, its largest entry over the force scale.
inline double end_of_step_residual(const Simulation& sim) {
  return sim.assembler().exact_residual(sim.velocity()).cwiseAbs().maxCoeff() / force_scale(sim.assembler());
}

// Runs `sim` until strain `until` (from wherever it is), recording every step and writing a state to
// `state_prefix`<k>.bin when the strain first reaches save_at[k].
inline Series advance(Simulation& sim, const Scene& scene, double until, const std::vector<double>& save_at = {},
                      const std::string& state_prefix = "") {
  Series s;
  s.start_strain = sim.strain();
  const double h_r = contact_section(scene) ? contact_section(scene)->asperity_height : 0.01;
  const int n = static_cast<int>(sim.radii().size());
  std::size_t next_save = 0;
  const auto t0 = std::chrono::steady_clock::now();
  bool have_last = false;
  EnergyRates last;
  double last_dt = 0;
  try {
    while (sim.strain() < until) {
      while (next_save < save_at.size() && sim.strain() >= save_at[next_save]) {
        const std::string path = state_prefix + std::to_string(next_save) + ".bin";
        ArchiveWriter out(path);
        sim.save(out);
        out.commit();
        sim.start_solver_afresh();
        s.states.push_back(path);
        ++next_save;
      }
      const Eigen::VectorXd before = sim.velocity();
      const StepReport report = sim.step();
      const Assembler& a = sim.assembler();
      StepRecord r;
      r.strain = report.start_strain;
      r.dt = report.dt;
      r.eta = relative_viscosity(sim.stress().total(), sim.shear_rate());
      r.overlap = report.max_overlap;
      r.residual = end_of_step_residual(sim);
      r.retries = report.retries;
      r.newton_unconverged = report.newton_unconverged;
      if (!s.steps.empty()) {
        r.particles = n;
        for (int i = 0; i < n; ++i)
          if (sim.velocity().segment<3>(6 * i).dot(before.segment<3>(6 * i)) < 0) ++r.reversals;
      }
      const Microstructure m = measure_microstructure(a, h_r, n);
      r.contact_number = m.contact_number;
      r.sliding_fraction = m.sliding_fraction;
      // The budget of the previous step runs from its start to this step's start.
      const double e_start = stored_energy(a);
      if (have_last) {
        s.input += last.input * last_dt;
        s.dissipation += last.dissipation() * last_dt;
        s.stored_power += (last.normal + last.spring) * last_dt;
        s.imbalance += last.imbalance() * last_dt;
        s.time += last_dt;
        s.sliding_contact_steps += last.sliding_contacts;
        s.negative_slips += last.negative_slips;
        s.least_slip = std::min(s.least_slip, last.least_slip);
      } else {
        s.stored_first = e_start;
      }
      s.stored_last = e_start;
      last = energy_rates(a, sim.velocity(), sim.radii(), sim.stress(), sim.box().volume(), sim.shear_rate());
      last_dt = report.dt;
      have_last = true;
      s.steps.push_back(r);
    }
  } catch (const DivergenceError& e) {
    s.diverged = true;
    s.diagnostic = e.what();
  }
  s.end_strain = sim.strain();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

// A scene from a file under cases/ and override lists.
inline Scene case_scene(const std::string& file, std::vector<std::string> overrides,
                        const std::vector<std::string>& more) {
  overrides.insert(overrides.end(), more.begin(), more.end());
  return read_scene(std::string(STRIBECK_SOURCE_DIR) + "/cases/" + file, overrides);
}

// A window of `strain` from a state written by advance, with `scene`'s settings.
inline Series window(const Scene& scene, const Configuration& start, const std::string& state, double strain) {
  Simulation sim(scene, start);
  ArchiveReader in(state);
  sim.restore(in);
  sim.restart_clock();
  sim.set_shear_rate(scene.flow.shear_rate);
  return advance(sim, scene, strain);
}

struct CaseSpec {
  std::string name;
  std::string scene_file;                 // under cases/
  std::vector<std::string> state;         // φ, rate, laws, box: what both steps share
  std::vector<std::string> long_step;     // the long step and its recommended settings
  std::vector<std::string> resolved_step{"time.max_displacement=1e-3"};
  double strain = 2.0;
  std::vector<double> window_starts{0.4, 0.8, 1.2, 1.6};
  double window = 0.1;
  double eta_tolerance = 0.05;
  bool newton = true;  // the long step runs Newton: its unconverged fraction must be 0
};

struct CaseResult {
  CaseSpec spec;
  Series long_run;
  std::vector<Series> long_windows, resolved_windows;
  double seconds = 0;
};

inline std::string scratch_directory(const std::string& name) {
  std::string tag;
  for (char c : name) tag += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  const auto dir = std::filesystem::temp_directory_path() / ("stribeck-hard-case-" + tag);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline CaseResult run_case(const CaseSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult out;
  out.spec = spec;
  const Scene long_scene = case_scene(spec.scene_file, spec.state, spec.long_step);
  const Scene resolved_scene = case_scene(spec.scene_file, spec.state, spec.resolved_step);
  const Configuration start = initial_configuration(long_scene);
  const std::string dir = scratch_directory(spec.name);
  {
    Simulation sim(long_scene, start);
    out.long_run = advance(sim, long_scene, spec.strain, spec.window_starts, dir + "/state");
  }
  for (const std::string& state : out.long_run.states) {
    out.resolved_windows.push_back(window(resolved_scene, start, state, spec.window));
    out.long_windows.push_back(window(long_scene, start, state, spec.window));
  }
  std::filesystem::remove_all(dir);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// ------------------------------------------------------------------------------------------------
// The conditions (docs/stability.md, "Pass conditions").

struct Condition {
  std::string what, measured;
  bool pass = false;
};

inline std::string fmt(double v, int digits = 3) {
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

inline std::vector<double> overlaps(const std::vector<Series>& windows) {
  std::vector<double> o;
  for (const Series& w : windows)
    for (const StepRecord& r : w.steps) o.push_back(r.overlap);
  std::sort(o.begin(), o.end());
  return o;
}

inline double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * sorted.size()));
  return sorted[std::min(sorted.size() - 1, k > 0 ? k - 1 : 0)];
}

inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

inline double reversal_fraction(const std::vector<Series>& windows) {
  long rev = 0, all = 0;
  for (const Series& w : windows)
    for (const StepRecord& r : w.steps) {
      rev += r.reversals;
      all += r.particles;
    }
  return all > 0 ? double(rev) / all : 0;
}

template <class F>
double pooled(const std::vector<Series>& windows, F f) {  // time-weighted mean over windows
  double w = 0, s = 0;
  for (const Series& x : windows) {
    double t = 0;
    for (const StepRecord& r : x.steps) t += r.dt;
    w += t;
    s += t * f(x);
  }
  return w > 0 ? s / w : 0;
}

inline std::vector<Condition> judge(const CaseResult& c, double h_r) {
  std::vector<Condition> out;
  const Series& L = c.long_run;
  const bool windows_ok = c.long_windows.size() >= 3 && c.resolved_windows.size() == c.long_windows.size() &&
                          std::none_of(c.long_windows.begin(), c.long_windows.end(), [](const Series& s) { return s.diverged; }) &&
                          std::none_of(c.resolved_windows.begin(), c.resolved_windows.end(), [](const Series& s) { return s.diverged; });
  // 1. Force balance at the end-of-step positions.
  {
    double worst = 0;
    long above = 0;
    for (const StepRecord& r : L.steps) {
      worst = std::max(worst, r.residual);
      if (!(r.residual <= 1e-6)) ++above;
    }
    std::vector<double> res;
    for (const StepRecord& r : L.steps) res.push_back(r.residual);
    std::sort(res.begin(), res.end());
    out.push_back({"1 force balance ≤ 1e-6 every step",
                   "worst " + fmt(worst) + ", median " + fmt(percentile(res, 0.5)) + ", " +
                       fmt(100.0 * above / std::max<std::size_t>(1, L.steps.size())) + " % of steps above",
                   !L.steps.empty() && above == 0});
  }
  // 2. No runaway.
  {
    long retried = 0, unconverged = 0;
    for (const StepRecord& r : L.steps) {
      retried += r.retries;
      unconverged += r.newton_unconverged;
    }
    const double n = std::max<std::size_t>(1, L.steps.size());
    const bool pass = !L.diverged && retried <= 0.02 * n && (!c.spec.newton || unconverged == 0);
    out.push_back({"2 no runaway",
                   std::string(L.diverged ? "stopped: " + L.diagnostic + "; " : "no stop; ") + "redone " +
                       fmt(100.0 * retried / n) + " %, Newton unconverged " + fmt(100.0 * unconverged / n) + " %",
                   pass});
  }
  // 3. Overlap against the resolved windows.
  if (windows_ok) {
    const std::vector<double> lo = overlaps(c.long_windows), ro = overlaps(c.resolved_windows);
    const double lm = mean(lo), rm = mean(ro), lp = percentile(lo, 0.999), rp = percentile(ro, 0.999);
    const double lw = lo.back(), rw = ro.back();
    const bool pass = lm <= 1.3 * rm + 0.05 * h_r && lp <= 1.3 * rp + 0.05 * h_r && lw <= 1.5 * rw && lw < h_r;
    out.push_back({"3 overlap vs resolved", "mean " + fmt(lm) + " vs " + fmt(rm) + ", p99.9 " + fmt(lp) + " vs " +
                                                fmt(rp) + ", worst " + fmt(lw) + " vs " + fmt(rw),
                   pass});
  } else {
    out.push_back({"3 overlap vs resolved", "not measured: fewer than 3 paired windows", false});
  }
  // 4. Accuracy over the paired windows.
  if (windows_ok) {
    const double le = pooled(c.long_windows, [](const Series& s) { return s.eta(); });
    const double re = pooled(c.resolved_windows, [](const Series& s) { return s.eta(); });
    const double lz = pooled(c.long_windows, [](const Series& s) { return s.contact_number(); });
    const double rz = pooled(c.resolved_windows, [](const Series& s) { return s.contact_number(); });
    const double ls = pooled(c.long_windows, [](const Series& s) { return s.sliding_fraction(); });
    const double rs = pooled(c.resolved_windows, [](const Series& s) { return s.sliding_fraction(); });
    const double de = le / re - 1;
    double worst_window = 0;
    for (std::size_t k = 0; k < c.long_windows.size(); ++k)
      worst_window = std::max(worst_window, std::abs(c.long_windows[k].eta() / c.resolved_windows[k].eta() - 1));
    const bool pass = std::abs(de) <= c.spec.eta_tolerance && std::abs(lz - rz) <= 0.1 && std::abs(ls - rs) <= 0.03;
    out.push_back({"4 accuracy (|Δη_r| ≤ " + fmt(100 * c.spec.eta_tolerance) + " %)",
                   "η_r " + fmt(le, 4) + " vs " + fmt(re, 4) + " (" + fmt(100 * de, 2) + " %, worst window " +
                       fmt(100 * worst_window, 2) + " %), Z " + fmt(lz) + " vs " + fmt(rz) + ", sliding " + fmt(ls) +
                       " vs " + fmt(rs),
                   pass});
  } else {
    out.push_back({"4 accuracy", "not measured: fewer than 3 paired windows", false});
  }
  // 5. Energy balance over the long run, and slip work.
  {
    const double stored_change = L.stored_last - L.stored_first;
    const double in = L.input, dissipated = L.dissipation;
    const double gap = in != 0 ? (in - dissipated - stored_change) / in : 1.0;
    const double solve_gap = in != 0 ? L.imbalance / in : 1.0;
    const bool pass = std::abs(gap) <= 0.02 && L.negative_slips == 0 && L.time > 0;
    // For context, not a condition: how often the resolved step's sliding contacts do negative work.
    long resolved_negative = 0, resolved_sliding = 0;
    for (const Series& w : c.resolved_windows) {
      resolved_negative += w.negative_slips;
      resolved_sliding += w.sliding_contact_steps;
    }
    out.push_back({"5 energy balance ≤ 2 %, slip work ≥ 0",
                   "in − dissipated − ΔE_stored = " + fmt(100 * gap, 3) + " % of input (solve's own split " +
                       fmt(100 * solve_gap, 2) + " %); negative slip " + std::to_string(L.negative_slips) + " of " +
                       std::to_string(L.sliding_contact_steps) + " sliding contact-steps (resolved windows " +
                       std::to_string(resolved_negative) + " of " + std::to_string(resolved_sliding) + ")",
                   pass});
  }
  // 6. No oscillation.
  if (windows_ok) {
    const double lr = reversal_fraction(c.long_windows), rr = reversal_fraction(c.resolved_windows);
    out.push_back({"6 velocity reversals ≤ max(2× resolved, 5 %)",
                   fmt(100 * lr) + " % vs " + fmt(100 * rr) + " %", lr <= std::max(2 * rr, 0.05)});
  } else {
    out.push_back({"6 velocity reversals", "not measured: fewer than 3 paired windows", false});
  }
  // 7. Worth it.
  if (windows_ok) {
    double steps = 0, strain = 0;
    for (const Series& w : c.resolved_windows) {
      steps += w.steps.size();
      strain += w.strain_covered();
    }
    const double resolved = steps / strain, long_rate = L.steps_per_strain();
    out.push_back({"7 steps per strain ≤ 0.2× resolved",
                   fmt(long_rate, 4) + " vs " + fmt(resolved, 4) + " (" + fmt(long_rate / resolved) + "×)",
                   long_rate <= 0.2 * resolved});
  } else {
    out.push_back({"7 steps per strain", "not measured: fewer than 3 paired windows", false});
  }
  return out;
}

inline void print(const CaseResult& c, const std::vector<Condition>& conditions) {
  std::cout << "\n=== hard case: " << c.spec.name << " (" << fmt(c.seconds, 4) << " s; long run " << fmt(c.long_run.seconds, 4)
            << " s, " << c.long_run.steps.size() << " steps to strain " << fmt(c.long_run.end_strain) << "; "
            << c.long_windows.size() << " windows of " << c.spec.window << ")\n";
  for (const Condition& k : conditions)
    std::cout << "  " << (k.pass ? "pass" : "FAIL") << " | " << k.what << " | " << k.measured << "\n";
  std::cout << std::flush;
}

}  // namespace stribeck::hard
