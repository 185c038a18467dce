#include "app/scan_status.hpp"

#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "app/scan_points.hpp"
#include "app/slurm_jobs.hpp"

namespace stribeck {
namespace {

struct QueuedTask {
  std::string task;   // <array job>_<task>
  std::string state;  // squeue's word
};

// The Slurm task of each point that squeue still lists; a later submission's task stands for an earlier one's.
std::map<std::size_t, QueuedTask> queued_points(const std::string& output) {
  std::map<std::size_t, QueuedTask> queued;
  for (const SlurmSubmission& s : read_submissions(output)) {
    if (s.array_job.empty()) continue;
    const auto states = queue_states({s.array_job});
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const std::string task = s.array_job + "_" + std::to_string(i);
      if (const auto it = states.find(task); it != states.end()) queued[s.points[i]] = {task, it->second};
    }
  }
  return queued;
}

}  // namespace

int show_scan_status(const ScanOptions& options) {
  ScanFile scan;
  if (!read_scan_or_report(options, scan)) return 2;
  const auto queued = queued_points(scan.output);
  std::map<std::string, std::size_t> counts{{"done", 0}, {"running", 0}, {"failed", 0}, {"waiting", 0}};
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < scan.points.size(); ++k) {
    const Point p = point_on_disk(scan.points[k]);
    std::string word, detail;
    const auto q = queued.find(k);
    const bool slurm_running = q != queued.end() && (q->second.state == "RUNNING" || q->second.state == "COMPLETING");
    if (p.state == PointState::running || slurm_running) {
      word = "running";
      if (q != queued.end()) detail = " (Slurm task " + q->second.task + ")";
    } else if (q != queued.end()) {
      word = "waiting";
      detail = " (Slurm task " + q->second.task + ", " + q->second.state + ")";
    } else if (p.state == PointState::completed) {
      word = "done";
    } else if (p.state == PointState::failed) {
      word = "failed";
      detail = ": " + p.status + (p.message.empty() ? "" : ": " + p.message);
    } else {
      word = "waiting";
      detail = p.state == PointState::interrupted ? " (interrupted: resumes from its checkpoint when run again" +
                                                        (p.message.empty() ? ")" : "; " + p.message + ")")
                                                  : " (not run)";
    }
    ++counts[word];
    std::string padded = word;
    padded.resize(9, ' ');
    lines.push_back("  " + std::to_string(k) + "  " + padded + scan.points[k].name + detail);
  }
  std::cout << "scan " << scan.source << ": " << scan.points.size() << " points: " << counts["done"] << " done, "
            << counts["running"] << " running, " << counts["failed"] << " failed, " << counts["waiting"]
            << " waiting\n";
  for (const std::string& line : lines) std::cout << line << "\n";
  return 0;
}

}  // namespace stribeck
