// `stribeck scan SCAN.toml [--jobs N] [--dry-run] [--set key=value ...] [--output DIR] [--base SCENE]`: every point of a scan file (io/scan_file.hpp) as its own
// `stribeck run` child process, at most N at once, each in <output>/<point name>/ with its output in log.txt.
// Points whose summary.json says "completed" are kept; the others are run from scratch. After every point,
// <output>/scan.csv and <output>/scan.h5 are rewritten with one row per point.
#pragma once

#include <string>
#include <vector>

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
};

// Registers the subcommand on `app`, filling `options` when it is parsed.
CLI::App* add_scan_subcommand(CLI::App& app, ScanOptions& options);

// Exit code: 0 every point completed, 2 bad input (scan file, a point's scene, output directory), 3 some point
// failed, 128 + the signal number when interrupted by SIGINT or SIGTERM.
int run_scan(const ScanOptions& options);

}  // namespace stribeck
