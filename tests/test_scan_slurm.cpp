// A scan through Slurm without a cluster: the job scripts a [slurm] section gives, the list of points not done,
// the submission through sbatch (a stand-in that records its arguments), --point K writing what the local runner
// writes, --collect's table against the local runner's, --status on done, failed and waiting points, and
// [slurm] values refused. On a real cluster: tests/test_scan_slurm_cluster.cpp (label slurm).
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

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
  explicit TempDir(const std::string& name) : stribeck::testing::TempDir("stribeck_test_scan_slurm_", name) {}
};

const char* kFourPoints = R"([grid]
"flow.shear_rate" = [0.1, 1.0]
[zip]
"particles.seed" = [1, 2]
)";

// A directory of stand-ins: sbatch records its arguments and answers job ids from 4242 on; squeue prints the
// file `queue` (empty: nothing queued).
fs::path stand_in_commands(const fs::path& dir) {
  const fs::path bin = dir / "bin";
  write_file(bin / "next_id", "4242\n");
  write_file(bin / "queue", "");
  write_file(bin / "sbatch", "#!/bin/sh\necho \"$*\" >> '" + (bin / "sbatch.calls").string() + "'\nread n < '" +
                                 (bin / "next_id").string() + "'\necho $((n + 1)) > '" + (bin / "next_id").string() +
                                 "'\necho \"$n;test\"\n");
  write_file(bin / "squeue", "#!/bin/sh\nwhile IFS= read -r line; do echo \"$line\"; done < '" +
                                 (bin / "queue").string() + "'\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  fs::permissions(bin / "squeue", fs::perms::owner_all);
  return bin;
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

}  // namespace

TEST_CASE("the job array script holds the [slurm] section's resources, one task per point not done", "[scan][slurm-script]") {
  TempDir tmp("script");
  const fs::path file = make_scan(tmp.path, std::string(kFourPoints) + R"([slurm]
partition = "short"
time = "0-02:30:00"
cpus_per_point = 2
memory_per_point = "3G"
throttle = 2
account = "rheology"
signal_seconds = 300
sbatch_lines = ["--qos=long", "--constraint=avx2"]
)");
  // One point done beforehand: it is left out of the array.
  REQUIRE(run_scan_command(file, "--point 2").code == 0);
  const fs::path no_sbatch = tmp.path / "empty-bin";
  fs::create_directories(no_sbatch);
  const auto o = run_scan_command(file, "--slurm --time 01:00:00", no_sbatch.string());
  INFO(o.output);
  REQUIRE(o.code == 0);
  CHECK_THAT(o.output, Contains("4 points, 1 completed, 3 to run as a Slurm job array"));
  CHECK_THAT(o.output, Contains("sbatch is not on PATH") && Contains("sbatch --dependency=afterany:$jobid"));
  const fs::path sub = tmp.path / "out" / "slurm" / "submission-1";
  CHECK(read_file(sub / "points.txt") == "0\n1\n3\n");
  const std::string script = read_file(sub / "array.sbatch");
  for (const std::string& line : std::vector<std::string>{
           "#SBATCH --array=0-2%2\n", "#SBATCH --partition=short\n", "#SBATCH --time=01:00:00\n",
        "#SBATCH --cpus-per-task=2\n", "#SBATCH --mem=3G\n", "#SBATCH --account=rheology\n",
        "#SBATCH --signal=TERM@300\n", "#SBATCH --qos=long\n", "#SBATCH --constraint=avx2\n",
        "#SBATCH --output=" + (sub / "task-%a.log").string() + "\n",
        "#SBATCH --chdir=" + fs::current_path().string() + "\n"}) {
    INFO(line);
    CHECK_THAT(script, Contains(line));
  }
  CHECK_THAT(script, Contains("point=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " + (sub / "points.txt").string() + ")"));
  CHECK_THAT(script, Contains("exec srun --ntasks=1 --cpus-per-task=2 " + std::string(STRIBECK_BINARY) + " scan " +
                              file.string() + " --point \"$point\"\n"));
  const std::string collect = read_file(sub / "collect.sbatch");
  CHECK_THAT(collect, Contains("#SBATCH --partition=short\n") && Contains(" --collect\n"));
  CHECK(collect.find("--array") == std::string::npos);

  // A second submission lists what is still not done, in a directory of its own.
  REQUIRE(run_scan_command(file, "--point 0").code == 0);
  REQUIRE(run_scan_command(file, "--slurm", no_sbatch.string()).code == 0);
  CHECK(read_file(tmp.path / "out" / "slurm" / "submission-2" / "points.txt") == "1\n3\n");
  CHECK_THAT(read_file(tmp.path / "out" / "slurm" / "submission-2" / "array.sbatch"), Contains("--array=0-1%2\n"));
}

TEST_CASE("a submission runs sbatch for the array and a collecting job after it, and refuses while they are queued", "[scan][slurm-script]") {
  TempDir tmp("submit");
  const fs::path file = make_scan(tmp.path, kFourPoints);
  const fs::path bin = stand_in_commands(tmp.path);
  const auto o = run_scan_command(file, "--slurm --throttle 3 --partition debug", bin.string());
  INFO(o.output);
  REQUIRE(o.code == 0);
  CHECK_THAT(o.output, Contains("submitted job array 4242: 4 tasks, at most 3 at once"));
  CHECK_THAT(o.output, Contains("collecting job 4243"));
  const fs::path sub = tmp.path / "out" / "slurm" / "submission-1";
  CHECK(read_file(bin / "sbatch.calls") == "--parsable " + (sub / "array.sbatch").string() +
                                               "\n--parsable --dependency=afterany:4242 " +
                                               (sub / "collect.sbatch").string() + "\n");
  const auto record = nlohmann::json::parse(read_file(sub / "submission.json"));
  CHECK(record.at("array_job") == "4242");
  CHECK(record.at("collect_job") == "4243");
  CHECK_THAT(read_file(sub / "array.sbatch"), Contains("--array=0-3%3\n") && Contains("--partition=debug\n"));

  // squeue still lists a task: a second submission could run a point twice, so it is refused.
  write_file(bin / "queue", "4242_1 RUNNING\n4242_2 PENDING\n4243 PENDING\n");
  const auto again = run_scan_command(file, "--slurm", bin.string());
  CHECK(again.code == 2);
  CHECK_THAT(again.output, Contains("Slurm job 4242 of this scan") && Contains("still queued or running"));
  CHECK(!fs::exists(tmp.path / "out" / "slurm" / "submission-2"));
  // --status takes the queue's word for the points it lists.
  const auto status = run_scan_command(file, "--status", bin.string());
  INFO(status.output);
  CHECK_THAT(status.output, Contains("4 points: 0 done, 1 running, 0 failed, 3 waiting"));
  CHECK_THAT(status.output, Contains("running  shear_rate=0.1__seed=2 (Slurm task 4242_1)"));
  CHECK_THAT(status.output, Contains("waiting  shear_rate=1__seed=1 (Slurm task 4242_2, PENDING)"));
}

TEST_CASE("one point by index (--point K) writes the local runner's files, and --collect the local runner's table", "[scan][slurm-script]") {
  TempDir tmp("point");
  const fs::path file = make_scan(tmp.path, kFourPoints);
  const fs::path local = tmp.path / "local", tasks = tmp.path / "out";
  const auto whole = run_scan_command(file, "--output " + local.string());
  INFO(whole.output);
  REQUIRE(whole.code == 0);
  for (int k = 0; k < 4; ++k) {
    const auto o = run_scan_command(file, "--point " + std::to_string(k));
    INFO(o.output);
    REQUIRE(o.code == 0);
    CHECK_THAT(o.output, Contains("completed"));
  }
  // The tasks wrote their points' directories and nothing else: the table is the collecting job's.
  CHECK(files_in(tasks) == std::set<std::string>{"shear_rate=0.1__seed=1", "shear_rate=0.1__seed=2",
                                                 "shear_rate=1__seed=1", "shear_rate=1__seed=2"});
  for (const std::string& point : files_in(tasks)) {
    CHECK(files_in(tasks / point) == files_in(local / point));
    CHECK(read_file(tasks / point / "outcome.json") == read_file(local / point / "outcome.json"));
    stribeck::testing::require_same_point_results(local / point, tasks / point);
  }
  const auto again = run_scan_command(file, "--point 1");
  CHECK(again.code == 0);
  CHECK_THAT(again.output, Contains("already completed"));
  const auto beyond = run_scan_command(file, "--point 4");
  CHECK(beyond.code == 2);
  CHECK_THAT(beyond.output, Contains("--point 4: must be a point index from 0 to 3"));

  const auto collected = run_scan_command(file, "--collect");
  INFO(collected.output);
  REQUIRE(collected.code == 0);
  CHECK_THAT(collected.output, Contains("4 points, 4 completed, 0 failed"));
  stribeck::testing::require_same_tables(local / "scan.csv", tasks / "scan.csv");
  CHECK(fs::exists(tasks / "scan.h5"));
  // The picture, or the one line saying why not.
  CHECK((fs::exists(tasks / "scan.png") || collected.output.find("picture skipped: ") != std::string::npos));
  CHECK(fs::exists(local / "scan.png") == fs::exists(tasks / "scan.png"));
}

TEST_CASE("the status names each point done, failed or waiting, and the failure's message", "[scan][slurm-script]") {
  TempDir tmp("status");
  // min_gap = 0.9 passes the scene check but no start can be generated with it: the run refuses it (exit 2).
  const fs::path file = make_scan(tmp.path, "[grid]\n\"particles.min_gap\" = [0.02, 0.9, 0.03]\n");
  CHECK(run_scan_command(file, "--point 0").code == 0);
  const auto failed = run_scan_command(file, "--point 1");
  CHECK(failed.code == 3);
  const auto o = run_scan_command(file, "--status");
  INFO(o.output);
  CHECK(o.code == 0);
  CHECK_THAT(o.output, Contains("3 points: 1 done, 0 running, 1 failed, 1 waiting"));
  CHECK_THAT(o.output, Contains("0  done     min_gap=0.02\n"));
  CHECK_THAT(o.output, Contains("1  failed   min_gap=0.9: failed: exit code 2: ") &&
                           Contains("could not open every gap to 0.9"));
  CHECK_THAT(o.output, Contains("2  waiting  min_gap=0.03 (not run)"));
  // --collect tabulates the same words; no picture while a point is still to run.
  const auto collected = run_scan_command(file, "--collect");
  CHECK_THAT(collected.output, Contains("3 points, 1 completed, 1 failed, 1 not finished"));
  const auto rows = stribeck::testing::read_csv(tmp.path / "out" / "scan.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].at("status") == "failed");
  CHECK(rows[2].at("status") == "not run");
  CHECK(!fs::exists(tmp.path / "out" / "scan.png"));
}

TEST_CASE("bad [slurm] values and flags are refused with exit code 2, nothing written", "[scan][slurm-script]") {
  TempDir tmp("refused");
  const fs::path bin = stand_in_commands(tmp.path);
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[slurm]\nthrottle = 0\n", "[slurm] throttle = 0: must be an integer from 1 to 100000"},
      {"[slurm]\ntime = \"2 hours\"\n", "[slurm] time = \"2 hours\": must be a Slurm time limit above zero"},
      {"[slurm]\nmemory_per_point = \"2GB\"\n", "[slurm] memory_per_point = \"2GB\": must be an amount of memory"},
      {"[slurm]\npartitions = \"short\"\n", "[slurm] unknown key partitions: allowed: partition, time"},
      {"[slurm]\nsbatch_lines = [\"--array=0-9\"]\n", "[slurm] sbatch_lines entry \"--array=0-9\": the scan writes --array itself"},
      {"[slurm]\ncpus_per_point = 1.5\n", "[slurm] cpus_per_point = 1.5: must be an integer from 1 to 1024"},
  };
  for (const auto& [section, message] : cases) {
    INFO(section);
    const fs::path file = make_scan(tmp.path, std::string(kFourPoints) + section);
    const auto o = run_scan_command(file, "--slurm", bin.string());
    CHECK(o.code == 2);
    CHECK_THAT(o.output, Contains(file.string() + ": " + message));
    CHECK(!fs::exists(tmp.path / "out"));
  }
  const fs::path file = make_scan(tmp.path, kFourPoints);
  for (const auto& [flags, message] : std::vector<std::pair<std::string, std::string>>{
           {"--throttle 0", "--throttle 0: must be an integer from 1 to 100000"},
           {"--time 0:00", "--time 0:00: must be a Slurm time limit above zero"},
           {"--partition 'a b'", "--partition a b: must be a non-empty name"},
           {"--sbatch-line=--mem=2G", "--mem has its own key: give memory_per_point instead"}}) {
    INFO(flags);
    const auto o = run_scan_command(file, "--slurm " + flags, bin.string());
    CHECK(o.code == 2);
    CHECK_THAT(o.output, Contains(message));
    CHECK(!fs::exists(tmp.path / "out"));
  }
  CHECK(!fs::exists(bin / "sbatch.calls"));
}
