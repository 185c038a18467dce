// The cost of the averaging window in summary.json and the wall clock in results.h5: a short run whose window
// follows its shortened strain, and the per-strain figures checked against the counts in results.h5.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "binary_runner.hpp"
#include "io/h5md_reader.hpp"

using namespace stribeck;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
const std::string kScene = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/restart_scene.toml";

std::string fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stribeck-compat-run-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(dir);
  return dir.string();
}
}  // namespace

TEST_CASE("a shortened run averages over the window that follows its strain, with its cost per unit strain",
          "[run][summary]") {
  const std::string dir = fresh_directory("window");
  // The scene averages from 0.1 of strain 1; shortened to 0.05, the window starts at 0.005.
  const auto r = stribeck::testing::run_stribeck(
      {"run", kScene, "--no-progress", "--set", "output.directory=" + dir, "--set", "flow.strain=0.05", "--set",
       "output.sample_every=0.002"},
      120);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("averaging from strain 0.005"));
  // Once, although the program reads its scene again after re-executing itself for its thread count.
  CHECK(r.err.find("averaging from strain") == r.err.rfind("averaging from strain"));
  CHECK_THAT(r.out, Contains("averaging window"));
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  CHECK(s["steady_from"].get<double>() == Approx(0.005).epsilon(1e-12));
  const nlohmann::json& w = s["steady_window"];
  REQUIRE(w.is_object());

  const std::string results = dir + "/results.h5";
  const auto strains = read_observable_values(results, "eta_r/total", 100000, "strain");
  const auto steps = read_observable_values(results, "eta_r/total", 100000, "step");
  const auto walls = read_observable_values(results, "wall_seconds", 100000);
  const auto factorizations = read_observable_values(results, "solver/factorizations", 100000);
  REQUIRE(strains.size() >= 3);
  REQUIRE(walls.size() == strains.size());
  for (std::size_t k = 1; k < walls.size(); ++k) CHECK(walls[k] >= walls[k - 1]);

  // The window as the averages take it: samples with strain >= steady_from, each averaging the interval
  // since the sample before.
  std::size_t first = 0;
  while (strains[first] < s["steady_from"].get<double>()) ++first;
  REQUIRE(first < strains.size());
  // The interval of the first sample in the window starts at the sample before it, or at the start of the run.
  const double strain0 = first > 0 ? strains[first - 1] : 0.0, steps0 = first > 0 ? steps[first - 1] : 0.0;
  const double wall0 = first > 0 ? walls[first - 1] : 0.0;
  const double strain = strains.back() - strain0;
  const double counted = steps.back() - steps0;
  double factorized = 0;
  for (std::size_t k = first; k < steps.size(); ++k) factorized += factorizations[k] * (steps[k] - (k ? steps[k - 1] : 0.0));
  CHECK(w["from_strain"].get<double>() == strain0);
  CHECK(w["to_strain"].get<double>() == strains.back());
  CHECK(w["samples"].get<std::size_t>() == strains.size() - first);
  CHECK(w["steps"].get<double>() == counted);
  CHECK(w["factorizations"].get<double>() == std::round(factorized));
  CHECK(w["per_unit_strain"]["steps"].get<double>() == Approx(counted / strain).epsilon(1e-12));
  CHECK(w["per_unit_strain"]["factorizations"].get<double>() == Approx(std::round(factorized) / strain).epsilon(1e-12));
  CHECK(w["wall_seconds"].get<double>() == Approx(walls.back() - wall0).epsilon(1e-12));
  CHECK(w["per_unit_strain"]["wall_seconds"].get<double>() == Approx((walls.back() - wall0) / strain).epsilon(1e-12));
  CHECK(w["per_unit_strain"]["linear_iterations"].is_number());
  // The run's last state is a position frame, with its Lees–Edwards offset.
  const LastFrame last = read_last_frame(results);
  CHECK(last.frame.step == s["steps"].get<long>());
  CHECK(last.frame.offset == Approx(std::fmod(last.frame.strain * last.box.y(), last.box.x())).margin(1e-9));
  fs::remove_all(dir);
}
