#pragma once
#include <string>

#include "geometry/configuration_generator.hpp"
#include "core/scene.hpp"

namespace stribeck {
// The scene's starting configuration: read from particles.configuration, or generated from the seed.
Configuration initial_configuration(const Scene& scene);
// The configuration a run builds its Simulation from when it will restore `checkpoint` (its own, to resume, or
// particles.checkpoint, to branch; empty: none): the checkpoint's particles, whose positions the restore would
// set anyway, rather than generated ones (182 s of generation at N = 10⁶, docs/scaling.md §3). Generated as
// initial_configuration does where the scene reads a configuration file, or where the checkpoint cannot be read
// or holds other radii than the scene's, so that the restore reports those as it always has.
Configuration starting_configuration(const Scene& scene, const std::string& checkpoint);
}  // namespace stribeck
