#include "io/slurm_section.hpp"

#include <algorithm>
#include <map>

#include "io/scan_file.hpp"
#include "io/toml_numbers.hpp"
#include "io/toml_text.hpp"

namespace stribeck {
namespace {

[[noreturn]] void refuse(const std::string& source, const std::string& what, const std::string& problem) {
  throw ScanError(source + ": " + what + ": " + problem);
}

std::string shown(const toml::value& v) {
  if (v.is_string()) return toml_quote(v.as_string().str);
  std::string s = toml::format(v);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

std::string text_key(const std::string& source, const std::string& key, const toml::value& v,
                     std::string (*problem)(const std::string&)) {
  const std::string what = "[slurm] " + key + " = " + shown(v);
  if (!v.is_string()) refuse(source, what, "must be a string; " + problem(""));
  if (const std::string why = problem(v.as_string().str); !why.empty()) refuse(source, what, why);
  return v.as_string().str;
}

int count_key(const std::string& source, const std::string& key, const toml::value& v) {
  const std::string what = "[slurm] " + key + " = " + (number_text(v).empty() ? shown(v) : number_text(v));
  if (const std::string why = number_misfit(v); !why.empty()) refuse(source, what, why);
  if (!v.is_integer()) refuse(source, what, slurm_count_problem(key, 0));
  if (const std::string why = slurm_count_problem(key, v.as_integer()); !why.empty()) refuse(source, what, why);
  return static_cast<int>(v.as_integer());
}

}  // namespace

SlurmSettings read_slurm_section(const toml::value& section, const std::string& source) {
  if (!section.is_table())
    refuse(source, "slurm = " + shown(section), "must be a section [slurm] of key = value lines");
  std::string allowed;
  for (const std::string& k : slurm_keys()) allowed += (allowed.empty() ? "" : ", ") + k;
  std::map<std::string, const toml::value*> keys;  // sorted: the first problem reported does not depend on hashing
  for (const auto& [k, v] : section.as_table()) keys[k] = &v;
  SlurmSettings s;
  for (const auto& [key, value] : keys) {
    const toml::value& v = *value;
    if (key == "partition") s.partition = text_key(source, key, v, slurm_name_problem);
    else if (key == "account") s.account = text_key(source, key, v, slurm_name_problem);
    else if (key == "time") s.time = text_key(source, key, v, slurm_time_problem);
    else if (key == "memory_per_point") s.memory_per_point = text_key(source, key, v, slurm_memory_problem);
    else if (key == "cpus_per_point") s.cpus_per_point = count_key(source, key, v);
    else if (key == "throttle") s.throttle = count_key(source, key, v);
    else if (key == "signal_seconds") s.signal_seconds = count_key(source, key, v);
    else if (key == "sbatch_lines") {
      const bool strings = v.is_array() && std::all_of(v.as_array().begin(), v.as_array().end(),
                                                       [](const toml::value& x) { return x.is_string(); });
      if (!strings) refuse(source, "[slurm] sbatch_lines = " + shown(v), "must be a list of strings, e.g. [\"--qos=long\"]");
      for (const toml::value& line : v.as_array()) {
        if (const std::string why = sbatch_line_problem(line.as_string().str); !why.empty())
          refuse(source, "[slurm] sbatch_lines entry " + shown(line), why);
        s.sbatch_lines.push_back(line.as_string().str);
      }
    } else {
      refuse(source, "[slurm] unknown key " + key, "allowed: " + allowed);
    }
  }
  return s;
}

void apply_slurm_flags(SlurmSettings& s, const SlurmFlags& flags, const std::string& source) {
  auto text = [&](const char* flag, const std::optional<std::string>& value, std::string (*problem)(const std::string&),
                  std::string& into) {
    if (!value) return;
    if (const std::string why = problem(*value); !why.empty()) refuse(source, std::string(flag) + " " + *value, why);
    into = *value;
  };
  auto count = [&](const char* flag, const char* key, const std::optional<long long>& value, int& into) {
    if (!value) return;
    if (const std::string why = slurm_count_problem(key, *value); !why.empty())
      refuse(source, std::string(flag) + " " + std::to_string(*value), why);
    into = static_cast<int>(*value);
  };
  text("--partition", flags.partition, slurm_name_problem, s.partition);
  text("--account", flags.account, slurm_name_problem, s.account);
  text("--time", flags.time, slurm_time_problem, s.time);
  text("--memory-per-point", flags.memory_per_point, slurm_memory_problem, s.memory_per_point);
  count("--cpus-per-point", "cpus_per_point", flags.cpus_per_point, s.cpus_per_point);
  count("--throttle", "throttle", flags.throttle, s.throttle);
  for (const std::string& line : flags.sbatch_lines) {
    if (const std::string why = sbatch_line_problem(line); !why.empty()) refuse(source, "--sbatch-line '" + line + "'", why);
    s.sbatch_lines.push_back(line);
  }
}

}  // namespace stribeck
