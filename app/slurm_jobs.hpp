// What the scan knows of its Slurm jobs, and how it asks Slurm: each submission is recorded in
// <output>/slurm/submission-N/ (the points of its tasks in points.txt, its job ids in submission.json), and
// sbatch and squeue are run as ordinary commands found on PATH.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace stribeck {

struct CommandResult {
  bool started = false;  // false: the program is not on PATH or could not be started
  int code = -1;         // exit code, or 128 + the signal that ended it
  std::string out, err;
};

// Runs `argv` (argv[0] looked up on PATH unless it is a path), stdin from /dev/null, and returns its exit code and output.
CommandResult run_command(const std::vector<std::string>& argv);

// The program's path on PATH, or "" when it is not there.
std::string find_on_path(const std::string& program);

struct SlurmSubmission {
  int number = 0;                   // N of submission-N, counting from 1
  std::string directory;            // <output>/slurm/submission-N
  std::vector<std::size_t> points;  // array task i runs the point of index points[i]
  std::string array_job;            // job ids; "" when the scripts were written but not submitted
  std::string collect_job;
};

// The directory a new submission gets: one past the highest recorded.
SlurmSubmission next_submission(const std::string& output);
// Every submission recorded under <output>/slurm, oldest first.
std::vector<SlurmSubmission> read_submissions(const std::string& output);
// points.txt and submission.json. Throws std::runtime_error when they cannot be written.
void write_submission(const SlurmSubmission& submission);

// The state squeue reports (PENDING, RUNNING, ...) of each task of these jobs, keyed "<array job>_<task>", and of
// each plain job, keyed by its id. Empty when squeue is missing or none of them is queued any more.
std::map<std::string, std::string> queue_states(const std::vector<std::string>& job_ids);

}  // namespace stribeck
