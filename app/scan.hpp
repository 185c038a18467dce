// `stribeck scan SCAN.toml [--jobs N] [--dry-run] [--set key=value ...] [--output DIR] [--base SCENE]`: every point
// of a scan file (io/scan_file.hpp) as its own `stribeck run` child process (app/scan_points.hpp), at most N at
// once, each in <output>/<point name>/ with its output in log.txt. Points whose summary.json says "completed"
// are kept; the others are run, an interrupted one resumed from its checkpoint. After every point,
// <output>/scan.csv and <output>/scan.h5 are rewritten with one row per point (app/scan_table.hpp), and once
// every point has ended, <output>/scan.png is drawn (app/scan_picture.hpp).
//
// The same scan on a Slurm cluster: --slurm submits one job array, one task per point not done
// (app/scan_slurm.hpp); each task runs --point K, one point exactly as the local runner runs it; --status
// reports the points (app/scan_status.hpp); --collect writes the table and the picture (app/scan_collect.hpp).
#pragma once

#include <string>
#include <vector>

#include "io/scan_file.hpp"

namespace CLI {
class App;
}

namespace stribeck {

struct ScanOptions {
  std::string file;
  int jobs = 0;  // 0: the scan file's jobs
  bool dry_run = false;
  std::vector<std::string> set;  // after the file's [set]; refused for a key the scan varies
  std::string output;            // in place of the file's output
  std::string base;              // in place of the file's base
  long long point = -1;          // --point K (from 0): run that point alone, as a Slurm array task does; -1: not given
  bool slurm = false;            // submit to Slurm instead of running here
  bool status = false;
  bool collect = false;
  SlurmFlags slurm_flags;        // in place of the file's [slurm] keys
};

// Registers the subcommand on `app`, filling `options` when it is parsed.
CLI::App* add_scan_subcommand(CLI::App& app, ScanOptions& options);

// The scan file read with the command line's additions. Throws ScanError.
ScanFile read_scan(const ScanOptions& options);
// The same for a command that has nothing to do without it: false, with the reason on stderr, when it is bad
// (the caller exits 2).
bool read_scan_or_report(const ScanOptions& options, ScanFile& scan);

// The arguments after `stribeck scan` that name this scan as the command line did (the file made absolute,
// --set, --output, --base), for the commands a Slurm job runs.
std::vector<std::string> scan_arguments(const ScanOptions& options);

// Exit code: 0 every point completed, 1 a submission to Slurm failed, 2 bad input (scan file, a point's scene,
// output directory), 3 some point failed, 128 + the signal number when interrupted by SIGINT or SIGTERM.
int run_scan(const ScanOptions& options);

}  // namespace stribeck
