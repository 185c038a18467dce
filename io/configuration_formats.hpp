// Configurations in the formats of other codes (docs/compatibility.md): LF-DEM's text configuration, read and
// written, and a LAMMPS data file for particle tools (written). Each maps LF-DEM's or LAMMPS's frame onto
// Stribeck's (flow x, gradient y, vorticity z; docs/model.md §1) and back.
#pragma once

#include <string>
#include <vector>

#include "geometry/configuration_generator.hpp"

namespace stribeck {

enum class ConfigurationFormat { stribeck, lfdem, lammps, results };

// "stribeck", "lfdem", "lammps", "results".
const char* format_name(ConfigurationFormat f);
// From a file name: .txt and .conf Stribeck, .dat LF-DEM, .data and .lmp LAMMPS, .h5 a run's results.h5; false
// for anything else.
bool format_from_extension(const std::string& path, ConfigurationFormat& f);

// LF-DEM's text configuration: a header of two lines, "# key ..." and "# value ...", with at least lx ly lz
// (and optionally dispx, dispy), then one "x y z a" line per particle, in LF-DEM's frame, flow x, gradient z,
// vorticity y, the image across z shifted by dispx in x. Mapped here to Stribeck's frame: (x, y, z) =
// (x_L, z_L, y_L), box (lx, lz, ly), Lees–Edwards offset Δ = dispx. A shift dispy (along the vorticity) and a
// two-dimensional file (ly = 0) have no Stribeck counterpart and are refused. Throws std::runtime_error naming
// the file, the line and what was expected; the particles then pass the checks of read_configuration_file.
Configuration read_lfdem_configuration(const std::string& path);

// The same format back, every value with enough digits to restore it bit for bit; np1/vf1 are the particles of
// the smallest radius, np2/vf2 all others.
void write_lfdem_configuration(const std::string& path, const Configuration& config);

// A LAMMPS data file (atom_style sphere: id type diameter density x y z), one atom type per radius, in Stribeck's
// frame, which is LAMMPS's for shear in x along y: the Lees–Edwards offset is the tilt factor xy of a triclinic
// box, brought into [-L_x/2, L_x/2), and every x into the tilted cell. Read by LAMMPS (read_data) and OVITO.
void write_lammps_data(const std::string& path, const Configuration& config);

}  // namespace stribeck
