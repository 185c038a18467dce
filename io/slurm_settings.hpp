// What a scan asks of Slurm when it runs as a job array (`stribeck scan FILE --slurm`): the [slurm] section of a
// scan file, with the command line's flags in place of its keys. Each key has one check, used by the section
// reader (io/slurm_section.hpp) and by the flags alike, so that both refuse the same values with the same words.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace stribeck {

struct SlurmSettings {
  std::string partition;                // "" leaves it to the cluster's default partition
  std::string time;                     // per point, in a Slurm time format; "" leaves the partition's default
  int cpus_per_point = 1;               // --cpus-per-task of every task
  std::string memory_per_point;         // --mem of every task, e.g. "2G"; "" leaves the cluster's default
  int throttle = 0;                     // at most this many points at once (the array's %K); 0: no limit
  std::string account;                  // "" leaves the user's default account
  int signal_seconds = 120;             // SIGTERM this long before the time limit, so a point can checkpoint
  std::vector<std::string> sbatch_lines;  // further options, one "--option[=value]" per #SBATCH line
};

// The command line's replacements for [slurm] keys (unset: the file's value stays); sbatch lines are added.
struct SlurmFlags {
  std::optional<std::string> partition, time, memory_per_point, account;
  std::optional<long long> cpus_per_point, throttle;
  std::vector<std::string> sbatch_lines;
};

// The keys of a [slurm] section, in the order the documentation lists them.
const std::vector<std::string>& slurm_keys();

// Why a value is refused ("must be ..."), or "" when it is accepted. One function per kind of key.
std::string slurm_name_problem(const std::string& value);      // partition, account
std::string slurm_time_problem(const std::string& value);      // time
std::string slurm_memory_problem(const std::string& value);    // memory_per_point
std::string slurm_count_problem(const std::string& key, long long value);  // cpus_per_point, throttle, signal_seconds
std::string sbatch_line_problem(const std::string& value);     // one of sbatch_lines

// The options the scan writes itself, which an sbatch line must not set a second time.
const std::vector<std::string>& sbatch_options_set_by_the_scan();

}  // namespace stribeck
