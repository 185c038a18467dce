// The [slurm] section of a scan file (io/slurm_settings.hpp), read as strictly as the rest of the file: an
// unknown key, a wrong type or a value out of range is refused naming the file, the key and what is allowed.
#pragma once

#include <string>

#include <toml.hpp>

#include "io/slurm_settings.hpp"

namespace stribeck {

// `section` is the value of the file's top-level "slurm" key; `source` names the file in messages. Throws
// ScanError (io/scan_file.hpp).
SlurmSettings read_slurm_section(const toml::value& section, const std::string& source);

// The flags in place of the section's keys, checked as the keys are; `source` as above.
void apply_slurm_flags(SlurmSettings& settings, const SlurmFlags& flags, const std::string& source);

}  // namespace stribeck
