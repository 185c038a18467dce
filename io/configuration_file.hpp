// Particle configurations as text: one "x y z radius" line per particle (docs/model.md §1); blank lines and lines
// starting with '#' are comments, except the header lines "# box = Lx Ly Lz", "# lees_edwards_offset = Δ" and
// "# strain = γ" (docs/compatibility.md), each optional: a file without them has offset 0.
#pragma once

#include <string>
#include <vector>

#include "geometry/configuration_generator.hpp"
#include "core/vec.hpp"

namespace stribeck {

// The file carries no box, so the caller gives it. Positions outside [0, L)^3 are periodic images and are
// wrapped into it; when any was, `wrapped` (if given) receives a one-line note saying how many and where
// the first is. Throws std::runtime_error naming the file and line(s) on unreadable or malformed input, a
// non-finite value, a non-positive radius, a coordinate more than 1000 box lengths outside the box (whose
// wrapped value would have lost its digits), a file without particles, a volume fraction above the densest
// packing of its radii, or two base spheres that overlap (docs/input-guarantees.md); all before any
// allocation that grows with the number of pairs.
//
// A zero `box` takes the file's "# box" line (an error when it has none); a file whose box differs from a given
// one is refused. The offset is brought into [0, L_x), and the overlap check takes it into account.
Configuration read_configuration_file(const std::string& path, const Vec3& box, std::string* wrapped = nullptr);

// The checks above on a configuration read from any format (positions as given, wrapped here); `source` names
// it in messages and `lines` (may be empty) gives each particle's line in it.
// A sheared state (a file with a strain or an offset, LF-DEM's, a run's frame) may hold contacts: base spheres
// overlapping by up to kShearedStateOverlap, the overlap a run itself stops at (docs/model.md §7.5), pass.
void check_configuration(Configuration& config, const std::string& source, const std::vector<int>& lines,
                         std::string* wrapped = nullptr, bool sheared_state = false);
constexpr double kShearedStateOverlap = 0.1;

// Writes the box, offset and strain header and every value with enough digits that read_configuration_file
// restores it bit for bit.
void write_configuration_file(const std::string& path, const Configuration& config);

}  // namespace stribeck
