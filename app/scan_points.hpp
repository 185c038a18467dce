// The points of a scan and how each is run: as its own `stribeck run` child process in <output>/<point name>/,
// its output in log.txt, its outcome in outcome.json. The local runner (several points at once), an array task
// of a Slurm job (one point, `stribeck scan FILE --point K`) and --status/--collect (reading the directories)
// all go through these functions, so that a point runs, resumes, fails and is recorded the same way everywhere.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/scan_file.hpp"

namespace stribeck {

enum class PointState { pending, kept, running, completed, failed, interrupted };

struct Point {
  const ScanPoint* spec = nullptr;
  const Scene* scene = nullptr;  // null when read from disk only (--status, --collect)
  PointState state = PointState::pending;
  pid_t pid = -1;
  std::string status = "not run";  // the table's word: completed, diverged, failed, interrupted, running, not run
  std::string message;
  nlohmann::json summary;  // null until read
};

// The record of how a point's last attempt ended, in its directory: {"status", "message"}, the table's words.
constexpr const char* kPointOutcomeFile = "outcome.json";

std::optional<nlohmann::json> read_json(const std::string& path);
std::string signal_name(int sig);
std::string shell_quoted(const std::string& s);

// The command a point runs, as `stribeck run` arguments (argv[0] is "stribeck").
std::vector<std::string> command_of(const ScanFile& scan, const ScanPoint& p);

// The points with what their directories already hold: a completed point with the scene the scan asks for is
// kept. A completed point computed with other settings would silently stand in for this scan's, and it is never
// overwritten either: the user decides (ScanError naming the points and the first key that differs).
std::vector<Point> classify(const ScanFile& scan, const std::vector<Scene>& scenes);

// A point as its directory describes it, for --status and --collect: running while a run holds its lock on this
// machine; otherwise what outcome.json (or, failing that, summary.json) says; "not run" when there is neither.
Point point_on_disk(const ScanPoint& spec);

// One scan process per output directory: two would run the same points into the same files. Held as long as
// the process lives. Throws ScanError when another scan holds it.
void lock_output(const std::string& output);

// SIGINT and SIGTERM are recorded and passed on to the running points, which checkpoint and stop; a second
// signal kills them. scan_signal() is the first signal received, 0 for none.
void install_scan_signal_handlers();
int scan_signal();

// Runs the points at the indices `todo` (those still pending), `jobs` at a time, until all have ended or a
// signal has stopped them; calls `after_each` after every point that ends (the local runner rewrites its
// tables there). Reports each failure on stderr. Returns the number of failed points.
std::size_t run_points(const ScanFile& scan, std::vector<Point>& points, const std::vector<std::size_t>& todo,
                       int jobs, const std::function<void()>& after_each);

}  // namespace stribeck
