#include "app/scan.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/scan_collect.hpp"
#include "app/scan_picture.hpp"
#include "app/scan_points.hpp"
#include "app/scan_progress.hpp"
#include "app/scan_slurm.hpp"
#include "app/scan_status.hpp"
#include "app/scan_table.hpp"
#include "io/directory_lock.hpp"
#include "run/run.hpp"

namespace stribeck {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void print_plan(const ScanFile& scan, const std::vector<Point>& points, int jobs) {
  std::size_t kept = 0;
  for (const Point& p : points) kept += p.state == PointState::kept;
  std::cout << scan.source << ": " << points.size() << " points, " << kept << " completed, " << points.size() - kept
            << " to run, " << jobs << " at a time\n";
  for (const Point& p : points) {
    std::cout << (p.state == PointState::kept ? "  done  " : "  run   ") << p.spec->name << "\n";
    if (p.state == PointState::kept) continue;
    std::cout << "        ";
    for (const std::string& a : command_of(scan, *p.spec)) std::cout << " " << shell_quoted(a);
    std::cout << "\n";
  }
}

void write_tables_or_say(const ScanFile& scan, const std::vector<Point>& points) {
  try {
    write_tables(scan, points);
  } catch (const std::exception& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
  }
}

// Every point of the scan here, `jobs` at a time.
int run_locally(const ScanOptions& options, const ScanFile& scan, std::vector<Point>& points) {
  const int jobs = options.jobs > 0 ? options.jobs : scan.jobs;
  std::error_code ec;
  fs::create_directories(scan.output, ec);
  try {
    if (ec) throw ScanError("output = '" + scan.output + "': cannot create it (" + ec.message() + ")");
    lock_output(scan.output);
  } catch (const ScanError& e) {
    std::cerr << "stribeck scan: " << scan.source << ": " << e.what() << "\n";
    return 2;
  }

  install_scan_signal_handlers();
  const auto start = Clock::now();
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].state == PointState::pending) todo.push_back(i);
  const std::size_t kept = points.size() - todo.size();
  write_tables_or_say(scan, points);  // at once, so that the table lists every point from the start
  const std::size_t failed = run_points(scan, points, todo, jobs, [&] { write_tables_or_say(scan, points); });

  std::size_t completed = 0, unfinished = 0;
  for (const Point& p : points) {
    completed += p.state == PointState::completed || p.state == PointState::kept;
    unfinished += p.state == PointState::interrupted || p.state == PointState::pending;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << "scan " << scan.source << ": " << points.size() << " points, " << completed - kept << " run now, "
            << kept << " already completed, " << failed << " failed";
  if (unfinished) std::cout << ", " << unfinished << " not finished";
  std::cout << " (" << duration(seconds) << ")\n"
            << "table: " << (fs::path(scan.output) / "scan.csv").string() << ", "
            << (fs::path(scan.output) / "scan.h5").string() << "\n";
  if (const int sig = scan_signal()) {
    std::cerr << "stribeck scan: stopped by " << signal_name(sig)
              << "; completed points are kept, run the scan again to finish the others\n";
    return 128 + sig;
  }
  if (!unfinished) draw_scan_picture(scan);
  return failed ? 3 : 0;
}

// One point, as the local runner runs each (a Slurm array task). It writes only that point's directory: the
// table is --collect's, so that tasks running at once never write the same file.
int run_one_point(const ScanOptions& options, const ScanFile& scan, std::vector<Point>& points) {
  if (options.point < 0 || options.point >= static_cast<long long>(points.size())) {
    std::cerr << "stribeck scan: " << scan.source << ": --point " << options.point << ": must be a point index from 0 to "
              << points.size() - 1 << "\n";
    return 2;
  }
  const auto k = static_cast<std::size_t>(options.point);
  Point& point = points[k];
  std::cout << "scan " << scan.source << ": point " << k << ", " << point.spec->name << "\n";
  if (point.state == PointState::kept) {
    std::cout << "already completed; nothing to do\n";
    return 0;
  }
  // Starting would clear the files of the run that is writing there (app/scan_points.cpp, launch).
  std::error_code ec;
  if (fs::is_directory(point.spec->directory, ec) && directory_lock_held_here(point.spec->directory, kRunLockFile)) {
    std::cerr << "stribeck scan: " << scan.source << ": point " << k << " (" << point.spec->name
              << ") is being run by another process; wait for it to end\n";
    return 2;
  }
  install_scan_signal_handlers();
  const std::size_t failed = run_points(scan, points, {k}, 1, {});
  std::cout << point.status << (point.message.empty() ? "" : ": " + point.message) << "\n";
  if (const int sig = scan_signal()) return 128 + sig;
  return failed ? 3 : 0;
}

}  // namespace

