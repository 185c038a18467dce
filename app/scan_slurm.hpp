// `stribeck scan FILE --slurm`: one Slurm job array for the points not done yet, one task per point, and a
// job after it (afterany) that collects the table. Each task runs `stribeck scan FILE --point K`, the local
// runner's code for one point, with SIGTERM sent to it before its time limit so that it checkpoints and the
// next submission resumes it. Without sbatch on PATH the scripts are written and the commands to submit them
// printed. Resources come from the scan file's [slurm] section and the command line (io/slurm_settings.hpp).
#pragma once

#include <string>
#include <vector>

#include "app/scan.hpp"
#include "app/scan_points.hpp"
#include "app/slurm_jobs.hpp"

namespace stribeck {

// What the job scripts need besides the scan: where they run and which binary.
struct SlurmScriptContext {
  std::string binary;             // this stribeck, absolute
  std::string working_directory;  // where the tasks run (relative paths of the scan are relative to it)
  std::vector<std::string> scan_arguments;  // scan_arguments() of app/scan.hpp
};

// The job array's script and the collecting job's, as written into the submission's directory.
std::string array_job_script(const ScanFile& scan, const SlurmSubmission& submission, const SlurmScriptContext& context);
std::string collect_job_script(const ScanFile& scan, const SlurmSubmission& submission,
                               const SlurmScriptContext& context);

// Exit code: 0 submitted (or written, without sbatch), 1 sbatch failed, 2 a job of this scan still queued,
// or the scan's directory not writable.
int submit_scan_to_slurm(const ScanOptions& options, const ScanFile& scan, const std::vector<Point>& points);

}  // namespace stribeck
