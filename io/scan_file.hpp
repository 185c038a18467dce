// Reading a scan file: a base scene plus lists of overrides -> the list of points to run.
// As strict as the scene reader, and for the same reason: a typo found after half a scan has run wastes the
// half. Every message names the scan file, the key and what would have been accepted; validate_points() then
// resolves every point's scene before anything runs, so that one bad value fails the scan at start-up.
//
// File format (keys in [set], [grid] and [zip] are scene keys "section.key", quoted or as TOML dotted keys):
//   base = "../paper/phi057_log_decay.toml"   # scene file, relative to the scan file
//   output = "runs/scans/flow_curve"          # relative to the working directory, like output.directory
//   jobs = 2                                  # optional, default 1
//   [set]   "flow.strain" = 2.0               # the same for every point
//   [grid]  "flow.shear_rate" = [0.1, 1.0]    # full product of these lists
//   [zip]   "particles.seed" = [1, 2]         # equal-length lists varied together, one more grid axis
//   [[case]] name = "ref"  "time.max_displacement" = 1e-4   # named settings, one more axis (the slowest)
//   [slurm] partition = "short"  time = "04:00:00"  throttle = 8  # only for --slurm (io/slurm_settings.hpp)
// Relative paths among those values (scan_path_keys()) are relative to the scan file, as base is.
// The command line adds to it (ScanCommandLine): --set after [set], --output and --base in place of the file's.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/slurm_settings.hpp"

namespace stribeck {

// Any problem with a scan file or one of its points. The front end maps it to exit code 2.
struct ScanError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// How the values of one varied key are tabulated: all integers, all numbers, or anything else as text.
enum class ScanColumnKind { integer, real, text };

struct ScanValue {
  std::string toml;   // as an override value: 0.1, 1000, "brizmer", [1.0, 1.4]
  std::string label;  // as a table cell and in the point name: 0.1, 1000, brizmer, 1,1.4
  double number = 0;  // for integer and real columns
};

struct ScanPoint {
  std::string name;                    // directory below ScanFile::output, e.g. case=ref__shear_rate=0.1__kn=1000
  std::string case_name;               // the [[case]] of the point; "" in a scan without cases
  std::string directory;               // output + "/" + name
  std::vector<ScanValue> values;       // one per ScanFile::varied_keys
  std::vector<std::string> overrides;  // for read_scene and --set: [set] and --set, the case's keys, the varied
                                       // keys, output.directory
};

// What `stribeck scan FILE` is given besides the file. Recorded in the points' scenes like the file's own
// settings, so that a rerun with other values finds the completed points changed, as for an edited file.
struct ScanCommandLine {
  std::vector<std::string> set;  // section.key=value, applied after [set]; a path is relative to the working directory
  std::string output;            // in place of the file's output when not empty
  std::string base;              // in place of the file's base when not empty; relative to the working directory
  SlurmFlags slurm = {};         // in place of [slurm] keys (stribeck scan --slurm)
};

struct ScanFile {
  std::string source;  // the scan file as given
  std::string base;    // the scene file, resolved against the scan file's directory
  std::string output;
  int jobs = 1;
  SlurmSettings slurm;  // [slurm] with the command line's flags applied; defaults without the section
  std::vector<std::string> varied_keys;  // [grid] keys, then [zip] keys, each in file order
  std::vector<ScanColumnKind> kinds;     // one per varied key
  std::vector<std::string> cases;        // the [[case]] names, in file order; empty without cases
  std::vector<std::string> command_line_set;  // the --set overrides as handed to the points (paths made absolute)
  std::vector<ScanPoint> points;  // the cases vary slowest, then the first grid key, the zip lists fastest
};

ScanFile read_scan_file(const std::string& path, const ScanCommandLine& command_line = {});
// Same, from TOML text; `source` names it in messages and locates the base scene and relative paths.
ScanFile parse_scan(const std::string& toml_text, const std::string& source,
                    const ScanCommandLine& command_line = {});

// The top-level keys and tables of a scan file (docs/scenes.md documents each).
const std::vector<std::string>& scan_file_keys();
// The scene keys whose values are paths, which the scan resolves before handing them to a point: a point's
// run reads every override as typed where it runs, so a path written in the scan file must reach it absolute.
const std::vector<std::string>& scan_path_keys();

// The resolved scene of every point, in order. Throws ScanError naming the scan file and the point.
std::vector<Scene> validate_points(const ScanFile& scan);

}  // namespace stribeck
