#include "run/initial_configuration.hpp"

#include <algorithm>

#include "core/binary_archive.hpp"
#include "engine/simulation.hpp"
#include "io/configuration_file.hpp"

namespace stribeck {

namespace {
ConfigurationRequest request_of(const ParticlesSection& p) {
  ConfigurationRequest r;
  r.count = p.count;
  r.box = Vec3(p.box[0], p.box[1], p.box[2]);
  r.volume_fraction = p.volume_fraction;
  r.radii = p.radii;
  r.volume_shares = p.volume_shares;
  r.seed = p.seed;
  r.min_gap = p.min_gap;
  return r;
}

std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

Configuration initial_configuration(const Scene& scene) {
  const ParticlesSection& p = scene.particles;
  if (!p.configuration.empty()) return read_configuration_file(p.configuration, Vec3(p.box[0], p.box[1], p.box[2]));
  return generate_configuration(request_of(p));
}

Configuration starting_configuration(const Scene& scene, const std::string& checkpoint) {
  if (checkpoint.empty() || !scene.particles.configuration.empty()) return initial_configuration(scene);
  Configuration planned = planned_particles(request_of(scene.particles));  // refuses a bad request as before
  Configuration saved;
  try {
    ArchiveReader in(checkpoint);
    in.get_string();  // the scene it was written by
    saved = Simulation::saved_particles(in);
  } catch (const std::exception&) {
    return initial_configuration(scene);
  }
  // The same particles in another order are the scene's: from 10⁴ on the generator numbers them in space.
  if (sorted(saved.radii) != sorted(planned.radii)) return initial_configuration(scene);
  saved.box = planned.box;
  return saved;
}

}  // namespace stribeck
