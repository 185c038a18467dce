#include "geometry/configuration_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "geometry/lees_edwards_box.hpp"

namespace stribeck {

namespace {

constexpr double kPi = 3.14159265358979323846;

double sphere_volume(double a) { return 4.0 / 3.0 * kPi * a * a * a; }

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("configuration generator: " + what);
}

std::string str(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// std::uniform_real_distribution differs between standard libraries; the top 53 bits of the engine do not.
class UniformUnit {
 public:
  explicit UniformUnit(unsigned long seed) : engine_(static_cast<std::uint64_t>(seed)) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------------------------
// Species counts and box

void validate(const ConfigurationRequest& q) {
  if (q.radii.empty()) fail("no species radii given");
  if (q.radii.size() != q.volume_shares.size())
    fail(std::to_string(q.radii.size()) + " radii but " + std::to_string(q.volume_shares.size()) +
         " volume shares");
  for (double a : q.radii)
    if (!(a > 0.0) || !std::isfinite(a)) fail("radius " + str(a) + " is not positive");
  double share_sum = 0.0;
  for (double w : q.volume_shares) {
    if (!(w >= 0.0) || !std::isfinite(w)) fail("volume share " + str(w) + " is negative");
    share_sum += w;
  }
  if (!(share_sum > 0.0)) fail("volume shares sum to zero");
  if (!(q.volume_fraction > 0.0 && q.volume_fraction < 1.0))
    fail("volume fraction " + str(q.volume_fraction) + " is not in (0, 1)");
  if (!(q.min_gap >= 0.0) || !std::isfinite(q.min_gap)) fail("min_gap " + str(q.min_gap) + " is negative");
  if (q.count < 0) fail("count " + std::to_string(q.count) + " is negative");
  const bool box_given = q.box.x() != 0.0 || q.box.y() != 0.0 || q.box.z() != 0.0;
  if (box_given && !(q.box.minCoeff() > 0.0 && q.box.allFinite()))
    fail("box sides must all be positive (or all zero to derive a cubic box)");
  // Both would over-determine φ; silently ignoring volume_fraction would hide a scene mistake.
  if (box_given && q.count > 0) fail("give either count or box, not both");
  if (!box_given && q.count == 0) fail("give count or box");
}

// Number fraction of species k ∝ w_k / a_k³, so that species k holds the share w_k of the solid volume.
std::vector<double> number_fractions(const ConfigurationRequest& q) {
  std::vector<double> f(q.radii.size());
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = q.volume_shares[k] / (q.radii[k] * q.radii[k] * q.radii[k]);
  const double sum = std::accumulate(f.begin(), f.end(), 0.0);
  for (double& v : f) v /= sum;
  return f;
}

// Hamilton's largest-remainder apportionment of `total` among the fractions; ties go to the lower index.
std::vector<int> apportion(const std::vector<double>& fractions, int total) {
  std::vector<int> counts(fractions.size());
  std::vector<double> remainder(fractions.size());
  int assigned = 0;
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    const double ideal = fractions[k] * total;
    counts[k] = static_cast<int>(std::floor(ideal));
    remainder[k] = ideal - counts[k];
    assigned += counts[k];
  }
  // The fractions sum to 1 only to rounding; an overshoot would be a bug worth hearing about.
  if (assigned > total) fail("internal error: apportionment of " + std::to_string(total) + " overshoots");
  std::vector<std::size_t> order(fractions.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  for (std::size_t i = 0; assigned < total; i = (i + 1) % order.size(), ++assigned) ++counts[order[i]];
  return counts;
}

double solid_volume(const std::vector<int>& counts, const std::vector<double>& radii) {
  double v = 0.0;
  for (std::size_t k = 0; k < counts.size(); ++k) v += counts[k] * sphere_volume(radii[k]);
  return v;
}

struct Plan {
  std::vector<int> counts;
  Vec3 box;
};

Plan plan_from_count(const ConfigurationRequest& q) {
  Plan p;
  p.counts = apportion(number_fractions(q), q.count);
  const double side = std::cbrt(solid_volume(p.counts, q.radii) / q.volume_fraction);
  p.box = Vec3(side, side, side);
  return p;
}

// Scans totals around the ideal one; each is apportioned like plan_from_count and the closest φ wins
// (the smaller total on a tie), so the species shares stay as close to the request as the φ target allows.
Plan plan_from_box(const ConfigurationRequest& q) {
  const std::vector<double> f = number_fractions(q);
  double mean_volume = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) mean_volume += f[k] * sphere_volume(q.radii[k]);
  const double volume = q.box.x() * q.box.y() * q.box.z();
  const double ideal_total = q.volume_fraction * volume / mean_volume;
  const int span = static_cast<int>(f.size()) + 2;
  const long centre = std::lround(ideal_total);
  if (centre > std::numeric_limits<int>::max() / 2) fail("box holds too many particles");
  Plan best{{}, q.box};
  double best_error = std::numeric_limits<double>::infinity();
  for (long total = std::max(1L, centre - span); total <= centre + span; ++total) {
    std::vector<int> counts = apportion(f, static_cast<int>(total));
    const double error = std::abs(solid_volume(counts, q.radii) / volume - q.volume_fraction);
    if (error < best_error) {
      best_error = error;
      best.counts = std::move(counts);
    }
  }
  return best;
}

std::vector<double> species_radii(const std::vector<int>& counts, const std::vector<double>& radii) {
  std::vector<double> out;
  for (std::size_t k = 0; k < counts.size(); ++k) out.insert(out.end(), counts[k], radii[k]);
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Periodic neighbour search (offset 0: plain periodic minimum image)

struct Periodic {
  Vec3 L;
  Vec3 inverse;
  explicit Periodic(const Vec3& lengths) : L(lengths), inverse(lengths.cwiseInverse()) {}
  // Same convention as LeesEdwardsBox::separation at zero offset, inlined for the inner loops.
  Vec3 separation(const Vec3& xi, const Vec3& xj) const {
    Vec3 d = xj - xi;
    for (int k = 0; k < 3; ++k) d[k] -= L[k] * std::floor(d[k] * inverse[k] + 0.5);
    return d;
  }
};

using PairList = std::vector<std::pair<int, int>>;

PairList all_pairs_within(const std::vector<Vec3>& x, const std::vector<double>& r, const Periodic& box,
                          double extra) {
  PairList pairs;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double reach = r[i] + r[j] + extra;
      if (box.separation(x[i], x[j]).squaredNorm() < reach * reach) pairs.emplace_back(i, j);
    }
  return pairs;
}

// Pairs i < j with minimum-image distance below r_i + r_j + extra. Positions must lie in [0, L)^3.
// With fewer than 3 cells along a side the 27-cell stencil would visit a cell twice, so all pairs are used.
PairList pairs_within(const std::vector<Vec3>& x, const std::vector<double>& r, const Periodic& box, double extra) {
  if (x.empty()) return {};
  const double reach = 2.0 * *std::max_element(r.begin(), r.end()) + extra;
  int cells[3];
  for (int k = 0; k < 3; ++k) cells[k] = static_cast<int>(std::floor(box.L[k] / reach));
  if (std::min({cells[0], cells[1], cells[2]}) < 3) return all_pairs_within(x, r, box, extra);

  auto cell_coordinate = [&](double v, int k) { return std::min(cells[k] - 1, static_cast<int>(v * box.inverse[k] * cells[k])); };
  auto cell_index = [&](int cx, int cy, int cz) { return (cz * cells[1] + cy) * cells[0] + cx; };
  const int n = static_cast<int>(x.size());
  const int cell_count = cells[0] * cells[1] * cells[2];
  // Counting sort of particles by cell: members of cell c are sorted[start[c] .. start[c+1]).
  std::vector<int> cell_of(n), start(cell_count + 1, 0), sorted(n);
  for (int i = 0; i < n; ++i) {
    cell_of[i] = cell_index(cell_coordinate(x[i].x(), 0), cell_coordinate(x[i].y(), 1), cell_coordinate(x[i].z(), 2));
    ++start[cell_of[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = i;

  PairList pairs;
  for (int i = 0; i < n; ++i) {
    const int cx = cell_coordinate(x[i].x(), 0), cy = cell_coordinate(x[i].y(), 1), cz = cell_coordinate(x[i].z(), 2);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int c = cell_index((cx + dx + cells[0]) % cells[0], (cy + dy + cells[1]) % cells[1],
                                   (cz + dz + cells[2]) % cells[2]);
          for (int m = start[c]; m < start[c + 1]; ++m) {
            const int j = sorted[m];
            if (j <= i) continue;
            const double contact = r[i] + r[j] + extra;
            if (box.separation(x[i], x[j]).squaredNorm() < contact * contact) pairs.emplace_back(i, j);
          }
        }
  }
  return pairs;
}

void wrap_all(std::vector<Vec3>& x, const Vec3& L) {
  const LeesEdwardsBox box(L);
  for (Vec3& p : x) p = box.wrap(p);
}

// ---------------------------------------------------------------------------------------------------------
// Overlap removal: harmonic energy ½ Σ δ², δ = b_i + b_j - r > 0, minimised by FIRE (Bitzek et al. 2006)
// on a Verlet list. The radii b are the padded radii times a growth scale.

// Verlet skin of the relaxer; also bounds how small a box can be (check_box_size).
constexpr double kSkin = 0.3;

class OverlapRelaxer {
 public:
  OverlapRelaxer(std::vector<Vec3> positions, std::vector<double> padded_radii, const Vec3& box)
      : x_(std::move(positions)), base_(std::move(padded_radii)), b_(base_), box_(box),
        v_(x_.size(), Vec3::Zero()), f_(x_.size(), Vec3::Zero()) {}

  void set_scale(double s) {
    for (std::size_t i = 0; i < b_.size(); ++i) b_[i] = s * base_[i];
    rebuild();
  }

  // Runs FIRE from rest until the largest overlap is below `tolerance`; false if max_steps ran out.
  bool relax(double tolerance, long max_steps) {
    std::fill(v_.begin(), v_.end(), Vec3::Zero());
    double dt = kDtStart, alpha = kAlphaStart;
    int steps_downhill = 0;
    for (long step = 0; step < max_steps; ++step) {
      if (needs_rebuild()) rebuild();
      if (evaluate_forces() < tolerance) return true;
      const double power = dot(f_, v_);
      if (power > 0.0) {
        if (++steps_downhill > kDelay) {
          dt = std::min(dt * kDtGrow, kDtMax);
          alpha *= kAlphaShrink;
        }
      } else {
        // Uphill: step back half a step (FIRE 2.0, Guénolé et al. 2020), stop, and restart cautiously.
        for (std::size_t i = 0; i < x_.size(); ++i) x_[i] -= 0.5 * dt * v_[i];
        std::fill(v_.begin(), v_.end(), Vec3::Zero());
        steps_downhill = 0;
        dt = std::max(dt * kDtShrink, kDtMin);
        alpha = kAlphaStart;
      }
      advance(dt, alpha);
    }
    if (needs_rebuild()) rebuild();
    return evaluate_forces() < tolerance;
  }

  double largest_overlap() {
    if (needs_rebuild()) rebuild();
    return evaluate_forces();
  }

  std::vector<Vec3> wrapped_positions() const {
    std::vector<Vec3> out = x_;
    wrap_all(out, box_.L);
    return out;
  }

 private:
  static constexpr double kDtStart = 0.05, kDtMax = 0.3, kDtMin = 1e-3;
  static constexpr double kDtGrow = 1.1, kDtShrink = 0.5;
  static constexpr double kAlphaStart = 0.1, kAlphaShrink = 0.99;
  static constexpr int kDelay = 5;
  // Early on overlaps are large; a bounded step keeps particles from jumping through each other and keeps
  // the Verlet list valid for several steps.
  static constexpr double kMaxStepLength = 0.05;

  static double dot(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i].dot(b[i]);
    return s;
  }

  // Between rebuilds positions are not wrapped, so each pair keeps the image it had at the build: the
  // minimum image cannot change while displacements stay below the skin and the box exceeds twice the reach.
  void rebuild() {
    wrap_all(x_, box_.L);
    neighbours_.clear();
    for (const auto& [i, j] : pairs_within(x_, b_, box_, kSkin))
      neighbours_.push_back({i, j, box_.separation(x_[i], x_[j]) - (x_[j] - x_[i])});
    reference_ = x_;
  }

  // The list stays exact while no two particles have together moved more than the skin.
  bool needs_rebuild() const {
    double largest = 0.0;
    for (std::size_t i = 0; i < x_.size(); ++i) largest = std::max(largest, (x_[i] - reference_[i]).squaredNorm());
    return 2.0 * std::sqrt(largest) > kSkin;
  }

  // Fills f_ with the overlap forces and returns the largest overlap.
  double evaluate_forces() {
    std::fill(f_.begin(), f_.end(), Vec3::Zero());
    double largest = 0.0;
    for (const Neighbour& p : neighbours_) {
      const int i = p.i, j = p.j;
      Vec3 d = x_[j] - x_[i] + p.image;
      const double contact = b_[i] + b_[j];
      const double r2 = d.squaredNorm();
      if (r2 >= contact * contact) continue;
      double r = std::sqrt(r2);
      if (r < 1e-12) {  // coincident centres: any direction separates them
        d = Vec3(1e-12, 0, 0);
        r = 1e-12;
      }
      const double overlap = contact - r;
      largest = std::max(largest, overlap);
      const Vec3 push = (overlap / r) * d;
      f_[i] -= push;
      f_[j] += push;
    }
    return largest;
  }

  // Semi-implicit Euler step with FIRE's velocity mixing v ← (1-α) v + α |v| F/|F|.
  void advance(double dt, double alpha) {
    for (std::size_t i = 0; i < x_.size(); ++i) v_[i] += dt * f_[i];
    const double force_norm = std::sqrt(dot(f_, f_));
    if (force_norm > 0.0) {
      const double mix = alpha * std::sqrt(dot(v_, v_)) / force_norm;
      for (std::size_t i = 0; i < x_.size(); ++i) v_[i] = (1.0 - alpha) * v_[i] + mix * f_[i];
    }
    double fastest = 0.0;
    for (const Vec3& v : v_) fastest = std::max(fastest, v.squaredNorm());
    fastest = std::sqrt(fastest);
    const double h = fastest * dt > kMaxStepLength ? kMaxStepLength / fastest : dt;
    for (std::size_t i = 0; i < x_.size(); ++i) x_[i] += h * v_[i];
  }

  std::vector<Vec3> x_;
  std::vector<double> base_, b_;
  Periodic box_;
  std::vector<Vec3> v_, f_, reference_;
  struct Neighbour {
    int i, j;
    Vec3 image;  // added to x_j - x_i to give the minimum-image separation
  };
  std::vector<Neighbour> neighbours_;
};

// ---------------------------------------------------------------------------------------------------------
// Growth schedule

// Slack kept between the padded contact and the required gap: the relaxation only has to bring padded
// overlaps below half of it, which it does in finitely many steps, and the required gap then holds strictly.
constexpr double kPairSlack = 1e-3;
constexpr double kFinalTolerance = 0.5 * kPairSlack;
// Random overlaps at this φ are resolved in a few hundred steps; starting lower buys nothing.
constexpr double kStartFraction = 0.35;
// Compression per stage. Small steps let the packing reorganise between stages (a slower compression jams
// at a higher φ), and each stage only needs approximate relaxation.
constexpr double kGrowthPerStage = 0.01;
constexpr double kStageTolerance = 1e-2;
constexpr long kStageSteps = 2000;
constexpr long kFinalSteps = 100000;

double padded_fraction(const std::vector<double>& padded, const Vec3& L) {
  double v = 0.0;
  for (double b : padded) v += sphere_volume(b);
  return v / (L.x() * L.y() * L.z());
}

void check_box_size(const Vec3& L, double largest_padded) {
  // The minimum image must be unique for every pair the relaxer can see.
  const double needed = 2.0 * (2.0 * largest_padded + kSkin);
  if (L.minCoeff() < needed)
    fail("box side " + str(L.minCoeff()) + " is too small for radius " + str(largest_padded) +
         " (needs at least " + str(needed) + "); use more particles or a larger box");
}

std::vector<Vec3> random_positions(std::size_t n, const Vec3& L, unsigned long seed) {
  UniformUnit uniform(seed);
  std::vector<Vec3> x(n);
  for (Vec3& p : x) {
    const double u = uniform.next(), v = uniform.next(), w = uniform.next();
    p = Vec3(u * L.x(), v * L.y(), w * L.z());
  }
  return x;
}

// Renumbers the particles by cell, cells about kOrderCell wide, z slowest and x fastest, keeping the random order
// within a cell (a stable counting sort). Particles close in space are then close in memory, so that the per-pair
// loops of a large system (neighbour search, assembly, the matrix products of CG) gather from cache: in a random
// numbering a step of N = 10⁵ took 1.35 times as long (docs/scaling.md). Shear along x moves a particle along
// its own (z, y) row of cells, so the numbering keeps its locality over many strain units.
constexpr double kOrderCell = 2.5;
// Below this the per-particle arrays fit in cache and the numbering gained nothing measurable (N = 10⁴: the same
// within the noise); leaving smaller configurations in their random numbering keeps them, and every result
// computed from them, bit for bit what earlier versions generated.
constexpr std::size_t kSpatialOrderFrom = 10000;

void number_in_spatial_order(std::vector<Vec3>& x, std::vector<double>& radii, const Vec3& L) {
  int cells[3];
  for (int k = 0; k < 3; ++k) cells[k] = std::max(1, static_cast<int>(L[k] / kOrderCell));
  auto coordinate = [&](double v, int k) { return std::min(cells[k] - 1, static_cast<int>(v / L[k] * cells[k])); };
  const std::size_t n = x.size();
  std::vector<int> cell(n);
  std::vector<std::size_t> start(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2] + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = (coordinate(x[i].z(), 2) * cells[1] + coordinate(x[i].y(), 1)) * cells[0] + coordinate(x[i].x(), 0);
    ++start[cell[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Vec3> sorted_x(n);
  std::vector<double> sorted_radii(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t to = start[cell[i]]++;
    sorted_x[to] = x[i];
    sorted_radii[to] = radii[i];
  }
  x.swap(sorted_x);
  radii.swap(sorted_radii);
}

std::vector<Vec3> place_without_overlap(std::vector<Vec3> start, const std::vector<double>& radii, const Vec3& L,
                                        const ConfigurationRequest& q) {
  std::vector<double> padded(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) padded[i] = radii[i] + 0.5 * (q.min_gap + kPairSlack);
  check_box_size(L, *std::max_element(padded.begin(), padded.end()));
  const double target = padded_fraction(padded, L);

  OverlapRelaxer relaxer(std::move(start), padded, L);
  // Grow the spheres at fixed box: φ scales with the cube of the radius scale.
  for (double phi = std::min(kStartFraction, target); phi < target; phi = std::min(target, phi * (1.0 + kGrowthPerStage))) {
    relaxer.set_scale(std::cbrt(phi / target));
    relaxer.relax(kStageTolerance, kStageSteps);
  }
  relaxer.set_scale(1.0);
  if (!relaxer.relax(kFinalTolerance, kFinalSteps))
    fail("could not open every gap to " + str(q.min_gap) + " at volume fraction " + str(q.volume_fraction) +
         " (padded volume fraction " + str(target) + ", largest remaining overlap " +
         str(relaxer.largest_overlap()) + "); the packing is too close to jamming");
  return relaxer.wrapped_positions();
}

}  // namespace

double volume_fraction(const Configuration& config) {
  double v = 0.0;
  for (double a : config.radii) v += sphere_volume(a);
  return v / (config.box.x() * config.box.y() * config.box.z());
}

double minimum_surface_gap(const Configuration& config, double up_to) {
  const Periodic box(config.box);
  std::vector<Vec3> x = config.positions;
  wrap_all(x, config.box);
  double smallest = up_to;
  for (const auto& [i, j] : pairs_within(x, config.radii, box, up_to))
    smallest = std::min(smallest, box.separation(x[i], x[j]).norm() - config.radii[i] - config.radii[j]);
  return smallest;
}

Configuration planned_particles(const ConfigurationRequest& request) {
  validate(request);
  const Plan plan = request.count > 0 ? plan_from_count(request) : plan_from_box(request);
  Configuration config;
  config.box = plan.box;
  config.radii = species_radii(plan.counts, request.radii);
  if (config.radii.empty()) fail("the box holds no particle at volume fraction " + str(request.volume_fraction));
  return config;
}

Configuration generate_configuration(const ConfigurationRequest& request) {
  Configuration config = planned_particles(request);
  // Random centres, then (for a large system) numbered in space with their radii, so that the species stay mixed.
  std::vector<Vec3> start = random_positions(config.radii.size(), config.box, request.seed);
  if (config.radii.size() >= kSpatialOrderFrom) number_in_spatial_order(start, config.radii, config.box);
  config.positions = place_without_overlap(std::move(start), config.radii, config.box, request);

  const double gap = minimum_surface_gap(config, request.min_gap + 1.0);
  if (gap < request.min_gap)
    fail("internal check failed: smallest surface gap " + str(gap) + " is below min_gap " + str(request.min_gap));
  return config;
}

}  // namespace stribeck
