// Initial configurations of a polydisperse suspension (docs/model.md §1): random, seeded, and free of any surface
// gap below min_gap under the periodic minimum image (docs/model.md §2 with a zero Lees–Edwards offset).
#pragma once

#include <string>
#include <vector>

#include "core/vec.hpp"

namespace stribeck {

struct Configuration {
  Vec3 box{0, 0, 0};            // L_x, L_y, L_z
  std::vector<Vec3> positions;  // inside [0, L)^3
  std::vector<double> radii;
  // A sheared state's Lees–Edwards image offset Δ in [0, L_x) (docs/model.md §2) and the strain it was taken at
  // (a record only: a run starts its own strain at 0). A generated configuration has both 0.
  double lees_edwards_offset = 0;
  double strain = 0;
};

struct ConfigurationRequest {
  int count = 0;                               // N; 0 = derive N from box and volume_fraction
  Vec3 box{0, 0, 0};                           // 0 = derive a cubic box from count and volume_fraction
  double volume_fraction = 0.5;                // φ = Σ (4/3)π a_i³ / V
  std::vector<double> radii{1.0, 1.4};         // one radius per species
  std::vector<double> volume_shares{0.5, 0.5}; // share of the solid volume per species (normalised here)
  unsigned long seed = 1;
  double min_gap = 0.02;                       // every surface gap h = r - a_i - a_j >= min_gap at the end
};

// Exactly one of count and box must be given. With count, species counts follow the number fractions
// w_k/a_k³ (largest remainder) and the cubic box is sized so that φ is the target to rounding; with box,
// the counts are those whose φ is closest to the target. From 10⁴ particles they are numbered in spatial order
// (cells along z, then y, then x) rather than by species. Same request, same bits.
// Throws std::runtime_error if the request is invalid or the gaps cannot be opened at this φ.
Configuration generate_configuration(const ConfigurationRequest& request);

// The box and the radii, in species order, that generate_configuration would give, without placing the particles
// (no positions): what a run restored from a checkpoint checks the saved particles against.
Configuration planned_particles(const ConfigurationRequest& request);

// φ computed from the configuration itself.
double volume_fraction(const Configuration& config);

// Smallest surface gap over all pairs (periodic minimum image, cell list); gaps at or above `up_to` are
// not searched and the result is then `up_to`. Negative values are overlaps.
double minimum_surface_gap(const Configuration& config, double up_to = 1.0);

}  // namespace stribeck
