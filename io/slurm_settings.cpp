#include "io/slurm_settings.hpp"

#include <algorithm>
#include <cctype>
#include <regex>
#include <utility>

namespace stribeck {

const std::vector<std::string>& slurm_keys() {
  static const std::vector<std::string> keys{"partition", "time",    "cpus_per_point", "memory_per_point",
                                             "throttle",  "account", "signal_seconds", "sbatch_lines"};
  return keys;
}

const std::vector<std::string>& sbatch_options_set_by_the_scan() {
  // The array and its logs tie tasks to points; the signal is what lets a point checkpoint before its end.
  static const std::vector<std::string> options{"--array", "--output", "--error", "--signal", "--chdir",
                                                "--job-name", "--dependency", "--parsable", "--wrap"};
  return options;
}

// Names go into #SBATCH lines and shell words unquoted: plain characters only.
std::string slurm_name_problem(const std::string& value) {
  const bool plain = !value.empty() && value.size() <= 64 && std::all_of(value.begin(), value.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
  return plain ? "" : "must be a non-empty name of at most 64 letters, digits and _ - .";
}

// Slurm's formats: minutes, minutes:seconds, hours:minutes:seconds, days-hours, days-hours:minutes and
// days-hours:minutes:seconds. A zero limit would end every point at once.
std::string slurm_time_problem(const std::string& value) {
  static const std::regex format(R"(\d{1,6}(:\d{1,2}){0,2}|\d{1,4}-\d{1,2}(:\d{1,2}){0,2})");
  const std::string allowed =
      "must be a Slurm time limit above zero: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS, e.g. \"04:00:00\"";
  if (!std::regex_match(value, format)) return allowed;
  if (value.find_first_not_of("0:-") == std::string::npos) return allowed;
  return "";
}

std::string slurm_memory_problem(const std::string& value) {
  static const std::regex format(R"([1-9]\d{0,8}[KMGT]?)");
  return std::regex_match(value, format) ? ""
                                          : "must be an amount of memory as Slurm writes it, a positive integer with "
                                            "an optional unit K, M (the default), G or T, e.g. \"2G\"";
}

std::string slurm_count_problem(const std::string& key, long long value) {
  // Slurm's own limits: a signal's lead is a 16-bit count of seconds, an array's throttle at most its size.
  const long long top = key == "signal_seconds" ? 65535 : key == "throttle" ? 100000 : 1024;
  if (value >= 1 && value <= top) return "";
  return "must be an integer from 1 to " + std::to_string(top);
}

std::string sbatch_line_problem(const std::string& value) {
  const bool printable = std::all_of(value.begin(), value.end(), [](unsigned char c) { return c >= 0x20 && c != 0x7f; });
  if (value.rfind("--", 0) != 0 || value.size() < 3 || !printable)
    return "must be one long sbatch option on one line, e.g. \"--qos=long\"";
  const std::string option = value.substr(0, value.find_first_of("= "));
  const auto& taken = sbatch_options_set_by_the_scan();
  if (std::find(taken.begin(), taken.end(), option) != taken.end())
    return "the scan writes " + option + " itself (one task per point, its log, the signal before the time limit)";
  static const std::pair<const char*, const char*> keyed[] = {{"--partition", "partition"}, {"--time", "time"},
                                                              {"--cpus-per-task", "cpus_per_point"},
                                                              {"--mem", "memory_per_point"}, {"--account", "account"}};
  for (const auto& [name, key] : keyed)
    if (option == name) return option + " has its own key: give " + key + " instead";
  return "";
}

}  // namespace stribeck
