#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/block_average.hpp"

using namespace stribeck;

namespace {

// Box–Muller on raw mt19937_64 output: std::normal_distribution is implementation-defined, so it would make
// the tested numbers depend on the standard library.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1], so the log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double two_pi = 6.283185307179586;
    spare_ = r * std::sin(two_pi * u2);
    have_spare_ = true;
    return r * std::cos(two_pi * u2);
  }

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1) with 53 random bits
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace

TEST_CASE("block average of iid samples recovers sigma/sqrt(n)", "[statistics]") {
  const std::size_t n = std::size_t(1) << 16;
  Gaussian g(20240611);
  const double sigma = 2.5;
  std::vector<double> x(n);
  for (double& v : x) v = 7.0 + sigma * g();

  const MeanError r = block_average(x);
  const double expected = sigma / std::sqrt(double(n));
  // The rule picks B = 64 here (1024 blocks), whose estimate scatters by 1/sqrt(2·1023) ≈ 2.2%, so 15% is ~7σ;
  // over 400 seeds the worst deviation was 8%.
  CHECK(r.samples == n);
  CHECK(r.converged);
  CHECK(r.block_size <= 128);
  CHECK(r.error == Approx(expected).epsilon(0.15));
  CHECK(r.mean == Approx(7.0).margin(4 * expected));

  // The maximum runs over a set of levels that contains the chosen one.
  const MeanError c = block_average(x, BlockRule::conservative_max);
  CHECK(c.error >= r.error);
  CHECK(c.mean == r.mean);
}

TEST_CASE("block average of an AR(1) series matches the analytic error", "[statistics]") {
  const std::size_t n = std::size_t(1) << 16;
  const double rho = 0.9;
  Gaussian g(77);
  std::vector<double> x(n);
  // Start in the stationary distribution so that there is no transient to discard.
  const double sigma_x = 1.0 / std::sqrt(1.0 - rho * rho);
  double v = sigma_x * g();
  for (double& xi : x) {
    xi = v;
    v = rho * v + g();
  }

  const MeanError r = block_average(x);
  const double expected = sigma_x * std::sqrt((1.0 + rho) / (1.0 - rho)) / std::sqrt(double(n));
  // Tolerance: the statistical inefficiency is 19, so the criterion picks B = 512 (128 blocks). There the
  // estimate scatters by 1/sqrt(2·127) ≈ 6.3%, the finite-block bias is 2ρ/(B(1−ρ)²)/19 ≈ 1.9% in the variance
  // (~1% in the error), and n/19 ≈ 3400 effective samples leave the analytic value itself exact. 25% is ~4σ;
  // over 400 seeds the worst deviation was 20%.
  CHECK(r.converged);
  CHECK(r.block_size >= 128);  // needs blocks much longer than τ = (19 − 1)/2 = 9 steps
  CHECK(r.error == Approx(expected).epsilon(0.25));
  // The naive iid formula would be off by sqrt(19): make sure the correlation was actually seen.
  CHECK(r.error > 3.0 * blocking_levels(x).front().error);

  const MeanError c = block_average(x, BlockRule::conservative_max);
  CHECK(c.error >= r.error);
}

TEST_CASE("block average of a constant series is exact", "[statistics]") {
  const std::vector<double> x(1000, 0.1);  // 0.1 is not representable: a plain sum/n would not return it
  for (BlockRule rule : {BlockRule::optimal, BlockRule::conservative_max}) {
    const MeanError r = block_average(x, rule);
    CHECK(r.mean == 0.1);
    CHECK(r.error == 0.0);
    CHECK(r.samples == 1000);
    CHECK(r.converged);
  }
}

TEST_CASE("block average of very short series", "[statistics]") {
  const MeanError empty = block_average({});
  CHECK(std::isnan(empty.mean));
  CHECK(empty.error == 0.0);
  CHECK(empty.samples == 0);
  CHECK_FALSE(empty.converged);

  const MeanError one = block_average({3.5});
  CHECK(one.mean == 3.5);
  CHECK(one.error == 0.0);
  CHECK(one.samples == 1);
  CHECK_FALSE(one.converged);

  // Worked by hand: level 0 has c0 = 1.25, so error = sqrt(1.25/3); four samples cannot satisfy the plateau
  // criterion, so the level-0 value comes back flagged as not converged.
  const MeanError four = block_average({1.0, 2.0, 3.0, 4.0});
  CHECK(four.mean == 2.5);
  CHECK(four.error == Approx(std::sqrt(1.25 / 3.0)));
  CHECK(four.samples == 4);
  CHECK_FALSE(four.converged);

  const MeanError bad = block_average({1.0, NAN, 2.0});
  CHECK(std::isnan(bad.mean));
  CHECK(std::isnan(bad.error));
}

TEST_CASE("blocking levels halve and drop the odd sample", "[statistics]") {
  const std::vector<BlockLevel> levels = blocking_levels({1, 2, 3, 4, 5});
  REQUIRE(levels.size() == 2);
  CHECK(levels[0].blocks == 5);
  CHECK(levels[0].block_size == 1);
  CHECK(levels[1].blocks == 2);  // {1.5, 3.5}; the 5 is dropped
  CHECK(levels[1].block_size == 2);
  CHECK(levels[1].error == Approx(1.0));  // c0 = 1, one degree of freedom
  CHECK(levels[1].error_of_error == Approx(1.0 / std::sqrt(2.0)));
}