CLI::App* add_scan_subcommand(CLI::App& app, ScanOptions& options) {
  auto* scan = app.add_subcommand("scan", "run every point of a parameter scan, N at a time, and tabulate them");
  scan->add_option("scan", options.file, "scan file (TOML): base scene, output, [set], [grid], [zip], [[case]], [slurm]")
      ->required();
  scan->add_option("--jobs,-j", options.jobs, "points run at once (default: the scan file's jobs)")
      ->check(CLI::Range(1, 1024));
  auto* dry = scan->add_flag("--dry-run", options.dry_run, "list the points and what would run; run nothing");
  scan->add_option("--set", options.set,
                   "set a scene key at every point, after the file's [set]: section.key=value (repeatable; not a key "
                   "the scan varies)");
  scan->add_option("--output", options.output, "output directory in place of the scan file's output");
  scan->add_option("--base", options.base, "base scene in place of the scan file's base (relative to here)");

  auto* slurm = scan->add_flag("--slurm", options.slurm,
                               "submit one Slurm job array, one task per point not done, and a job that collects "
                               "the table after it");
  auto* point = scan->add_option("--point", options.point,
                                 "run the point of index K (from 0, in scan order) alone, as a Slurm task does");
  auto* status = scan->add_flag("--status", options.status, "points done, running, failed and waiting; run nothing");
  auto* collect = scan->add_flag("--collect", options.collect, "write the table (and picture) from the point directories");
  const std::vector<CLI::Option*> modes{dry, slurm, point, status, collect};
  for (CLI::Option* a : modes)
    for (CLI::Option* b : modes)
      if (a != b) a->excludes(b);

  SlurmFlags& f = options.slurm_flags;
  const char* group = "Slurm (with --slurm, in place of the scan file's [slurm] keys)";
  scan->add_option("--partition", f.partition, "partition")->group(group);
  scan->add_option("--time", f.time, "time limit per point, e.g. 04:00:00")->group(group);
  scan->add_option("--cpus-per-point", f.cpus_per_point, "CPUs of each task")->group(group);
  scan->add_option("--memory-per-point", f.memory_per_point, "memory of each task, e.g. 2G")->group(group);
  scan->add_option("--throttle", f.throttle, "at most K points at once (the array's %K)")->group(group);
  scan->add_option("--account", f.account, "account to charge")->group(group);
  scan->add_option("--sbatch-line", f.sbatch_lines, "one more #SBATCH option, e.g. --qos=long (repeatable)")
      ->group(group);
  return scan;
}

ScanFile read_scan(const ScanOptions& options) {
  return read_scan_file(options.file, {options.set, options.output, options.base, options.slurm_flags});
}

bool read_scan_or_report(const ScanOptions& options, ScanFile& scan) {
  try {
    scan = read_scan(options);
    return true;
  } catch (const ScanError& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
    return false;
  }
}

std::vector<std::string> scan_arguments(const ScanOptions& options) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(options.file, ec);
  std::vector<std::string> args{(ec ? fs::path(options.file) : absolute).lexically_normal().string()};
  for (const std::string& s : options.set) args.insert(args.end(), {"--set", s});
  if (!options.output.empty()) args.insert(args.end(), {"--output", options.output});
  if (!options.base.empty()) args.insert(args.end(), {"--base", options.base});
  return args;
}

int run_scan(const ScanOptions& options) {
  if (options.status) return show_scan_status(options);
  if (options.collect) return collect_scan(options);
  ScanFile scan;
  std::vector<Scene> scenes;
  std::vector<Point> points;
  try {
    scan = read_scan(options);
    scenes = validate_points(scan);
    points = classify(scan, scenes);
  } catch (const ScanError& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
    return 2;
  }
  if (options.dry_run) {
    print_plan(scan, points, options.jobs > 0 ? options.jobs : scan.jobs);
    return 0;
  }
  if (options.slurm) return submit_scan_to_slurm(options, scan, points);
  if (options.point != -1) return run_one_point(options, scan, points);
  return run_locally(options, scan, points);
}

}  // namespace stribeck
