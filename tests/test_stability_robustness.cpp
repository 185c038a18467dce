// S4 of the hard-case suite (docs/stability.md): packings above this model's jamming points. No step keeps them
// below h_r, so they are checked for robustness only: over 0.3 strain the long step must finish or stop cleanly
// on the divergence checks with its diagnostic, and up to where it stops its η_r(γ) and overlap(γ) stay within
// 25 % of a resolved run from the same configuration.
#include <catch2/catch.hpp>

#include "tests/hard_case.hpp"

using namespace stribeck;
using namespace stribeck::hard;

namespace {

constexpr double kStrain = 0.3, kBin = 0.05, kTolerance = 0.25, kAsperityHeight = 0.01;

// dt-weighted means of η_r and of the per-step largest overlap over strain bins [k kBin, (k+1) kBin).
struct Binned {
  std::vector<double> eta, overlap;
};
Binned bin(const Series& s) {
  const int bins = static_cast<int>(std::round(kStrain / kBin));
  std::vector<double> w(bins, 0), e(bins, 0), o(bins, 0);
  for (const StepRecord& r : s.steps) {
    const int k = static_cast<int>(r.strain / kBin);
    if (k < 0 || k >= bins) continue;
    w[k] += r.dt;
    e[k] += r.dt * r.eta;
    o[k] += r.dt * r.overlap;
  }
  Binned b;
  // Only bins both runs filled completely: a run that stopped inside a bin has not covered it.
  const int full = static_cast<int>(std::floor(s.end_strain / kBin + 1e-9));
  for (int k = 0; k < std::min(bins, full); ++k) {
    b.eta.push_back(e[k] / w[k]);
    b.overlap.push_back(o[k] / w[k]);
  }
  return b;
}

void robust(const std::string& name, const std::string& file, const std::vector<std::string>& state,
            const std::vector<std::string>& long_step) {
  std::vector<std::string> strain = {"flow.strain=" + fmt(kStrain)};
  const Scene long_scene = case_scene(file, state, long_step);
  const Scene resolved_scene = case_scene(file, state, {"time.max_displacement=1e-3"});
  const Configuration start = initial_configuration(long_scene);
  Series longer, resolved;
  {
    Simulation sim(long_scene, start);
    longer = advance(sim, long_scene, kStrain);
  }
  {
    Simulation sim(resolved_scene, start);
    resolved = advance(sim, resolved_scene, kStrain);
  }
  const Binned lb = bin(longer), rb = bin(resolved);
  std::cout << "\n=== hard case: " << name << " (long " << fmt(longer.seconds, 4) << " s, " << longer.steps.size()
            << " steps to " << fmt(longer.end_strain) << (longer.diverged ? ", stopped: " + longer.diagnostic : "")
            << "; resolved " << fmt(resolved.seconds, 4) << " s, " << resolved.steps.size() << " steps to "
            << fmt(resolved.end_strain) << (resolved.diverged ? ", stopped: " + resolved.diagnostic : "") << ")\n";
  const std::size_t common = std::min(lb.eta.size(), rb.eta.size());
  double worst_eta = 0, worst_overlap = 0;
  for (std::size_t k = 0; k < common; ++k) {
    // Overlaps below 0.05 h_r in both runs (condition 3's absolute allowance) count as equal.
    const bool both_small = std::max(lb.overlap[k], rb.overlap[k]) < 0.05 * kAsperityHeight;
    const double de = lb.eta[k] / rb.eta[k] - 1, dov = both_small ? 0.0 : lb.overlap[k] / rb.overlap[k] - 1;
    worst_eta = std::max(worst_eta, std::abs(de));
    worst_overlap = std::max(worst_overlap, std::abs(dov));
    std::cout << "  strain " << fmt(k * kBin) << "–" << fmt((k + 1) * kBin) << ": η_r " << fmt(lb.eta[k], 4) << " vs "
              << fmt(rb.eta[k], 4) << " (" << fmt(100 * de, 3) << " %), overlap " << fmt(lb.overlap[k], 3) << " vs "
              << fmt(rb.overlap[k], 3) << " (" << fmt(100 * dov, 3) << " %)\n";
  }
  std::cout << "  " << ((worst_eta <= kTolerance && worst_overlap <= kTolerance) ? "pass" : "FAIL")
            << " | within 25 % up to the stop | worst η_r " << fmt(100 * worst_eta, 3) << " %, worst overlap "
            << fmt(100 * worst_overlap, 3) << " % over " << common << " bins of " << kBin << "\n"
            << std::flush;
  INFO(name);
  // Finished, or stopped by the divergence checks with a diagnostic naming step and strain.
  if (longer.diverged) CHECK(longer.diagnostic.find("strain") != std::string::npos);
  else CHECK(longer.end_strain >= kStrain);
  REQUIRE(common >= 1);
  CHECK(worst_eta <= kTolerance);
  CHECK(worst_overlap <= kTolerance);
}

}  // namespace

TEST_CASE("S4 φ = 0.60 constant μ = 1 at γ̂ = 10: finishes or stops cleanly and stays within 25 % of resolved", "[stability]") {
  robust("S4 φ = 0.60 μ = 1, k_n = 1e3, γ̂ = 10", "paper/phi057_log_decay.toml",
         {"particles.box=11", "particles.volume_fraction=0.60", "contact.friction=constant", "contact.mu=1",
          "flow.shear_rate=10"},
         {"time.max_displacement=0.01", "time.newton_iterations=2"});
}

TEST_CASE("S4 φ = 0.64 frictionless at γ̂ = 1: finishes or stops cleanly and stays within 25 % of resolved", "[stability]") {
  robust("S4 φ = 0.64 frictionless, k_n = 1e3, γ̂ = 1", "frictionless.toml",
         {"particles.box=11", "particles.volume_fraction=0.64", "particles.min_gap=0.0", "flow.shear_rate=1"},
         {"time.max_displacement=0.01", "time.newton_iterations=2"});
}
