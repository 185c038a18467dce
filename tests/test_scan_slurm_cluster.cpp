// A scan through a real Slurm (label slurm, outside the default suite): the single-node cluster of
// tests/slurm/cluster.sh, started and stopped around these tests by CTest (fixture slurm_cluster), found through
// SLURM_CONF. Submits, waits on squeue, stops a task with scancel --signal=TERM and resubmits, and checks every
// result against the local runner's.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "scan_slurm_support.hpp"
#include "scan_support.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using stribeck::testing::make_scan;
using stribeck::testing::read_file;
using stribeck::testing::run_scan_command;
using stribeck::testing::write_file;

namespace {

struct TempDir : stribeck::testing::TempDir {
  explicit TempDir(const std::string& name) : stribeck::testing::TempDir("stribeck_test_slurm_", name) {}
};

std::string shell(const std::string& command) {
  const fs::path out = fs::temp_directory_path() / ("stribeck_slurm_shell_" + std::to_string(getpid()));
  const int status = std::system((command + " > '" + out.string() + "' 2>&1").c_str());
  std::string text = read_file(out);
  fs::remove(out);
  return status == 0 ? text : "(failed) " + text;
}

// The array job's id from the submission's words.
std::string submitted_job(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex("submitted job array ([0-9]+)"))) return "";
  return m[1];
}

std::string collecting_job(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex("collecting job ([0-9]+)"))) return "";
  return m[1];
}

int running_tasks(const std::string& array_job) {
  std::istringstream lines(shell("squeue --noheader --array --jobs " + array_job + " --states=RUNNING --format=%i"));
  int n = 0;
  for (std::string line; std::getline(lines, line);) n += line.rfind(array_job + "_", 0) == 0;
  return n;
}

bool queued(const std::string& job) {
  const std::string out = shell("squeue --noheader --array --jobs " + job + " --format=%i");
  return out.rfind("(failed)", 0) != 0 && out.find_first_not_of(" \n") != std::string::npos;
}

// Waits until the array and its collecting job have left the queue; returns the most tasks seen running at once.
int wait_for(const std::string& array_job, const std::string& collect_job, int seconds = 600) {
  int most = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while ((queued(array_job) || queued(collect_job)) && std::chrono::steady_clock::now() < deadline) {
    most = std::max(most, running_tasks(array_job));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  REQUIRE(!queued(array_job));
  REQUIRE(!queued(collect_job));
  return most;
}

}  // namespace

TEST_CASE("a four-point scan through Slurm, two at a time, gives the local runner's table", "[slurm]") {
  REQUIRE(std::getenv("SLURM_CONF"));
  TempDir tmp("four");
  // Long enough (about a second a point) that the throttle shows in squeue.
  const fs::path file = make_scan(tmp.path, R"([set]
"flow.strain" = 0.5
[grid]
"flow.shear_rate" = [0.1, 1.0]
[zip]
"particles.seed" = [1, 2]
[slurm]
throttle = 2
time = "10"
)");
  const auto submitted = run_scan_command(file, "--slurm");
  INFO(submitted.output);
  REQUIRE(submitted.code == 0);
  const std::string array = submitted_job(submitted.output), collect = collecting_job(submitted.output);
  REQUIRE(!array.empty());
  REQUIRE(!collect.empty());
  const int most = wait_for(array, collect);
  CHECK(most <= 2);
  CHECK(most >= 1);

  const auto status = run_scan_command(file, "--status");
  INFO(status.output);
  CHECK_THAT(status.output, Contains("4 points: 4 done, 0 running, 0 failed, 0 waiting"));
  const fs::path local = tmp.path / "local";
  REQUIRE(run_scan_command(file, "--output " + local.string()).code == 0);
  stribeck::testing::require_same_tables(local / "scan.csv", tmp.path / "out" / "scan.csv");
  CHECK_THAT(read_file(tmp.path / "out" / "slurm" / "submission-1" / "collect.log"),
             Contains("4 points, 4 completed, 0 failed"));
  CHECK(fs::exists(tmp.path / "out" / "scan.png") == fs::exists(local / "scan.png"));
}

TEST_CASE("a task stopped with scancel --signal=TERM resumes at the next submission, bit for bit", "[slurm]") {
  REQUIRE(std::getenv("SLURM_CONF"));
  TempDir tmp("term");
  // The second point takes several seconds and checkpoints every 0.1 strain; it is stopped after its first.
  const fs::path file = make_scan(tmp.path, R"([set]
"output.checkpoint_every" = 0.1
[grid]
"flow.strain" = [0.02, 5.0]
)");
  const fs::path point = tmp.path / "out" / "strain=5";
  const auto submitted = run_scan_command(file, "--slurm");
  INFO(submitted.output);
  REQUIRE(submitted.code == 0);
  const std::string array = submitted_job(submitted.output), collect = collecting_job(submitted.output);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(point / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  REQUIRE(fs::exists(point / "checkpoint.bin"));
  INFO(shell("scancel --signal=TERM " + array + "_1"));
  wait_for(array, collect);

  const auto stopped = run_scan_command(file, "--status");
  INFO(stopped.output);
  CHECK_THAT(stopped.output, Contains("1 done, 0 running, 0 failed, 1 waiting"));
  CHECK_THAT(stopped.output, Contains("waiting  strain=5 (interrupted: resumes from its checkpoint"));
  CHECK(stribeck::testing::summary_of(point).value("status", "") == "interrupted");

  const auto again = run_scan_command(file, "--slurm");
  INFO(again.output);
  REQUIRE(again.code == 0);
  CHECK_THAT(again.output, Contains("2 points, 1 completed, 1 to run"));
  wait_for(submitted_job(again.output), collecting_job(again.output));
  CHECK(stribeck::testing::summary_of(point).value("resumed_from_checkpoint", false));
  CHECK(read_file(tmp.path / "out" / "slurm" / "submission-2" / "points.txt") == "1\n");

  const fs::path local = tmp.path / "local";
  REQUIRE(run_scan_command(file, "--output " + local.string()).code == 0);
  stribeck::testing::require_same_point_results(local / "strain=5", point);
  stribeck::testing::require_same_tables(local / "scan.csv", tmp.path / "out" / "scan.csv");
}

TEST_CASE("a point that fails on bad input leaves the others to finish, and --status names it", "[slurm]") {
  REQUIRE(std::getenv("SLURM_CONF"));
  TempDir tmp("failing");
  // min_gap = 0.9 passes the scene check, but no start can be generated with it: the run refuses it (exit 2).
  const fs::path file = make_scan(tmp.path, "[grid]\n\"particles.min_gap\" = [0.02, 0.9, 0.03]\n");
  const auto submitted = run_scan_command(file, "--slurm");
  INFO(submitted.output);
  REQUIRE(submitted.code == 0);
  wait_for(submitted_job(submitted.output), collecting_job(submitted.output));
  const auto status = run_scan_command(file, "--status");
  INFO(status.output);
  CHECK_THAT(status.output, Contains("3 points: 2 done, 0 running, 1 failed, 0 waiting"));
  CHECK_THAT(status.output, Contains("failed   min_gap=0.9: failed: exit code 2: ") &&
                                Contains("could not open every gap to 0.9"));
  const auto rows = stribeck::testing::read_csv(tmp.path / "out" / "scan.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].at("status") == "completed");
  CHECK(rows[1].at("status") == "failed");
  CHECK(rows[2].at("status") == "completed");
  const fs::path local = tmp.path / "local";
  CHECK(run_scan_command(file, "--output " + local.string()).code == 3);
  stribeck::testing::require_same_tables(local / "scan.csv", tmp.path / "out" / "scan.csv");
}
