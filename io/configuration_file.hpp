// Particle configurations as text: one "x y z radius" line per particle (DESIGN §1); blank lines and lines
// starting with '#' are ignored.
#pragma once

#include <string>

#include "geometry/configuration_generator.hpp"
#include "geometry/vec.hpp"

namespace stribeck {

// The file carries no box, so the caller gives it; positions are wrapped into [0, L)^3.
// Throws std::runtime_error naming the file and line on unreadable or malformed input, a non-finite value,
// a non-positive radius, or a file without particles.
Configuration read_configuration_file(const std::string& path, const Vec3& box);

// Writes with enough digits that read_configuration_file restores every value bit for bit.
void write_configuration_file(const std::string& path, const Configuration& config);

}  // namespace stribeck
