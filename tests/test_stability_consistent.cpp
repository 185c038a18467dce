// The consistent step at the long step on a frictional scene (docs/stability.md, docs/model.md §5.12): the 60-particle
// restart scene (φ = 0.50, constant μ = 0.5, k_n = 10³) at its max_displacement = 10⁻², where the merit search alone
// stops after 0.02 strain. With the default switching search the run must finish 0.1 strain, and its η_r over the
// window 0.05–0.1 agree with the linearised step at 10⁻³ within three combined standard errors. A robustness check
// of a many-body run, so in the stability label, not the default suite.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/binary_runner.hpp"

using namespace stribeck;

namespace {
struct Mean {
  double value = 0, error = 0;
};
Mean eta_r(const std::vector<std::string>& settings, const std::string& directory) {
  const std::string scene = std::string(STRIBECK_SOURCE_DIR) + "/tests/data/restart_scene.toml";
  std::vector<std::string> args = {"run", scene, "--no-progress", "--set", "flow.strain=0.1", "--set",
                                   "flow.steady_from=0.05", "--set", "output.directory=" + directory};
  for (const std::string& s : settings) {
    args.push_back("--set");
    args.push_back(s);
  }
  const testing::BinaryResult r = testing::run_stribeck(args, 600);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json summary = nlohmann::json::parse(testing::slurp(directory + "/summary.json"));
  const auto& eta = summary["averages"]["eta_r/total"];
  return {eta["mean"].get<double>(), eta["error"].get<double>()};
}
}  // namespace

TEST_CASE("S6 the consistent step finishes the frictional restart scene at its long step, at the resolved η_r",
          "[stability]") {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / ("stribeck_s6_" + std::to_string(getpid()));
  fs::remove_all(base);
  const Mean consistent = eta_r({"time.contact_step=consistent"}, (base / "consistent").string());
  const Mean reference = eta_r({"time.max_displacement=1e-3"}, (base / "reference").string());
  const double combined = std::hypot(consistent.error, reference.error);
  INFO("consistent " << consistent.value << " ± " << consistent.error << ", reference " << reference.value << " ± "
                     << reference.error);
  CHECK(std::abs(consistent.value - reference.value) <= 3 * combined);
  fs::remove_all(base);
}
