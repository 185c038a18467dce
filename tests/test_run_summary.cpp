// summary.json's warnings: the contract of run_warnings on the steady-state averages.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/run_summary.hpp"

using namespace stribeck;

namespace {
nlohmann::json averages_with_reversals(double fraction) {
  nlohmann::json a;
  a["velocity/reversal_fraction"] = {{"mean", fraction}, {"error", 0.0}};
  return a;
}
}  // namespace

TEST_CASE("a steady state whose velocity reverses in more than 20 % of its steps is warned about", "[summary]") {
  CHECK(run_warnings(averages_with_reversals(0.0)).empty());
  CHECK(run_warnings(averages_with_reversals(kReversalWarning)).empty());
  const nlohmann::json w = run_warnings(averages_with_reversals(0.73));
  REQUIRE(w.size() == 1);
  const std::string text = w[0].get<std::string>();
  CHECK(text.find("73 %") != std::string::npos);
  CHECK(text.find("contact.fixed_point_passes") != std::string::npos);
  CHECK(text.find("newton_iterations") == std::string::npos);
  // With Newton truncated in most steps the warning names the iteration cap as well.
  nlohmann::json truncated = averages_with_reversals(0.73);
  truncated["newton/unconverged_fraction"] = {{"mean", 1.0}, {"error", 0.0}};
  const nlohmann::json wt = run_warnings(truncated);
  REQUIRE(wt.size() == 1);
  CHECK(wt[0].get<std::string>().find("contact.newton_iterations") != std::string::npos);
  // No steady-state sample (a run stopped before steady_from) and older summaries without the series.
  CHECK(run_warnings(averages_with_reversals(std::nan(""))).empty());
  CHECK(run_warnings(nlohmann::json::object()).empty());
}

TEST_CASE("a run that redoes its steps more than once per step on average is warned about", "[summary]") {
  const nlohmann::json none = nlohmann::json::object();
  CHECK(run_warnings(none, 0.02).empty());  // the stiffness sweep's retried steps
  CHECK(run_warnings(none, kRetryWarning).empty());
  const nlohmann::json w = run_warnings(none, 4.0);  // a truncated Newton halved four times every step
  REQUIRE(w.size() == 1);
  const std::string text = w[0].get<std::string>();
  CHECK(text.find("4.0 times") != std::string::npos);
  CHECK(text.find("time.retry_failed_steps") != std::string::npos);
  CHECK(text.find("contact.newton_iterations") != std::string::npos);
}
