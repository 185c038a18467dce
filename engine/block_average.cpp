#include "engine/block_average.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stribeck {

namespace {

constexpr std::size_t kMinBlocksConservative = 8;

// Summing deviations from the first value keeps a constant series exactly constant (its mean is then that value,
// its variance exactly 0) and avoids cancellation for series with a large offset, such as a viscosity near 10^3.
double shifted_mean(const std::vector<double>& x) {
  const double x0 = x.front();
  double s = 0.0;
  for (double v : x) s += v - x0;
  return x0 + s / static_cast<double>(x.size());
}

}  // namespace

std::vector<BlockLevel> blocking_levels(const std::vector<double>& series) {
  std::vector<BlockLevel> levels;
  std::vector<double> x = series;
  std::size_t block_size = 1;
  while (x.size() >= 2) {
    const double n = static_cast<double>(x.size());
    const double m = shifted_mean(x);
    double c0 = 0.0;
    for (double v : x) c0 += (v - m) * (v - m);
    c0 /= n;
    const double err = std::sqrt(c0 / (n - 1.0));
    levels.push_back({block_size, x.size(), err, err / std::sqrt(2.0 * (n - 1.0))});

    const std::size_t half = x.size() / 2;
    for (std::size_t i = 0; i < half; ++i) x[i] = 0.5 * (x[2 * i] + x[2 * i + 1]);
    x.resize(half);
    block_size *= 2;
  }
  return levels;
}

MeanError block_average(const std::vector<double>& series, BlockRule rule) {
  const std::size_t n = series.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n == 0) return {nan, 0.0, 0, 1, false};
  const double mean = shifted_mean(series);
  if (n < 2) return {mean, 0.0, n, 1, false};
  if (!std::isfinite(mean)) return {mean, nan, n, 1, false};

  const std::vector<BlockLevel> levels = blocking_levels(series);
  const double err0 = levels.front().error;
  if (err0 == 0.0) return {mean, 0.0, n, 1, true};  // constant: every level is exactly 0 too

  // Lee–Needs–Towler: (error_B/error_1)^2 estimates the statistical inefficiency 2τ+1.
  const BlockLevel* optimal = nullptr;
  for (const BlockLevel& l : levels) {
    const double b = static_cast<double>(l.block_size);
    const double r2 = (l.error / err0) * (l.error / err0);
    if (b * b * b > 2.0 * static_cast<double>(n) * r2 * r2) {
      optimal = &l;
      break;
    }
  }

  // Falls back on level 0 when even that has fewer than 8 values, so a short series still gets a number.
  const BlockLevel* conservative = &levels.front();
  for (const BlockLevel& l : levels)
    if (l.blocks >= kMinBlocksConservative && l.error > conservative->error) conservative = &l;

  // A plateau found only with fewer than 8 blocks is itself uncertain by >= 27%; report it as not converged.
  const bool converged = optimal != nullptr && optimal->blocks >= kMinBlocksConservative;
  const BlockLevel* chosen = (rule == BlockRule::optimal && converged) ? optimal : conservative;
  return {mean, chosen->error, n, chosen->block_size, converged};
}

}  // namespace stribeck
