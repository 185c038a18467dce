// `stribeck convert IN OUT [--from F] [--to F] [--box L | Lx Ly Lz] [--force]`: a configuration from one format to
// another (io/configuration_formats.hpp; docs/compatibility.md): Stribeck's text configuration, LF-DEM's, a LAMMPS
// data file (written only) and a run's results.h5 (read only: its last position frame). Formats come from the
// file names (.txt, .dat, .data/.lmp, .h5) unless --from/--to name them.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace stribeck {

struct ConvertOptions {
  std::string in, out;
  std::string from, to;     // "" = from the extension
  std::vector<double> box;  // a Stribeck file without a "# box" line: L or Lx Ly Lz
  bool force = false;       // replace an existing OUT
};

CLI::App* add_convert_subcommand(CLI::App& app, ConvertOptions& options);

// Exit code: 0 written, 2 bad input (nothing written).
int run_convert(const ConvertOptions& options);

}  // namespace stribeck
